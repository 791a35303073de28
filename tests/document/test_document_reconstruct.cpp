// Document tests of the reconstruction stages: the chosen pair is reconstructed on the worker and its
// CAD preview built; select_head reconstructs the new pair and rebuilds the CAD; swap_sketch and
// set_parameter edit the sketches (the solver's rejection keeps the last good state); undo restores.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/document/command_json.h"
#include "core/document/document.h"
#include "core/recipe/recipe.h"

using namespace prismcad;

namespace {
const std::string kAssets = std::string(PRISMCAD_ASSETS_DIR) + "/";
const std::string kSample = kAssets + "samples/bracket.npy";

bool have_assets() {
  for (const char* f : {"weights/extrusion_net.pt", "weights/profile_ae.pt", "templates/retrieval_index.bin"})
    if (!std::filesystem::exists(kAssets + f)) return false;
  return true;
}

DocumentOptions options() {
  DocumentOptions o;
  o.extrusion_weights = kAssets + "weights/extrusion_net.pt";
  o.heads.orientations = OrientationSet::Paper3;
  o.heads.surfaces = false;  // the gallery's surfaces are not needed here
  o.assets = {o.extrusion_weights, kAssets + "weights/profile_ae.pt", kAssets + "templates/retrieval_index.bin",
              kAssets + "templates"};
  return o;
}

/// A loop whose chosen sketch has a dimension, and that dimension's name.
bool find_dimension(const Document& d, int* loop, std::string* name) {
  const ReconstructResult* r = d.reconstruction();
  for (int i = 0; r && i < int(r->loops.size()); ++i) {
    const ModelSketch* s = edited_sketch(*r, d.state().sketch_edits, i);
    if (s && !s->sketch.dimensions.empty()) {
      *loop = i;
      *name = s->sketch.dimensions[0].name;
      return true;
    }
  }
  return false;
}

const Dimension* dimension(const Document& d, int loop, const std::string& name) {
  const ModelSketch* s = edited_sketch(*d.reconstruction(), d.state().sketch_edits, loop);
  for (const auto& dim : s->sketch.dimensions)
    if (dim.name == name) return &dim;
  return nullptr;
}
}  // namespace

TEST(DocumentReconstruct, NotConfiguredNoReconstruction) {
  DocumentOptions o = options();
  o.assets = {};
  Document d(o);
  ASSERT_TRUE(d.apply(cmd::Open{kSample}));
  d.wait_idle();
  EXPECT_NE(d.head_gallery(), nullptr);
  EXPECT_EQ(d.reconstruction(), nullptr);
  EXPECT_EQ(d.cad_preview(), nullptr);
  EXPECT_FALSE(d.apply(cmd::SwapSketch{0, 1}));
  EXPECT_NE(d.error()->message.find("no reconstruction"), std::string::npos);
}

