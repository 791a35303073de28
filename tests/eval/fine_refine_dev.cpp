// fine_refine_dev: a measurement tool (not a test, not shipped) for the fine refinement
// (core/infer/fine_refine.h) on inputs with a solid ground truth, until the fine input is wired into
// `prismcad eval`. For each input (DeepCAD / Fusion JSON, STEP) at rounding 0 it
//  * loads it as `prismcad eval` does (load_eval_input: the 64³ canonical input and the ground truth),
//  * makes the fine input by voxelizing the ground truth's tessellation with core/mesh's voxelizer
//    at n³ cell centres of the same canonical frame (sdf < 0 inside),
//  * reconstructs without and with the fine input and scores both as `prismcad eval` does (exact
//    Boolean IoU against the ground-truth solid, voxel IoU),
// and writes one JSON line per input. Usage:
//   fine_refine_dev [--n 256] [--voxelizer parity|mesh] [--midpoint] [--planes-only] [--limit K] [--shard i/N] [--out FILE.jsonl] INPUT...
#include <algorithm>
#include <array>
#include <chrono>
#include <sys/resource.h>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/eval/eval_inputs.h"
#include "core/eval/eval_job.h"
#include "core/eval/eval_record.h"
#include "core/infer/fine_refine.h"
#include "core/infer/reconstruct.h"
#include "core/mesh/voxelize.h"

using namespace prismcad;

namespace {

/// Processor time of the whole process (all threads), ms: comparable across runs on a loaded machine.
double cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (double(u.ru_utime.tv_sec) + double(u.ru_stime.tv_sec)) * 1e3 + (double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_usec)) * 1e-3;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

/// The ground truth's surface voxelized at n³ cell centres of the canonical frame: with
/// `--voxelizer mesh` by core/mesh's voxelizer (sdf < 0), else by ray parity along z through the cell
/// centres (closed tessellations only; each triangle's projection covers the centres inside it by the
/// top-left rule, so a centre on an edge shared by two triangles counts once), which is ~100x faster;
/// a part with a ray that crosses an odd number of times falls back to the mesh voxelizer.
bool g_mesh_voxelizer = false;
Expected<FineOccupancy> fine_input(const EvalInput& in, int n) {
  if (in.gt_surface.triangles.empty()) return Error(ErrorKind::InvalidValue, "no ground-truth surface");
  if (!in.to_source.axis_aligned()) return Error(ErrorKind::InvalidValue, "the canonical frame is turned");
  const double h = 64.0 / double(n);
  if (g_mesh_voxelizer) {
    VoxelFrame f;
    f.dims = {n, n, n};
    f.origin = in.to_source.offset;
    const double s = in.to_source.scale * h;
    f.spacing = {s, s, s};
    VoxelizeOptions vo;
    vo.threads = 1;
    vo.exact_band_voxels = 1.0;
    auto v = voxelize(in.gt_surface, f, vo);
    if (!v) return v.error();
    FineOccupancy out(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          if (v->sdf(i, j, k) < 0) out.set(i, j, k);
    return out;
  }
  // Vertices in cell units of the canonical frame (cell centres at integer + 0.5).
  std::vector<Vec3d> p;
  for (const Vec3d& v : in.gt_surface.vertices) p.push_back((v - in.to_source.offset) * (1.0 / (in.to_source.scale * h)));
  std::vector<std::vector<float>> hits(size_t(n) * size_t(n));
  for (const auto& t : in.gt_surface.triangles) {
    Vec3d a = p[size_t(t[0])], b = p[size_t(t[1])], c = p[size_t(t[2])];
    double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (area == 0) continue;
    if (area < 0) {
      std::swap(b, c);
      area = -area;
    }
    // Edge (u -> w) of a CCW triangle: inside is left; a centre on it counts when the edge is a top
    // edge (horizontal, pointing left) or a left edge (pointing down).
    auto edge = [](const Vec3d& u, const Vec3d& w, double x, double y) {
      const double e = (w.x - u.x) * (y - u.y) - (w.y - u.y) * (x - u.x);
      if (e != 0) return e > 0;
      const double dx = w.x - u.x, dy = w.y - u.y;
      return (dy == 0 && dx < 0) || dy < 0;
    };
    const int i0 = std::max(0, int(std::ceil(std::min({a.x, b.x, c.x}) - 0.5)));
    const int i1 = std::min(n - 1, int(std::floor(std::max({a.x, b.x, c.x}) - 0.5)));
    const int j0 = std::max(0, int(std::ceil(std::min({a.y, b.y, c.y}) - 0.5)));
    const int j1 = std::min(n - 1, int(std::floor(std::max({a.y, b.y, c.y}) - 0.5)));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        const double x = i + 0.5, y = j + 0.5;
        if (!edge(a, b, x, y) || !edge(b, c, x, y) || !edge(c, a, x, y)) continue;
        // Barycentric z.
        const double wa = ((b.x - x) * (c.y - y) - (b.y - y) * (c.x - x)) / area;
        const double wb = ((c.x - x) * (a.y - y) - (c.y - y) * (a.x - x)) / area;
        hits[size_t(i) * size_t(n) + size_t(j)].push_back(float(wa * a.z + wb * b.z + (1 - wa - wb) * c.z));
      }
  }
  FineOccupancy out(n);
  long odd = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      auto& z = hits[size_t(i) * size_t(n) + size_t(j)];
      if (z.size() % 2) {
        ++odd;
        continue;
      }
      std::sort(z.begin(), z.end());
      for (size_t q = 0; q + 1 < z.size(); q += 2) {
        const int k0 = std::max(0, int(std::ceil(z[q] - 0.5))), k1 = std::min(n - 1, int(std::floor(z[q + 1] - 0.5)));
        for (int k = k0; k <= k1; ++k) out.set(i, j, k);
      }
    }
  if (odd > 0) {  // a ray through a vertex or a gap: the mesh voxelizer's votes decide instead
    g_mesh_voxelizer = true;
    auto v = fine_input(in, n);
    g_mesh_voxelizer = false;
    return v;
  }
  return out;
}

