#include "core/document/interpolation_stage.h"

#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/common/atomic_file.h"
#include "core/sketch/geometry.h"
#include "core/voxel/distance_transform.h"

namespace prismcad {

std::vector<LoopRef> profile_loop_refs(const ProfileStage& ps) {
  std::vector<LoopRef> out;
  for (const auto& e : ps.extrusions)
    for (size_t k = 0; k < e.loops.loops.size(); ++k) out.push_back({e.extrusion, int(k)});
  return out;
}

Expected<std::shared_ptr<const Interpolation>> compute_interpolation(const ProfileAutoencoder& ae,
                                                                     const Reconstructor& rec,
                                                                     const ProfileStage& ps, int a, int b,
                                                                     double t, const ReconstructOptions& opt) {
  const auto refs = profile_loop_refs(ps);
  const std::string where = "interpolation";
  if (a < 0 || b < 0 || a >= int(refs.size()) || b >= int(refs.size()))
    return Error(ErrorKind::InvalidValue, where + ": loops " + std::to_string(a) + " and " + std::to_string(b) +
                                              " (the chosen pair has " + std::to_string(refs.size()) + " loops)");
  if (!(t >= 0.0 && t <= 1.0)) return Error(ErrorKind::InvalidValue, where + ": t = " + std::to_string(t) + " is not in [0, 1]");
  auto loop = [&](int i) -> const ProfileLoop& {
    return ps.extrusions[size_t(refs[size_t(i)].extrusion)].loops.loops[size_t(refs[size_t(i)].loop)];
  };
  auto emb = ae.encode({loop(a).query_sdf, loop(b).query_sdf});
  if (!emb) return emb.error().context(where);
  std::vector<float> e((*emb)[0].size());
  for (size_t k = 0; k < e.size(); ++k) e[k] = float((1.0 - t) * (*emb)[0][k] + t * (*emb)[1][k]);
  auto dec = ae.decode({e});
  if (!dec) return dec.error().context(where);
  auto out = std::make_shared<Interpolation>();
  out->a = a;
  out->b = b;
  out->t = t;
  out->decoded = std::move(dec->front());
  const Grid2f& d = out->decoded;
  out->mask = Grid2u8(d.nu(), d.nv(), 0);
  bool any = false;
  for (int v = 0; v < d.nv(); ++v)
    for (int u = 0; u < d.nu(); ++u)
      if (d(u, v) < 0) out->mask(u, v) = 1, any = true;
  if (any) {
    RasterFrame frame;  // identity: the sketch comes back in query pixels
    frame.width = d.nu();
    frame.height = d.nv();
    auto fitted = rec.fit_loop(out->mask, signed_distance_from_occupancy(out->mask), frame, opt);
    if (!fitted) return fitted.error().context(where);
    if (!fitted->candidates.empty()) {
      out->best = fitted->candidates.front();
      out->has_sketch = true;
    }
  }
  return std::shared_ptr<const Interpolation>(std::move(out));
}

InterpolationPicture draw_interpolation(const Interpolation& in, int scale) {
  scale = std::max(1, scale);
  const Grid2u8& m = in.mask;
  InterpolationPicture pic;
  pic.width = m.nu() * scale;
  pic.height = m.nv() * scale;
  pic.rgba.assign(size_t(pic.width) * size_t(pic.height) * 4, 255);
  auto px = [&](int x, int y) { return &pic.rgba[(size_t(y) * size_t(pic.width) + size_t(x)) * 4]; };
  for (int y = 0; y < pic.height; ++y)
    for (int x = 0; x < pic.width; ++x)
      if (m(x / scale, m.nv() - 1 - y / scale)) {
        uint8_t* p = px(x, y);
        p[0] = 150, p[1] = 200, p[2] = 245;
      }
  if (!in.has_sketch) return pic;
  // Curves 2 pixels wide: every pixel within a pixel of a flattened segment (query pixels, v up).
  const double half = 1.0;
  for (const auto& poly : flatten_profile(in.best.sketch.placed_profile(), 0.25)) {
    for (size_t k = 0; k + 1 < poly.size() + (poly.size() > 2 ? 1 : 0); ++k) {
      const Vec2d qa = poly[k], qb = poly[(k + 1) % poly.size()];
      const double ax = qa.x * scale, ay = (m.nv() - qa.y) * scale, bx = qb.x * scale, by = (m.nv() - qb.y) * scale;
      const int x0 = std::max(0, int(std::floor(std::min(ax, bx) - half - 1)));
      const int x1 = std::min(pic.width - 1, int(std::ceil(std::max(ax, bx) + half + 1)));
      const int y0 = std::max(0, int(std::floor(std::min(ay, by) - half - 1)));
      const int y1 = std::min(pic.height - 1, int(std::ceil(std::max(ay, by) + half + 1)));
      const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double cx = x + 0.5, cy = y + 0.5;
          const double t = len2 > 0 ? std::clamp(((cx - ax) * dx + (cy - ay) * dy) / len2, 0.0, 1.0) : 0.0;
          const double ex = ax + t * dx - cx, ey = ay + t * dy - cy;
          if (ex * ex + ey * ey <= half * half) {
            uint8_t* p = px(x, y);
            p[0] = p[1] = p[2] = 0;
          }
        }
    }
  }
  return pic;
}

Expected<std::string> encode_png(const InterpolationPicture& pic) {
  std::string bytes;
  auto sink = [](void* ctx, void* data, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size_t(size));
  };
  if (pic.width <= 0 || pic.height <= 0 || !stbi_write_png_to_func(sink, &bytes, pic.width, pic.height, 4, pic.rgba.data(),
                                                                    pic.width * 4))
    return Error(ErrorKind::Generic, "PNG encoding of a " + std::to_string(pic.width) + "x" + std::to_string(pic.height) +
                                         " picture failed");
  return bytes;
}

std::string interpolation_frame_name(int i) {
  char b[40];
  std::snprintf(b, sizeof b, "interpolation_%03d.png", i);
  return b;
}

Status export_interpolation_frames(const ProfileAutoencoder& ae, const Reconstructor& rec, const ProfileStage& ps,
                                   int a, int b, int frames, const std::string& dir, const ReconstructOptions& opt,
                                   const Progress* progress) {
  const std::string where = "export interpolation to " + dir;
  if (frames < 2) return Error(ErrorKind::InvalidValue, where + ": " + std::to_string(frames) + " frames (at least 2)");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    return Error(ErrorKind::Io, dir + ": cannot create the directory" + (ec ? " (" + ec.message() + ")" : ""));
  for (int i = 0; i < frames; ++i) {
    if (progress) {
      if (progress->cancelled()) return Error(ErrorKind::Cancelled, where + ": cancelled");
      progress->report(double(i) / frames, "frame " + std::to_string(i + 1) + " of " + std::to_string(frames));
    }
    const double t = double(i) / double(frames - 1);
    auto in = compute_interpolation(ae, rec, ps, a, b, t, opt);
    if (!in) return in.error().context(where);
    auto png = encode_png(draw_interpolation(**in));
    if (!png) return png.error().context(where);
    const std::string path = (std::filesystem::path(dir) / interpolation_frame_name(i)).string();
    if (auto st = write_file_atomic(path, *png); !st) return st.error().context(where);
  }
  return {};
}

}  // namespace prismcad