TEST(DocumentReconstruct, OpenReconstructsSwapAndParametersEditWithUndo) {
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  Document d(options());
  ASSERT_TRUE(d.apply(cmd::Open{kSample}));
  d.wait_idle();
  ASSERT_FALSE(d.error()) << d.error()->message;
  const ReconstructResult* r = d.reconstruction();
  ASSERT_NE(r, nullptr);
  ASSERT_FALSE(r->loops.empty());
  const CadPreview* cad0 = d.cad_preview();
  ASSERT_NE(cad0, nullptr);
  if (r->valid) {
    EXPECT_FALSE(cad0->surface.empty());
    EXPECT_EQ(cad0->deviation.size(), cad0->surface.vertices.size());
    EXPECT_GT(cad0->max_abs_deviation, 0.0);
  }
  const uint64_t key0 = d.stages().cad.key;

  // Swap: the first loop with a second candidate.
  int loop = -1;
  for (int i = 0; i < int(r->loops.size()) && loop < 0; ++i)
    if (r->loops[size_t(i)].candidates.size() > 1) loop = i;
  ASSERT_GE(loop, 0);
  const int other = r->loops[size_t(loop)].chosen == 0 ? 1 : 0;
  ASSERT_TRUE(d.apply(cmd::SwapSketch{loop, other}));
  d.wait_idle();
  ASSERT_EQ(d.reconstruction(), r);  // the reconstruction is not rerun
  const CadPreview* cad1 = d.cad_preview();
  ASSERT_NE(cad1, nullptr);
  EXPECT_NE(d.stages().cad.key, key0);
  const uint64_t key_swap = d.stages().cad.key;
  EXPECT_EQ(cad1->result.loops[size_t(loop)].chosen, other);
  EXPECT_EQ(edited_sketch(*r, d.state().sketch_edits, loop)->template_name,
            r->loops[size_t(loop)].candidates[size_t(other)].template_name);
  EXPECT_FALSE(d.apply(cmd::SwapSketch{loop, 99}));  // no such candidate: rejected, state kept
  EXPECT_EQ(d.state().sketch_edits.candidate.at(loop), other);

  // A parameter within range: re-solved, applied, CAD rebuilt.
  int ploop = -1;
  std::string name;
  ASSERT_TRUE(find_dimension(d, &ploop, &name));
  const Dimension before = *dimension(d, ploop, name);
  const double v = before.value + 0.1 * (before.max - before.value);
  ASSERT_TRUE(d.apply(cmd::SetParameter{ploop, name, v})) << d.error()->message;
  EXPECT_DOUBLE_EQ(dimension(d, ploop, name)->value, v);
  d.wait_idle();
  const uint64_t key1 = d.stages().cad.key;
  const CadPreview* cad2 = d.cad_preview();
  ASSERT_NE(cad2, nullptr);
  EXPECT_NE(key1, key_swap);
  const uint64_t good_edits = d.state().edits_id;

  // Out of range: rejected with the reason, the last good state stays.
  ASSERT_FALSE(d.apply(cmd::SetParameter{ploop, name, before.max * 10 + 1000}));
  ASSERT_TRUE(d.error());
  EXPECT_NE(d.error()->message.find(name), std::string::npos) << d.error()->message;
  EXPECT_NE(d.error()->message.find("range"), std::string::npos) << d.error()->message;
  EXPECT_EQ(d.state().edits_id, good_edits);
  EXPECT_DOUBLE_EQ(dimension(d, ploop, name)->value, v);
  EXPECT_EQ(d.cad_preview(), cad2);
  EXPECT_FALSE(d.busy());  // nothing was queued
  ASSERT_TRUE(d.apply(cmd::DismissError{}));

  // Undo: the parameter, then the swap.
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  EXPECT_DOUBLE_EQ(dimension(d, ploop, name)->value, before.value);
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  d.wait_idle();
  EXPECT_TRUE(d.state().sketch_edits.empty());
  ASSERT_NE(d.cad_preview(), nullptr);
  EXPECT_EQ(d.cad_preview()->result.loops[size_t(loop)].chosen, r->loops[size_t(loop)].chosen);

  // Export: every format the result allows, written on the worker; a solid format without a valid
  // solid is refused before anything is written.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pc_document_export";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const bool valid = d.cad_preview()->result.valid;
  const struct { ExportFormat f; const char* name; bool solid; } formats[] = {
      {ExportFormat::Step, "part.step", true}, {ExportFormat::Stl, "part.stl", true},
      {ExportFormat::ModelJson, "part.json", false}, {ExportFormat::FreeCad, "part.py", false}};
  for (const auto& f : formats) {
    const std::string path = (dir / f.name).string();
    Status st = d.apply(cmd::Export{f.f, path});
    d.wait_idle();
    if (f.solid && !valid) {
      EXPECT_FALSE(st);
      EXPECT_FALSE(fs::exists(path));
      continue;
    }
    ASSERT_TRUE(st) << d.error()->message;
    ASSERT_FALSE(d.error()) << d.error()->message;
    EXPECT_TRUE(fs::exists(path)) << path;
    EXPECT_GT(fs::file_size(path), 100u) << path;
    EXPECT_EQ(d.message(), "wrote " + path);
  }
  EXPECT_FALSE(d.apply(cmd::Export{ExportFormat::Step, ""}));
}