nlohmann::json scored(const ReconstructResult& r, const EvalInput& in, const EvalJobOptions& opt, double ms) {
  EvalRecord rec;
  score_reconstruction(r, in, opt, rec);
  nlohmann::json j;
  j["valid"] = rec.valid;
  j["exact_iou"] = rec.exact_iou ? *rec.exact_iou : -1.0;
  j["voxel_iou"] = rec.voxel_iou ? *rec.voxel_iou : -1.0;
  j["model_iou"] = r.model_iou;
  j["ms"] = ms;
  j["refine_ms"] = r.timings.refine_ms;
  j["fine_ms"] = r.timings.fine_ms;
  if (r.refine.fine.n > 0) {
    j["fine_iou_before"] = r.refine.fine.iou_before;
    j["fine_iou_after"] = r.refine.fine.iou_after;
    j["fine_changes"] = r.refine.fine.changes.size();
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 256, limit = -1, shard = 0, shards = 1;
  bool midpoint = false, planes_only = false;
  std::string out_path;
  std::vector<std::string> args;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--n" && a + 1 < argc) n = std::stoi(argv[++a]);
    else if (s == "--voxelizer" && a + 1 < argc) g_mesh_voxelizer = std::string(argv[++a]) == "mesh";
    else if (s == "--midpoint") midpoint = true;
    else if (s == "--planes-only") planes_only = true;
    else if (s == "--limit" && a + 1 < argc) limit = std::stoi(argv[++a]);
    else if (s == "--out" && a + 1 < argc) out_path = argv[++a];
    else if (s == "--shard" && a + 1 < argc) {
      auto p = parse_shard(argv[++a]);
      if (!p) {
        std::fprintf(stderr, "%s\n", p.error().message.c_str());
        return 2;
      }
      shard = p->first;
      shards = p->second;
    } else args.push_back(s);
  }
  auto inputs = expand_inputs(args);
  if (!inputs || inputs->empty()) {
    std::fprintf(stderr, "fine_refine_dev: no inputs%s\n", inputs ? "" : (": " + inputs.error().message).c_str());
    return 2;
  }
  std::vector<std::string> files = *inputs;
  if (limit > 0 && int(files.size()) > limit) files.resize(size_t(limit));
  files = shard_inputs(files, shard, shards);
  const std::string assets = PRISMCAD_ASSETS_DIR;
  auto rec = Reconstructor::load({assets + "/weights/extrusion_net.pt", assets + "/weights/profile_ae.pt",
                                  assets + "/templates/retrieval_index.bin", assets + "/templates"});
  if (!rec) {
    std::fprintf(stderr, "fine_refine_dev: %s\n", rec.error().message.c_str());
    return 2;
  }
  std::ofstream out;
  if (!out_path.empty()) out.open(out_path, std::ios::app);
  EvalJobOptions opt;
  opt.reconstruct.fine_refine.nearest_consistent = !midpoint;
  opt.reconstruct.fine_refine.sketches = !planes_only;
  for (const std::string& file : files) {
    nlohmann::json line;
    line["input"] = file;
    line["n"] = n;
    EvalJob job{file, 0.0, true};
    auto in = load_eval_input(job, opt.input);
    if (!in) {
      line["error"] = in.error().message;
    } else {
      auto t0 = std::chrono::steady_clock::now();
      auto fine = fine_input(*in, n);
      line["fine_input_ms"] = ms_since(t0);
      if (!fine) {
        line["error"] = "fine input: " + fine.error().message;
      } else {
        line["fine_cells"] = fine->count();
        const auto shared = std::make_shared<const FineOccupancy>(std::move(*fine));
        auto t1 = std::chrono::steady_clock::now();
        const double c0 = cpu_ms();
        auto r0 = rec->run(in->input_sdf, CanonicalTransform{}, opt.reconstruct);
        const double ms0 = ms_since(t1), cpu0 = cpu_ms() - c0;
        auto t2 = std::chrono::steady_clock::now();
        const double c1 = cpu_ms();
        auto r1 = rec->run(in->input_sdf, CanonicalTransform{}, opt.reconstruct, nullptr, shared);
        const double ms1 = ms_since(t2), cpu1 = cpu_ms() - c1;
        if (r0) {
          line["without"] = scored(*r0, *in, opt, ms0);
          line["without"]["cpu_ms"] = cpu0;
          // The model built without the fine input, scored against it (what the fine stage starts from
          // when the same pair is built).
          auto v = FineModelVoxelizer::create(r0->model, *shared);
          line["without"]["fine_iou"] = v ? v->iou() : -1.0;
        } else {
          line["without"] = {{"error", r0.error().message}};
        }
        if (r1) {
          line["with"] = scored(*r1, *in, opt, ms1);
          line["with"]["cpu_ms"] = cpu1;
          auto v = FineModelVoxelizer::create(r1->model, *shared);
          line["with"]["fine_iou_final"] = v ? v->iou() : -1.0;  // after snapping and the build's repairs
          if (std::getenv("FINE_DEBUG")) {
            line["with"]["changes"] = r1->refine.fine.changes;
            line["with"]["repairs"] = r1->repairs;
            std::array<double, 3> lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
            for (const Vec3d& q : in->gt_surface.vertices) {
              const Vec3d c = (q - in->to_source.offset) * (1.0 / in->to_source.scale);
              for (int d = 0; d < 3; ++d) lo[size_t(d)] = std::min(lo[size_t(d)], c[d]), hi[size_t(d)] = std::max(hi[size_t(d)], c[d]);
            }
            line["with"]["gt_lo"] = lo;
            line["with"]["gt_hi"] = hi;
            line["with"]["orientation"] = r1->model.orientation.name();
            line["with"]["model"] = r1->model.extrusions.size();
            line["with"]["planes"] = {r1->model.extrusions[0].start, r1->model.extrusions[0].end};
            const Box3d b = r1->solid.bounds();
            line["with"]["solid_bounds"] = {b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z};
          }
        } else {
          line["with"] = {{"error", r1.error().message}};
        }
      }
    }
    const std::string text = line.dump();
    std::printf("%s\n", text.c_str());
    std::fflush(stdout);
    if (out) out << text << "\n" << std::flush;
  }
  return 0;
}
