// Profile fitting, the second stage of Reconstructor::run (reconstruct_stages.h): the loops of a pair's
// decoded profile images and of the input's optimal profiles, embedded, retrieved and fitted.
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/infer/fine_refine.h"
#include "core/infer/planes.h"
#include "core/infer/reconstruct_stages.h"
#include "core/infer/refine_model.h"
#include "core/recipe/orientation.h"

namespace prismcad {
namespace reconstruct_stages {

bool better(const LoopCandidate& a, const LoopCandidate& b) {
  if (a.score != b.score) return a.score > b.score;
  return a.embedding_distance < b.embedding_distance;
}

/// Euclidean distance of the index's entry `entry` to the loop's embedding.
double embedding_distance(const Reconstructor::Impl& im, size_t entry, const std::vector<float>& emb) {
  double d = 0;
  const float* e = im.index.embedding(entry);
  for (int j = 0; j < im.index.dim && size_t(j) < emb.size(); ++j) d += (double(e[j]) - emb[size_t(j)]) * (double(e[j]) - emb[size_t(j)]);
  return std::sqrt(d);
}

/// The bounding box of a mask's pixels (indices, inclusive) and how many there are (0: hi < lo).
struct PixelBox {
  int lo[2] = {0, 0}, hi[2] = {-1, -1};
  long count = 0;
};
PixelBox pixel_box(const Grid2u8& mask) {
  PixelBox b;
  b.lo[0] = mask.nu(), b.lo[1] = mask.nv();
  for (int i = 0; i < mask.nu(); ++i)
    for (int j = 0; j < mask.nv(); ++j)
      if (mask(i, j)) {
        b.lo[0] = std::min(b.lo[0], i), b.hi[0] = std::max(b.hi[0], i);
        b.lo[1] = std::min(b.lo[1], j), b.hi[1] = std::max(b.hi[1], j);
        ++b.count;
      }
  return b;
}

/// ReconstructOptions::round_corners: a loop whose mask fills its bounding box but for its corners gets
/// a candidate with round corners where the mask shows them. Each corner's radius is read from the
/// pixels the mask lacks in a square at that corner of its box (a tangent arc of radius r cuts
/// (1 - pi/4) r^2 off it); the corners whose radius reaches round_corner_min voxels and half the
/// largest are round, and their pattern picks the library's template and quarter turn (all four:
/// rounded_rectangle, or a slot where they round off the shorter side; two beside each other:
/// ..._two_corners; two opposite: ..._diagonal; one: ..._one_corner; three: all four). It starts from
/// the box and the corners' mean radius, placed by a pose-only fit, and competes with the others: the
/// loop choice's boundary refit fits its dimensions to the input's surface and decides, where its extra
/// dimension and curves cost more than sharp corners are off. Retrieval seldom offers these templates
/// where the corners are small beside the sides, as their embeddings lie among the rectangles', and at
/// their default proportions their pose-only fits never rank high enough for the full fit.
void add_rounded_corners(const Reconstructor::Impl& im, const Grid2u8& mask, const PixelBox& box, const RasterFrame& frame,
                         const std::vector<float>& emb, const ReconstructOptions& opt, LoopResult& lr) {
  if (lr.candidates.empty() || box.count == 0) return;
  // The mask's bounding box in pixels: a rounded rectangle's straight edges reach it.
  const int* lo = box.lo;
  const int* hi = box.hi;
  const int nu = hi[0] - lo[0] + 1, nv = hi[1] - lo[1] + 1;
  const double w = nu * std::abs(frame.scale), h = nv * std::abs(frame.scale);
  // Per corner, the pixels the mask lacks in the square of `side` pixels at that corner of its box: a
  // tangent arc of radius r cuts (1 - pi/4) r^2 off it. Corners are numbered counter-clockwise from
  // (lo, lo) in the placement frame; a quarter turn of a template moves its corner k to k + 1.
  const int side = std::max(1, int(0.3 * std::min(nu, nv)));
  double radius[4] = {0, 0, 0, 0};
  const Vec2d centre = frame.to_sketch({lo[0] + 0.5 * nu, lo[1] + 0.5 * nv});
  long in_corners = 0;
  for (int cu = 0; cu < 2; ++cu)
    for (int cv = 0; cv < 2; ++cv) {
      const int i0 = cu ? hi[0] - side + 1 : lo[0], j0 = cv ? hi[1] - side + 1 : lo[1];
      int inside = 0;
      for (int i = i0; i < i0 + side; ++i)
        for (int j = j0; j < j0 + side; ++j) inside += mask(i, j) ? 1 : 0;
      in_corners += inside;
      const Vec2d q = frame.to_sketch({i0 + 0.5 * side, j0 + 0.5 * side});
      const bool right = q.x > centre.x, top = q.y > centre.y;
      const int k = top ? (right ? 2 : 3) : (right ? 1 : 0);
      radius[k] = std::sqrt(double(side * side - inside) / (1.0 - M_PI / 4.0)) * std::abs(frame.scale);
    }
  // Only a mask that fills its box but for the corners is a rectangle whose corners may be round.
  const long away = long(nu) * nv - 4L * side * side;
  if (away <= 0 || double(box.count - in_corners) < opt.round_corner_fill * double(away)) return;
  double largest = 0;
  for (double r : radius) largest = std::max(largest, r);
  const double min_radius = std::max(opt.round_corner_min, 0.5 * largest);
  int round = 0, count = 0;
  double mean = 0;
  for (int k = 0; k < 4; ++k)
    if (radius[k] >= min_radius) round |= 1 << k, ++count, mean += radius[k];
  if (count == 0) return;
  mean /= count;
  // The pattern's template and quarter turn: ..._two_corners rounds corners 2 and 3 unturned,
  // ..._diagonal 0 and 2, ..._one_corner 2.
  auto turned_mask = [](int m, int q) { return ((m << q) | (m >> (4 - q))) & 15; };
  std::string name = "rounded_rectangle";
  int turns = 0;
  if (count == 2 || count == 1) {
    const std::pair<const char*, int> patterns[] = {{"rounded_rectangle_two_corners", 0b1100}, {"rounded_rectangle_diagonal", 0b0101},
                                                    {"rounded_rectangle_one_corner", 0b0100}};
    bool found = false;
    for (const auto& [n, m] : patterns)
      for (int q = 0; q < 4 && !found; ++q)
        if (turned_mask(m, q) == round) name = n, turns = q, found = true;
  }
  // Four corners that round off most of the shorter side (the estimate of a semicircle's radius is
  // 0.47 of it, of a radius of 0.4 of it 0.395): the ends are semicircles, a slot.
  const bool slot = count == 4 && mean >= 0.4 * std::min(w, h);
  if (slot) name = "slot", turns = h > w ? 1 : 0;
  auto tmpl_it = im.turned.find({name, turns});
  auto entry_it = im.default_entry.find(name);
  if (tmpl_it == im.turned.end() || entry_it == im.default_entry.end()) return;
  const Sketch& tmpl = tmpl_it->second;
  // The template's own units (its default width along its own x), so that its dimension ranges hold;
  // a quarter turn swaps what width and height measure.
  const double tw = turns % 2 ? h : w, th = turns % 2 ? w : h;
  // A slot's width is its shorter side and its length the distance of its ends' centres.
  const double sw = std::min(w, h), sl = std::max(w, h) - sw;
  double unit = 1.0;
  for (const auto& d : tmpl.dimensions)
    if (d.name == "width" && d.value > 0) unit = d.value / (slot ? sw : tw);
  std::vector<std::pair<std::string, double>> values;
  for (const auto& d : tmpl.dimensions) {
    if (d.name == "width") values.emplace_back(d.name, (slot ? sw : tw) * unit);
    else if (d.name == "height" && !slot) values.emplace_back(d.name, th * unit);
    else if (d.name == "radius" && !slot) values.emplace_back(d.name, mean * unit);
    else if (d.name == "length" && slot) values.emplace_back(d.name, sl * unit);
    else return;  // a template this rule does not know how to start
  }
  FitOptions pose = opt.fit;
  pose.fit_dimensions = false;
  pose.max_evaluations = opt.pose_evaluations;
  pose.restarts = 1;
  auto fr = fit_sketch(tmpl, values, mask, frame, pose);
  if (!fr || lr.candidates.front().fitted_iou - fr->iou > opt.loop_choice.iou_window) return;
  LoopCandidate c;
  c.template_name = name;
  c.quarter_turns = turns;
  c.embedding_distance = embedding_distance(im, size_t(entry_it->second), emb);
  c.retrieved = false;
  c.pose_iou = c.fitted_iou = fr->iou;
  c.sketch = std::move(fr->sketch);
  c.score = c.fitted_iou - opt.dimension_penalty * double(c.sketch.parameters.size());
  lr.candidates.push_back(std::move(c));
  std::stable_sort(lr.candidates.begin(), lr.candidates.end(), better);
}

/// Search and fits of one loop whose embedding is `emb`.
LoopResult fit_one(const Reconstructor::Impl& im, const Grid2u8& mask, const RasterFrame& frame, const std::vector<float>& emb,
                   const ReconstructOptions& opt, Reconstructor::LoopTimings& t, const Grid2f* sdf, bool hole, bool surface) {
  auto tl = Clock::now();
  LoopResult lr;
  lr.hole = hole;
  auto hits = nearest_entries(im.index, emb, opt.retrieval_k);
  const size_t retrieved_count = hits.size();
  for (const std::string& name : opt.always_try) {
    auto it = im.default_entry.find(name);
    if (it == im.default_entry.end()) continue;
    bool present = false;
    for (const auto& h : hits)
      present = present || (im.index.entries[size_t(h.entry)].template_name == name && im.index.entries[size_t(h.entry)].quarter_turns == 0);
    if (present) continue;
    hits.push_back({it->second, embedding_distance(im, size_t(it->second), emb)});
  }
  t.search_ms += ms_since(tl);
  auto tf = Clock::now();
  FitOptions pose = opt.fit;
  pose.fit_dimensions = false;
  pose.max_evaluations = opt.pose_evaluations;
  pose.restarts = 1;
  std::vector<size_t> entry_of;
  for (const RetrievalHit& h : hits) {
    const RetrievalEntry& e = im.index.entries[size_t(h.entry)];
    auto fr = fit_sketch(*im.entry_template[size_t(h.entry)], im.entry_values[size_t(h.entry)], mask, frame, pose);
    if (!fr) continue;  // a variation that does not solve as given: not a candidate
    LoopCandidate c;
    c.template_name = e.template_name;
    c.variation = e.variation;
    c.quarter_turns = e.quarter_turns;
    c.embedding_distance = h.distance;
    c.retrieved = size_t(&h - hits.data()) < retrieved_count;
    c.pose_iou = c.fitted_iou = fr->iou;
    c.sketch = std::move(fr->sketch);
    c.score = c.fitted_iou - opt.dimension_penalty * double(c.sketch.parameters.size());
    lr.candidates.push_back(std::move(c));
    entry_of.push_back(size_t(h.entry));
  }
  // The best by pose-only IoU get the full fit.
  std::vector<size_t> order(lr.candidates.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return better(lr.candidates[a], lr.candidates[b]); });
  const size_t nfit = std::min<size_t>(size_t(std::max(0, opt.fit_candidates)), order.size());
  for (size_t oi = 0; oi < nfit; ++oi) {
    LoopCandidate& c = lr.candidates[order[oi]];
    const size_t entry = entry_of[order[oi]];
    auto fr = fit_sketch(*im.entry_template[entry], im.entry_values[entry], mask, frame, opt.fit);
    if (!fr || fr->iou < c.pose_iou) continue;  // keep the pose-only fit when the full fit does no better
    c.fitted = true;
    c.fitted_iou = fr->iou;
    c.sketch = std::move(fr->sketch);
    c.score = c.fitted_iou - opt.dimension_penalty * double(c.sketch.parameters.size());
  }
  std::stable_sort(lr.candidates.begin(), lr.candidates.end(), better);
  const PixelBox box = pixel_box(mask);
  if (opt.round_corners) add_rounded_corners(im, mask, box, frame, emb, opt, lr);
  // The mask's extent in voxels (its bounding box's longer side).
  auto mask_size = [&] {
    return box.count == 0 ? 0.0 : double(std::max(box.hi[0] - box.lo[0], box.hi[1] - box.lo[1]) + 1) * std::abs(frame.scale);
  };
  const double polygon_below = hole ? opt.polygon_below_hole : opt.polygon_below;
  if (sdf && polygon_below > 0 && (lr.candidates.empty() || lr.candidates.front().fitted_iou < polygon_below) &&
      mask_size() >= opt.polygon_min_size) {
    // No template fits the loop well: its own outline as a polygon sketch (polygon_sketch.h), placed
    // where it was traced (frame coordinates are the placement's). With arcs, the outline of straight
    // edges competes too (the loop choice compares the two), so an arc fit that misses the outline
    // does not replace the edges that follow it. A candidate whose IoU with the mask is below
    // `min_iou` is left out; returns the IoU of the one added, -1 when none is.
    auto add_polygon = [&](const PolygonSketchOptions& po, double min_iou, double strict_iou) -> double {
      std::vector<std::pair<std::string, double>> values;
      auto poly = polygon_sketch(*sdf, frame, po, &values);
      auto profile = poly ? sketch_profile(*poly) : Expected<Profile>(poly.error());
      if (profile && po.arcs && poly->arcs.empty()) return -1;  // no arc found: the straight outline already competes
      if (!profile) return -1;
      LoopCandidate c;
      c.template_name = polygon_template_name();
      c.retrieved = false;
      c.fitted = true;
      c.sketch.template_name = c.template_name;
      c.sketch.parameters = values;
      c.sketch.sketch = std::move(*poly);
      c.sketch.profile = std::move(*profile);
      c.pose_iou = c.fitted_iou = c.sketch.fitted_iou = mask_iou(rasterize_mask(c.sketch.profile, frame), mask);
      if (c.fitted_iou < min_iou) return -1;
      c.needs_surface = c.fitted_iou < strict_iou;
      const double iou = c.fitted_iou;
      c.score = c.fitted_iou - opt.dimension_penalty * double(c.sketch.parameters.size());
      lr.candidates.push_back(std::move(c));
      std::stable_sort(lr.candidates.begin(), lr.candidates.end(), better);
      return iou;
    };
    PolygonSketchOptions straight = opt.polygon;
    straight.arcs = false;
    const double straight_iou = add_polygon(straight, -1, -1);
    // The outline with arcs competes only when it traces the mask about as well as the straight one
    // (polygon_arc_max_loss): it has fewer dimensions, so the loop choice's cost per dimension prefers
    // it, also where an arc spans a bend it does not follow. Where the loop choice judges by the input's
    // surface, it competes within the choice's IoU window, and the surface decides (needs_surface).
    if (opt.polygon.arcs) {
      const double strict = straight_iou >= 0 ? straight_iou - opt.polygon_arc_max_loss : -1;
      const double loose = straight_iou >= 0 && surface ? straight_iou - opt.loop_choice.iou_window : strict;
      add_polygon(opt.polygon, loose, strict);
    }
  }
  t.fit_ms += ms_since(tf);
  lr.seconds = ms_since(tl) / 1000.0;
  return lr;
}

/// Loops, retrieval and fits of one pair.
Expected<PairAttempt> fit_pair(const Reconstructor::Impl& im, const RankedHead& pair, const ReconstructOptions& opt,
                               ReconstructTimings& t, const Progress* progress) {
  PairAttempt out;
  const HeadResult& r = pair.result;
  const Recipe& recipe = recipe_at(r.recipe);
  auto t0 = Clock::now();
  std::vector<ProfileLoop> loops;
  std::vector<int> loop_extrusion, empty;
  for (int e = 0; e < recipe.num_extrusions(); ++e) {
    if (size_t(e) >= r.profiles.size()) return Error(ErrorKind::InvalidValue, "reconstruct: the pair kept no profile images");
    auto pl = extract_profile_loops(r.profiles[size_t(e)], opt.loops);
    if (!pl) return pl.error().context("extrusion " + std::to_string(e));
    if (pl->loops.empty()) {
      empty.push_back(e);
      continue;
    }
    for (auto& l : pl->loops) {
      loops.push_back(std::move(l));
      loop_extrusion.push_back(e);
    }
  }
  t.loops_ms += ms_since(t0);
  if (!empty.empty()) {
    std::vector<int> keep;
    for (int e = 0; e < recipe.num_extrusions(); ++e)
      if (std::find(empty.begin(), empty.end(), e) == empty.end()) keep.push_back(e);
    if (reduced_recipe_of(recipe, keep) < 0) {
      out.failure = "extrusion " + std::to_string(empty.front()) + " decodes no loop" +
                    (empty.front() == 0 ? "" : " (and no recipe is the same without it)");
      return out;
    }
  }

  auto t1 = Clock::now();
  std::vector<Grid2f> sdfs;
  for (const auto& l : loops) sdfs.push_back(l.query_sdf);
  auto emb = im.ae.encode(sdfs);
  if (!emb) return emb.error().context("reconstruct: embedding loops");
  t.retrieval_ms += ms_since(t1);

  for (size_t li = 0; li < loops.size(); ++li) {
    if (progress && progress->cancelled()) return Error(ErrorKind::Cancelled, "reconstruct: cancelled");
    const ProfileLoop& loop = loops[li];
    Reconstructor::LoopTimings lt;
    LoopResult lr = fit_one(im, loop.query_mask, loop.frame, (*emb)[li], opt, lt, &loop.query_sdf, loop.hole);
    t.retrieval_ms += lt.search_ms;
    t.fit_ms += lt.fit_ms;
    lr.extrusion = loop_extrusion[li];
    lr.component = loop.component;
    lr.pixels = loop.pixels;
    if (lr.candidates.empty()) {
      out.failure = "extrusion " + std::to_string(lr.extrusion) + ": no retrieved template fits a loop";
      return out;
    }
    out.loops.push_back(std::move(lr));
  }
  return out;
}

/// Loops of one profile image, embedded, retrieved and fitted (fit_one), tagged with extrusion e; with
/// `field` (the input's, loop_choice.h) each loop's candidates are chosen by it.
Expected<std::vector<LoopResult>> fit_image_loops(const Reconstructor::Impl& im, const Grid2f& image, const ProfileLoopOptions& lo,
                                                  int e, const ReconstructOptions& opt, ReconstructTimings& t,
                                                  const Grid2f* field) {
  auto t0 = Clock::now();
  auto pl = extract_profile_loops(image, lo);
  if (!pl) return pl.error();
  t.loops_ms += ms_since(t0);
  std::vector<LoopResult> out;
  if (pl->loops.empty()) return out;
  auto t1 = Clock::now();
  std::vector<Grid2f> sdfs;
  for (const auto& l : pl->loops) sdfs.push_back(l.query_sdf);
  auto emb = im.ae.encode(sdfs);
  if (!emb) return emb.error().context("embedding loops");
  t.retrieval_ms += ms_since(t1);
  for (size_t li = 0; li < pl->loops.size(); ++li) {
    const ProfileLoop& loop = pl->loops[li];
    Reconstructor::LoopTimings lt;
    LoopResult lr = fit_one(im, loop.query_mask, loop.frame, (*emb)[li], opt, lt, &loop.query_sdf, loop.hole,
                            field != nullptr && opt.loop_choice.enabled);
    t.retrieval_ms += lt.search_ms;
    t.fit_ms += lt.fit_ms;
    if (lr.candidates.empty()) return std::vector<LoopResult>();  // a loop nothing fits: not usable
    if (field) {
      auto tc = Clock::now();
      choose_by_boundary(lr, *field, opt.loop_choice);
      t.fit_ms += ms_since(tc);
    }
    lr.extrusion = e;
    lr.component = loop.component;
    lr.pixels = loop.pixels;
    out.push_back(std::move(lr));
  }
  return out;
}

/// Loop extraction from an optimal profile (64², one pixel per voxel column, -1 inside).
ProfileLoopOptions input_loop_options(const ReconstructOptions& opt) {
  ProfileLoopOptions lo = opt.loops;
  lo.image_origin = 0.0;  // pixel p covers [p, p + 1]
  lo.image_spacing = 1.0;
  // Specks under 8 voxel columns are where a rounded input and the prisms disagree, not features.
  lo.min_pixels = std::max(8, opt.loops.min_pixels / 4);
  lo.threshold = 0.0f;
  lo.inside_below = true;
  return lo;
}

FineProfileImage fine_profile_image(const std::vector<uint8_t>& mask, const FineOccupancy& recipe_fine, const ModelExtrusion& x,
                                    const ReconstructOptions& opt) {
  FineProfileImage out;
  const int n = recipe_fine.n;
  const double h = recipe_fine.cell();
  out.image = Grid2f(n, n, 1.0f);
  for (size_t c = 0; c < mask.size() && c < out.image.size(); ++c)
    if (mask[c]) out.image.data()[c] = -1.0f;
  out.loops = input_loop_options(opt);
  out.loops.image_spacing = h;  // pixel p covers [p h, (p + 1) h]
  out.loops.min_pixels = std::max(1, int(std::lround(opt.fine_min_area / (h * h))));
  if (auto f = fine_extrusion_field(recipe_fine, x.axis, x.start, x.end, opt.loop_choice)) out.field = std::move(*f);
  return out;
}

namespace {

/// Whether the input's profiles are taken at the fine resolution (ReconstructOptions::fine_profiles).
bool use_fine(const FineOccupancy* fine, const ReconstructOptions& opt) {
  return opt.fine_profiles && fine && !fine->empty() && fine->n % 64 == 0;
}

/// n² mask of a 64² one (each 64² column covers (n / 64)² fine columns).
std::vector<uint8_t> upsample_mask(const std::vector<uint8_t>& mask, int n) {
  const int f = n / 64;
  std::vector<uint8_t> out(size_t(n) * size_t(n), 0);
  for (int u = 0; u < n; ++u)
    for (int v = 0; v < n; ++v) out[size_t(u) * size_t(n) + size_t(v)] = mask[size_t(u / f) * 64 + size_t(v / f)];
  return out;
}

/// fit_image_loops on the fine profile `fmask` of extrusion x (fine_profile_image); the loops' extrusion
/// is tagged e.
Expected<std::vector<LoopResult>> fit_fine_loops(const Reconstructor::Impl& im, const std::vector<uint8_t>& fmask,
                                                 const FineOccupancy& recipe_fine, const ModelExtrusion& x, int e,
                                                 const ReconstructOptions& opt, ReconstructTimings& t) {
  auto t0 = Clock::now();
  const FineProfileImage fi = fine_profile_image(fmask, recipe_fine, x, opt);
  t.loops_ms += ms_since(t0);
  return fit_image_loops(im, fi.image, fi.loops, e, opt, t, fi.field.empty() ? nullptr : &fi.field);
}

}  // namespace

/// The input-profile stage (ReconstructOptions::input_profiles): extrusion by extrusion, the loops of
/// the IoU-optimal profile given the input replace the decoded ones when the model gets closer to the
/// input. The planes are first searched against the input (refine_model, planes only) so that the
/// optimal profiles are taken between planes where the part is.
Status input_profile_loops(const Reconstructor::Impl& im, const RankedHead& pair, std::vector<LoopResult>& loops,
                           const Grid3f& input, const CanonicalTransform& tr, const ReconstructOptions& opt,
                           ReconstructTimings& t, std::vector<std::string>& notes, const FineOccupancy* fine) {
  auto m = assemble(pair, loops, tr, nullptr);
  if (!m) return {};  // the build reports it
  RefineOptions planes_only = opt.refine_options;
  planes_only.sketches = false;
  planes_only.rounds = 1;
  if (auto r = refine_model(*m, input, planes_only); !r) return {};
  auto vox = ModelVoxelizer::create(*m, input);
  if (!vox) return {};
  double current = vox->iou();
  const std::vector<int> keep = kept_extrusions(recipe_at(pair.result.recipe), loops);
  const ProfileLoopOptions lo = input_loop_options(opt);
  const Grid3f recipe_sdf = to_recipe_frame(input, m->orientation);
  // The fine profiles: the model's fine voxelization (its planes as just searched), whose optimal
  // profile of an extrusion is the fine one given the others.
  std::optional<FineModelVoxelizer> fvox;
  if (use_fine(fine, opt)) {
    auto tf = Clock::now();
    if (auto f = FineModelVoxelizer::create(*m, *fine)) fvox = std::move(*f);
    t.loops_ms += ms_since(tf);
  }
  for (size_t ke = 0; ke < keep.size(); ++ke) {
    const std::vector<uint8_t> mask = vox->optimal_profile(int(ke));
    // Nothing to gain where the decoded loops already give the optimal profile (at the fine resolution
    // with fine profiles: at 64² a hole of a few voxel columns is under the skip's share).
    std::vector<uint8_t> fmask;
    if (fvox) {
      auto tf = Clock::now();
      fmask = fvox->optimal_profile(int(ke));
      t.loops_ms += ms_since(tf);
    }
    const std::vector<uint8_t>& opt_mask = fvox ? fmask : mask;
    const std::vector<uint8_t>& cur_mask = fvox ? fvox->profile(int(ke)) : vox->profile(int(ke));
    long same = 0, either = 0;
    for (size_t c = 0; c < opt_mask.size() && c < cur_mask.size(); ++c) {
      same += opt_mask[c] && cur_mask[c];
      either += opt_mask[c] || cur_mask[c];
    }
    if (either == 0 || double(same) / double(either) >= opt.input_profile_skip_iou) continue;
    Grid2f image(64, 64, 1.0f);
    for (size_t c = 0; c < mask.size(); ++c)
      if (mask[c]) image.data()[c] = -1.0f;
    const ModelExtrusion& xk = m->extrusions[ke];
    Expected<std::vector<LoopResult>> fitted = std::vector<LoopResult>();
    bool outer = false;
    if (fvox) {
      fitted = fit_fine_loops(im, fmask, fvox->input(), xk, keep[ke], opt, t);
      if (!fitted) return fitted.error().context("fine input profile of extrusion " + std::to_string(keep[ke]));
      for (const auto& l : *fitted) outer = outer || !l.hole;
    }
    if (!outer) {  // no fine input, or its profile gives no outer loop: the 64² one
      auto field = extrusion_field(recipe_sdf, xk.axis, xk.start, xk.end, opt.loop_choice);
      fitted = fit_image_loops(im, image, lo, keep[ke], opt, t, field ? &*field : nullptr);
      if (!fitted) return fitted.error().context("input profile of extrusion " + std::to_string(keep[ke]));
      for (const auto& l : *fitted) outer = outer || !l.hole;
    }
    if (!outer) continue;
    std::vector<LoopResult> trial;
    for (const auto& l : loops)
      if (l.extrusion != keep[ke]) trial.push_back(l);
    for (auto& l : *fitted) {
      l.from_input = true;
      trial.push_back(l);
    }
    std::stable_sort(trial.begin(), trial.end(), [](const LoopResult& a, const LoopResult& b) { return a.extrusion < b.extrusion; });
    auto m2 = assemble(pair, trial, tr, nullptr);
    if (!m2 || m2->recipe != m->recipe) continue;
    for (size_t x = 0; x < m2->extrusions.size(); ++x) {
      m2->extrusions[x].start = m->extrusions[x].start;
      m2->extrusions[x].end = m->extrusions[x].end;
    }
    auto v2 = ModelVoxelizer::create(*m2, input);
    if (!v2) continue;
    const double iou = v2->iou();
    if (iou > current + 1e-4) {
      notes.push_back("extrusion " + std::to_string(keep[ke]) + ": loops from the input's profile (model IoU " + std::to_string(current) +
                      " -> " + std::to_string(iou) + ")");
      loops = std::move(trial);
      *m = std::move(*m2);
      *vox = std::move(*v2);
      current = iou;
      if (fvox) fvox->set_profile(int(ke), FineModelVoxelizer::extrusion_mask(m->extrusions[ke], fvox->n()));
    }
  }
  return {};
}

Expected<std::vector<LoopResult>> fit_single(const Reconstructor::Impl& im, const RankedHead& pair, const Grid3f& canonical_sdf,
                                             const CanonicalTransform& tr, const ReconstructOptions& opt, ReconstructTimings& t,
                                             const FineOccupancy* fine) {
  ParametricModel m;
  m.recipe = 0;
  m.orientation = pair.result.orient;
  m.transform = tr;
  ModelExtrusion x;
  x.axis = Axis::Z;
  x.op = BoolOp::New;
  m.extrusions.push_back(x);
  auto vox = ModelVoxelizer::create(m, canonical_sdf);
  if (!vox) return vox.error();
  const OccupancyExtent extent = occupancy_extent(to_recipe_frame(ModelVoxelizer::input_occupancy(canonical_sdf), m.orientation));
  if (extent.empty()) return std::vector<LoopResult>();
  vox->set_planes(0, extent.lo[2], extent.hi[2]);
  Expected<std::vector<LoopResult>> fitted_loops = std::vector<LoopResult>();
  bool outer = false;
  if (use_fine(fine, opt)) {
    m.extrusions[0].start = extent.lo[2];
    m.extrusions[0].end = extent.hi[2];
    auto tf = Clock::now();
    auto fvox = FineModelVoxelizer::create(m, *fine);
    if (!fvox) return fvox.error().context(pair_tag(pair) + ": fine input profile");
    const std::vector<uint8_t> fmask = fvox->optimal_profile(0);
    t.loops_ms += ms_since(tf);
    fitted_loops = fit_fine_loops(im, fmask, fvox->input(), m.extrusions[0], 0, opt, t);
    if (!fitted_loops) return fitted_loops.error().context(pair_tag(pair) + ": fine input profile");
    for (const auto& l : *fitted_loops) outer = outer || !l.hole;
  }
  if (!outer) {  // no fine input, or its profile gives no outer loop: the 64² one
    const std::vector<uint8_t> mask = vox->optimal_profile(0);
    Grid2f image(64, 64, 1.0f);
    for (size_t c = 0; c < mask.size(); ++c)
      if (mask[c]) image.data()[c] = -1.0f;
    auto field = extrusion_field(to_recipe_frame(canonical_sdf, m.orientation), Axis::Z, extent.lo[2], extent.hi[2], opt.loop_choice);
    fitted_loops = fit_image_loops(im, image, input_loop_options(opt), 0, opt, t, field ? &*field : nullptr);
    if (!fitted_loops) return fitted_loops.error().context(pair_tag(pair) + ": input profile");
  }
  outer = false;
  for (auto& l : *fitted_loops) {
    l.from_input = true;
    outer = outer || !l.hole;
  }
  if (!outer) return std::vector<LoopResult>();
  return fitted_loops;
}

Expected<std::vector<LoopResult>> fit_synthesized(const Reconstructor::Impl& im, const RankedHead& pair, const MaskFit& fit,
                                                  const Grid3f& canonical_sdf, const ReconstructOptions& opt, ReconstructTimings& t,
                                                  const FineOccupancy* fine) {
  const Recipe& recipe = recipe_at(pair.result.recipe);
  const Grid3f recipe_sdf = to_recipe_frame(canonical_sdf, pair.result.orient);
  const ProfileLoopOptions lo = input_loop_options(opt);
  // The fine profiles: the synthesis's planes and (upsampled) profiles at the fine resolution, each
  // extrusion's fine optimal profile given the others.
  std::optional<FineModelVoxelizer> fvox;
  ParametricModel fm;
  if (use_fine(fine, opt) && int(fit.profiles.size()) == recipe.num_extrusions() && fit.planes.size() == fit.profiles.size()) {
    auto tf = Clock::now();
    fm.recipe = pair.result.recipe;
    fm.orientation = pair.result.orient;
    for (int e = 0; e < recipe.num_extrusions(); ++e) {
      ModelExtrusion x;
      x.axis = recipe.extrusions[size_t(e)].axis;
      x.op = recipe.extrusions[size_t(e)].op;
      x.start = fit.planes[size_t(e)].first;
      x.end = fit.planes[size_t(e)].second;
      fm.extrusions.push_back(x);
    }
    if (auto f = FineModelVoxelizer::create(fm, *fine)) {
      fvox = std::move(*f);
      for (int e = 0; e < recipe.num_extrusions(); ++e) fvox->set_profile(e, upsample_mask(fit.profiles[size_t(e)], fvox->n()));
    }
    t.loops_ms += ms_since(tf);
  }
  std::vector<LoopResult> loops;
  for (int e = 0; e < recipe.num_extrusions() && size_t(e) < fit.profiles.size(); ++e) {
    const std::vector<uint8_t>& mask = fit.profiles[size_t(e)];
    if (std::none_of(mask.begin(), mask.end(), [](uint8_t v) { return v != 0; })) continue;
    Expected<std::vector<LoopResult>> fitted = std::vector<LoopResult>();
    bool any = false;
    if (fvox && fm.extrusions[size_t(e)].end > fm.extrusions[size_t(e)].start) {
      auto tf = Clock::now();
      const std::vector<uint8_t> fmask = fvox->optimal_profile(e);
      t.loops_ms += ms_since(tf);
      fitted = fit_fine_loops(im, fmask, fvox->input(), fm.extrusions[size_t(e)], e, opt, t);
      if (!fitted) return fitted.error().context(pair_tag(pair) + ": fine synthesis profile of extrusion " + std::to_string(e));
      any = !fitted->empty();
    }
    if (!any) {  // no fine input, or its profile gives no loop: the 64² one
      Grid2f image(64, 64, 1.0f);
      for (size_t c = 0; c < mask.size(); ++c)
        if (mask[c]) image.data()[c] = -1.0f;
      const auto [start, end] = fit.planes[size_t(e)];
      auto field = extrusion_field(recipe_sdf, recipe.extrusions[size_t(e)].axis, start, end, opt.loop_choice);
      fitted = fit_image_loops(im, image, lo, e, opt, t, field ? &*field : nullptr);
      if (!fitted) return fitted.error().context(pair_tag(pair) + ": synthesis profile of extrusion " + std::to_string(e));
    }
    for (auto& l : *fitted) {
      l.from_input = true;
      loops.push_back(std::move(l));
    }
  }
  bool base = false;
  for (const auto& l : loops) base = base || (l.extrusion == 0 && !l.hole);
  if (!base) loops.clear();
  return loops;
}

}  // namespace reconstruct_stages
}  // namespace prismcad