TEST(DocumentReconstruct, SolverRejectionNamesTheFailingConstraints) {
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  Document d(options());
  ASSERT_TRUE(d.apply(cmd::Open{kSample}));
  d.wait_idle();
  const ReconstructResult* r = d.reconstruction();
  ASSERT_NE(r, nullptr);
  // Look through every loop's candidates for a sketch with two dimensions where driving one far past
  // the other is geometrically impossible (a flat beyond the circle, an inner size above the outer);
  // swap it in and ask the solver for it.
  bool tried = false;
  for (int l = 0; l < int(r->loops.size()) && !tried; ++l) {
    const auto& cands = r->loops[size_t(l)].candidates;
    for (int c = 0; c < int(cands.size()) && !tried; ++c) {
      const auto& dims = cands[size_t(c)].sketch.sketch.dimensions;
      if (dims.size() < 2 || cands[size_t(c)].template_name.find("d_") == std::string::npos) continue;
      if (c != r->loops[size_t(l)].chosen) ASSERT_TRUE(d.apply(cmd::SwapSketch{l, c}));
      const Dimension& second = dims[1];
      const double impossible = std::min(second.max, dims[0].value * 3 + 10);
      Status s = d.apply(cmd::SetParameter{l, second.name, impossible});
      if (s) continue;  // solvable after all: try another
      tried = true;
      ASSERT_TRUE(d.error());
      EXPECT_EQ(d.error()->kind, ErrorKind::Solver) << d.error()->message;
      EXPECT_NE(d.error()->message.find("constraint"), std::string::npos) << d.error()->message;
      EXPECT_FALSE(d.state().sketch_edits.sketch.count(l));
    }
  }
  if (!tried) GTEST_SKIP() << "no candidate here has dimensions that can contradict each other";
}

TEST(DocumentReconstruct, OverrideHeadReconstructsThatPairAndRebuildsCad) {
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  Document d(options());
  ASSERT_TRUE(d.apply(cmd::Open{kSample}));
  d.wait_idle();
  const HeadGallery* g = d.head_gallery();
  ASSERT_NE(g, nullptr);
  ASSERT_NE(d.cad_preview(), nullptr);
  const uint64_t cad_key0 = d.stages().cad.key;
  const ReconstructResult* r0 = d.reconstruction();
  const int recipe0 = r0->ranking.pairs[size_t(r0->pair)].result.recipe;
  size_t pick = 1;
  while (pick < g->ranking.pairs.size() &&
         g->ranking.pairs[pick].result.recipe == g->ranking.pairs[size_t(d.reconstruction()->pair)].result.recipe)
    ++pick;
  ASSERT_LT(pick, g->ranking.pairs.size());
  const RankedHead& p = g->ranking.pairs[pick];
  ASSERT_TRUE(d.apply(cmd::SelectHead{p.result.recipe, p.orientation_index}));
  EXPECT_EQ(d.reconstruction(), nullptr);  // rerunning for the new pair
  d.wait_idle();
  ASSERT_NE(d.chosen_head(), nullptr);
  EXPECT_EQ(d.chosen_head()->result.recipe, p.result.recipe);
  const ReconstructResult* r = d.reconstruction();
  ASSERT_NE(r, nullptr);
  // The reconstruction is of that pair (whether or not it decodes to a valid solid).
  EXPECT_EQ(r->ranking.pairs[size_t(r->pair)].result.recipe, p.result.recipe);
  EXPECT_EQ(r->ranking.pairs[size_t(r->pair)].orientation_index, p.orientation_index);
  // The model is that pair's recipe unless a repair simplified it (dropping an extrusion maps e.g.
  // O = z+ x∪ z− to F = z+ x∪); a repair is then listed.
  if (!r->model.extrusions.empty() && r->model.recipe != p.result.recipe) {
    EXPECT_FALSE(r->repairs.empty());
  }
  const CadPreview* cad1 = d.cad_preview();
  ASSERT_NE(cad1, nullptr);
  EXPECT_NE(d.stages().cad.key, cad_key0);  // rebuilt for the new pair
  EXPECT_EQ(cad1->result.pair, r->pair);
  EXPECT_EQ(cad1->surface.empty(), !r->valid);
  ASSERT_TRUE(d.apply(cmd::Undo{}));
  d.wait_idle();
  ASSERT_NE(d.reconstruction(), nullptr);
  const ReconstructResult* back = d.reconstruction();
  EXPECT_EQ(back->ranking.pairs[size_t(back->pair)].result.recipe, recipe0);
  EXPECT_EQ(d.stages().cad.key, cad_key0);
}

