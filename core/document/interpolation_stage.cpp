#include "core/document/interpolation_stage.h"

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

}  // namespace prismcad
