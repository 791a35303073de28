#include "core/document/reconstruct_stage.h"

#include <chrono>
#include <cmath>
#include <type_traits>
#include <utility>

#include "core/cad/cad_export.h"
#include "core/sketch/solver.h"
#include "core/voxel/normalize.h"

namespace prismcad {

int edited_choice(const ReconstructResult& r, const SketchEdits& edits, int loop) {
  auto it = edits.candidate.find(loop);
  if (it != edits.candidate.end()) return it->second;
  return loop >= 0 && loop < int(r.loops.size()) ? r.loops[size_t(loop)].chosen : -1;
}

const ModelSketch* edited_sketch(const ReconstructResult& r, const SketchEdits& edits, int loop) {
  if (loop < 0 || loop >= int(r.loops.size())) return nullptr;
  auto it = edits.sketch.find(loop);
  if (it != edits.sketch.end()) return &it->second;
  const LoopResult& l = r.loops[size_t(loop)];
  int c = edited_choice(r, edits, loop);
  if (c < 0 || c >= int(l.candidates.size())) return nullptr;
  return &l.candidates[size_t(c)].sketch;
}

Expected<ModelSketch> edit_sketch_parameter(const ReconstructResult& r, const SketchEdits& edits, int loop,
                                            const std::string& name, double value) {
  const std::string where = "set parameter " + name + " of loop " + std::to_string(loop);
  if (loop < 0 || loop >= int(r.loops.size()))
    return Error(ErrorKind::InvalidValue, where + ": there are " + std::to_string(r.loops.size()) + " loops");
  const ModelSketch* cur = edited_sketch(r, edits, loop);
  if (!cur) return Error(ErrorKind::InvalidValue, where + ": the loop has no sketch");
  if (!std::isfinite(value)) return Error(ErrorKind::InvalidValue, where + ": the value is not a finite number");
  bool known = false;
  std::vector<std::pair<std::string, double>> values;
  for (const Dimension& d : cur->sketch.dimensions) {
    values.emplace_back(d.name, d.name == name ? value : d.value);
    known = known || d.name == name;
  }
  if (!known) return Error(ErrorKind::InvalidValue, where + ": sketch " + cur->template_name + " has no such dimension");
  // The current sketch is the starting geometry (warm start); the template's ranges travel with it.
  auto solved = instantiate_template(cur->sketch, values);
  if (!solved) return solved.error().context(where);
  auto ms = make_model_sketch(*solved, cur->translation, cur->scale, cur->fitted_iou);
  if (!ms) return ms.error().context(where);
  ms->template_name = cur->template_name;
  return ms;
}

namespace {

/// Turns off what would move the user's values in a rebuild: the refinement of the model against the
/// input (an option of ReconstructOptions where the reconstruction has that stage).
template <typename T, typename = void>
struct HasRefine : std::false_type {};
template <typename T>
struct HasRefine<T, std::void_t<decltype(std::declval<T&>().refine = false)>> : std::true_type {};

template <typename Options>
void keep_user_values(Options& o) {
  if constexpr (HasRefine<Options>::value) o.refine = false;
}

}  // namespace

Expected<std::shared_ptr<const CadPreview>> compute_cad_preview(const ReconstructResult& base, const SketchEdits& edits,
                                                               const Grid3f& target_sdf, const ReconstructOptions& opt) {
  return compute_cad_preview(base, edits, *grid_deviation_target(target_sdf), opt);
}

Expected<std::shared_ptr<const CadPreview>> compute_cad_preview(const ReconstructResult& base, const SketchEdits& edits,
                                                               const DeviationTarget& target, const ReconstructOptions& opt) {
  auto t0 = std::chrono::steady_clock::now();
  auto out = std::make_shared<CadPreview>();
  out->deviation_source = target.source;
  out->deviation_label = target.label;
  if (edits.empty()) {
    out->result = base;
  } else {
    ReconstructResult r = base;
    int last = -1;
    for (const auto& [loop, cand] : edits.candidate) {
      if (loop < 0 || loop >= int(r.loops.size()) || cand < 0 || cand >= int(r.loops[size_t(loop)].candidates.size()))
        return Error(ErrorKind::InvalidValue, "sketch edits: loop " + std::to_string(loop) + " has no candidate " +
                                                  std::to_string(cand));
      r.loops[size_t(loop)].chosen = cand;
      last = loop;
    }
    for (const auto& [loop, sk] : edits.sketch) {
      if (loop < 0 || loop >= int(r.loops.size()) || r.loops[size_t(loop)].candidates.empty())
        return Error(ErrorKind::InvalidValue, "sketch edits: loop " + std::to_string(loop) + " has no sketch");
      LoopResult& l = r.loops[size_t(loop)];
      l.candidates[size_t(l.chosen)].sketch = sk;
      last = loop;
    }
    ReconstructOptions ro = opt;
    keep_user_values(ro);
    auto rebuilt = rebuild_with_candidate(r, last, r.loops[size_t(last)].chosen, ro);
    if (!rebuilt) return rebuilt.error().context("CAD preview");
    out->result = std::move(*rebuilt);
  }
  out->solid_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const ReconstructResult& r = out->result;
  if (!r.valid || r.solid.empty()) {
    out->note = r.repairs.empty() ? "no valid solid" : "no valid solid: " + r.repairs.back();
  } else {
    auto t1 = std::chrono::steady_clock::now();
    auto mesh = tessellate(r.solid);
    out->tessellate_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    if (!mesh) {
      out->note = mesh.error().message;
    } else {
      // Flat faces shade flat and edges stay sharp (smooth normals across a box's edges depend on
      // the tessellation's arbitrary diagonals).
      out->surface = split_creases(*mesh, 30.0);
      // Against a mesh the preview is coloured per vertex (exact distances): edges a voxel long at most.
      if (target.source == DeviationSource::Mesh && target.max_edge > 0)
        out->surface = subdivide_edges(out->surface, target.max_edge);
      out->deviation.resize(out->surface.vertices.size());
      double sum = 0;
      for (size_t i = 0; i < out->surface.vertices.size(); ++i) {
        double d = target.distance(out->surface.vertices[i]);
        out->deviation[i] = float(d);
        out->max_abs_deviation = std::max(out->max_abs_deviation, std::abs(d));
        sum += std::abs(d);
      }
      if (!out->deviation.empty()) out->mean_abs_deviation = sum / double(out->deviation.size());
    }
  }
  out->rebuild_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return std::shared_ptr<const CadPreview>(std::move(out));
}

}  // namespace prismcad