TEST(Script, SwapSketchAndSetParameterRoundTrip) {
  auto s = parse_script(R"([{"swap_sketch": {"loop": 1, "candidate": 2}},
                            {"set_parameter": {"loop": 0, "name": "width", "value": 30.5}}])");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(std::get<cmd::SwapSketch>((*s)[0]).candidate, 2);
  EXPECT_EQ(std::get<cmd::SetParameter>((*s)[1]).name, "width");
  EXPECT_DOUBLE_EQ(std::get<cmd::SetParameter>((*s)[1]).value, 30.5);
  auto back = parse_script("[" + command_to_json((*s)[1]) + "]");
  ASSERT_TRUE(back);
  EXPECT_DOUBLE_EQ(std::get<cmd::SetParameter>((*back)[0]).value, 30.5);
  EXPECT_FALSE(parse_script(R"([{"set_parameter": {"loop": 0, "name": "width"}}])"));
}

TEST(DocumentReconstruct, InterpolationDecodesBetweenTwoLoopsAndFitsASketch) {
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  DocumentOptions o = options();
  o.reconstruct_on_open = false;  // the interpolation needs the profiles and the networks only
  o.heads.rank = RankCriterion::Bce;  // the network's pair (O), whose decoded profiles have the plate's loops
  Document d(o);
  ASSERT_TRUE(d.apply(cmd::Open{kSample}));
  d.wait_idle();
  ASSERT_NE(d.profiles(), nullptr);
  EXPECT_EQ(d.reconstruction(), nullptr);
  const auto refs = profile_loop_refs(*d.profiles());
  ASSERT_GE(refs.size(), 2u);
  const int b = int(refs.size()) - 1;
  EXPECT_FALSE(d.apply(cmd::Interpolate{0, b, 1.5}));
  EXPECT_NE(d.error()->message.find("t = 1.5"), std::string::npos) << d.error()->message;
  EXPECT_FALSE(d.apply(cmd::Interpolate{0, int(refs.size()), 0.5}));
  EXPECT_EQ(d.interpolation(), nullptr);
  ASSERT_TRUE(d.apply(cmd::DismissError{}));

  auto inside = [](const Interpolation& in) {
    int n = 0;
    for (int v = 0; v < in.mask.nv(); ++v)
      for (int u = 0; u < in.mask.nu(); ++u) n += in.mask(u, v);
    return n;
  };
  ASSERT_TRUE(d.apply(cmd::Interpolate{0, b, 0.0}));
  d.wait_idle();
  ASSERT_NE(d.interpolation(), nullptr) << (d.error() ? d.error()->message : "");
  const int n0 = inside(*d.interpolation());
  const Grid2f at0 = d.interpolation()->decoded;
  EXPECT_GT(n0, 0);
  ASSERT_TRUE(d.apply(cmd::Interpolate{0, b, 1.0}));
  d.wait_idle();
  ASSERT_NE(d.interpolation(), nullptr);
  EXPECT_EQ(d.interpolation()->t, 1.0);
  double diff = 0;
  for (int v = 0; v < at0.nv(); ++v)
    for (int u = 0; u < at0.nu(); ++u) diff += std::abs(at0(u, v) - d.interpolation()->decoded(u, v));
  EXPECT_GT(diff, 1.0);  // different ends decode differently
  ASSERT_TRUE(d.apply(cmd::Interpolate{0, b, 0.5}));
  d.wait_idle();
  const Interpolation* mid = d.interpolation();
  ASSERT_NE(mid, nullptr);
  if (inside(*mid) > 0) {
    EXPECT_TRUE(mid->has_sketch);
    EXPECT_FALSE(mid->best.template_name.empty());
    EXPECT_GT(mid->best.fitted_iou, 0.0);
  }
}
