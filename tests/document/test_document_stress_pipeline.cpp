// Random-command stress test of the Document with the whole pipeline configured: the shipped extrusion
// network, profile autoencoder, retrieval index and templates (assets/), over the bundled samples and
// test data files. 10,000 seeded random commands as the UI issues them — open (good files, a corrupt
// file, a missing path), select_head (override head and orientation, clear it, out-of-range), swap_sketch,
// set_parameter (in range, out of range, an unknown name: a rejection keeps the previous state and
// names the reason), undo, redo, interpolate, export (STEP, STL, JSON, FreeCAD into a temp dir; refused
// and failing exports leave no file), cancel, frames, display edits, panels, dismiss_error — polled
// between commands as the UI does, with a wait for all work now and then.
//
// A shadow replays document.h's rules (what an edit pushes, what a failure leaves alone, the undo cap)
// and after every command the document must agree with it and be consistent in itself: the chosen
// head is the last override, the reconstruction is of that pair, the CAD preview carries the sketch
// edits, a solid said to be valid exists and passes BRepCheck with a positive volume, can_undo /
// can_redo follow the stacks, and an error shown is one a command reported or a stage holds.
//
// Cost: opening a model ranks every head and reconstructs (seconds), and so does a head override and
// an undo or redo that crosses one; those are kept to about twenty of the 10,000 (an undo that would
// cross a model or head boundary is taken only within that budget, else it is recorded as skipped).
// Every other command is cheap or rebuilds only the CAD.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/document/document.h"
#include "core/mesh/mesh_io.h"
#include "core/infer/head_selection.h"
#include "core/recipe/orientation.h"
#include "core/recipe/recipe.h"
#include "tests/eval/eval_test_util.h"

using namespace prismcad;
namespace fs = std::filesystem;

// Sanitizer builds run fewer commands (tests/document/CMakeLists.txt): every kind still, a fifth as many.
#ifndef PRISMCAD_STRESS_COMMANDS
#define PRISMCAD_STRESS_COMMANDS 10000
#endif

namespace {

const std::string kAssets = std::string(PRISMCAD_ASSETS_DIR) + "/";
const std::string kData = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/";

bool have_assets() {
  for (const char* f : {"weights/extrusion_net.pt", "weights/profile_ae.pt", "templates/retrieval_index.bin",
                        "templates/library.json", "samples/bracket.npy", "samples/angle.npy"})
    if (!fs::exists(kAssets + f)) return false;
  return true;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("prismcad_stress_pipeline_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

/// What an undo restores, as the test can see it.
struct Snap {
  const Model* model = nullptr;
  int head_recipe = -1, head_orientation = -1;
  uint64_t edits_id = 0;
  bool wireframe = false, transparent = false;
  CadOverlay overlay = CadOverlay::Off;
  bool operator==(const Snap& o) const {
    return model == o.model && head_recipe == o.head_recipe && head_orientation == o.head_orientation &&
           edits_id == o.edits_id && wireframe == o.wireframe && transparent == o.transparent && overlay == o.overlay;
  }
  /// Restoring `o` from this state re-ranks (another model) or re-fits (another pair).
  bool expensive_to(const Snap& o) const {
    return model != o.model || head_recipe != o.head_recipe || head_orientation != o.head_orientation;
  }
};

Snap snap_of(const Document& d) {
  const EditState& s = d.state();
  return {s.model.get(), s.head_recipe, s.head_orientation, s.edits_id, s.wireframe, s.transparent, s.cad_overlay};
}

std::string describe(const Snap& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "model %p head %d/%d edits %llu wire %d transp %d overlay %d", (const void*)s.model,
                s.head_recipe, s.head_orientation, (unsigned long long)s.edits_id, int(s.wireframe),
                int(s.transparent), int(s.overlay));
  return buf;
}

/// The document's undo rules, replayed.
struct Shadow {
  size_t max_undo = 0;
  Snap cur;
  std::vector<Snap> undo, redo;
  void push() {
    undo.push_back(cur);
    if (undo.size() > max_undo) undo.erase(undo.begin());
    redo.clear();
  }
};

DocumentOptions pipeline_options() {
  DocumentOptions o;
  o.max_undo = 24;  // small, so the oldest-state drop is exercised
  o.extrusion_weights = kAssets + "weights/extrusion_net.pt";
  o.heads.orientations = OrientationSet::Paper3;
  o.heads.surfaces = false;
  o.assets = {o.extrusion_weights, kAssets + "weights/profile_ae.pt", kAssets + "templates/retrieval_index.bin",
              kAssets + "templates"};
  return o;
}

/// The dimension `name` of loop `loop`'s sketch under the current edits, or null.
const Dimension* find_dim(const Document& d, int loop, const std::string& name) {
  const ReconstructResult* r = d.reconstruction();
  if (!r) return nullptr;
  const ModelSketch* s = edited_sketch(*r, d.state().sketch_edits, loop);
  if (!s) return nullptr;
  for (const Dimension& dim : s->sketch.dimensions)
    if (dim.name == name) return &dim;
  return nullptr;
}

}  // namespace

TEST(DocumentStressPipeline, TenThousandRandomPipelineCommandsKeepTheDocumentConsistent) {
  if (!have_assets()) GTEST_SKIP() << "no reconstruction assets";
  TempDir dir;
  const fs::path out_dir = dir.path / "export";
  fs::create_directories(out_dir);
  fs::create_directories(out_dir / "a_directory.step");  // exporting onto it fails after writing

  // Good inputs: the bundled samples, a mesh (voxelized on open), a small binvox grid.
  // Good inputs: the bundled samples, a box mesh and the tetrahedron of tests/data (meshes are
  // voxelized on open), a small binvox grid. The binvox and the tetrahedron (slanted faces) make every
  // CAD rebuild slow (hundreds of milliseconds): they get only the last commands and no random open.
  const fs::path box_stl = dir.path / "box.stl";
  ASSERT_TRUE(write_mesh(box_stl.string(), test::box_mesh({0, 0, 0}, {40, 24, 10})));
  const std::vector<std::string> good = {kAssets + "samples/bracket.npy", kAssets + "samples/angle.npy",
                                         box_stl.string(), kData + "voxel/sample.binvox"};
  const std::string tetra = kData + "mesh/ascii_tetra.stl";
  const std::vector<std::string> bad_on_worker = {kData + "voxel/bad_nan.npy", kData + "mesh/truncated_binary.stl"};

  const DocumentOptions opts = pipeline_options();
  Document d(opts);
  Shadow sh;
  sh.max_undo = opts.max_undo;
  std::vector<int> orientations;
  for (const Orientation& o : orientation_set(opts.heads.orientations)) orientations.push_back(orientation_index(o));

  std::mt19937 rng(20261213);
  auto pick = [&](int n) { return int(std::uniform_int_distribution<int>(0, n - 1)(rng)); };
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(rng) < p; };

  std::map<std::string, int> counts;
  std::map<std::string, double> seconds_by_kind;
  int expensive = 0;
  // Budgets of the expensive commands: opens besides the five planned ones (one per input, at fixed
  // points), head changes, undo/redo across a model or head change.
  int opens_left = 3, heads_left = 6, crossings_left = 4;
  uint64_t last_revision = d.revision();
  uint64_t max_edits_id = 0;
  std::string reported_error;  // the message of the last failure a command (or an expected job) reported
  int exports_written = 0, params_accepted = 0, swaps_applied = 0, interpolations = 0, valid_cads = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const int kCommands = PRISMCAD_STRESS_COMMANDS;
  const int kPlannedAt[5] = {0, 3000, 6000, 9300, 9850};  // per 10,000 commands

  auto open_good = [&](const std::string& path) {
    ASSERT_TRUE(d.apply(cmd::Open{path})) << path;
    d.wait_idle();
    ASSERT_FALSE(d.error()) << path << ": " << d.error()->message;
    ASSERT_NE(d.model(), nullptr);
    ASSERT_NE(d.model(), sh.cur.model) << "a successful open gives a new model";
    ASSERT_EQ(d.model()->path, path);
    sh.push();
    sh.cur = Snap{d.model(), -1, -1, 0, sh.cur.wireframe, sh.cur.transparent, sh.cur.overlay};
    reported_error.clear();
  };

  for (int n = 0; n < kCommands; ++n) {
    SCOPED_TRACE("command " + std::to_string(n));
    const auto tc = std::chrono::steady_clock::now();
    std::string kind;
    bool waited = false;
    // Planned opens: each input once, the tetrahedron near the end.
    int planned = -1;
    for (int i = 0; i < 5; ++i)
      if (n == int(int64_t(kPlannedAt[i]) * kCommands / 10000)) planned = i;
    const bool planned_open = planned >= 0;
    const int r = planned_open ? 0 : pick(1000);
    const ReconstructResult* recon = d.reconstruction();

    if (r < 1 && (planned_open || opens_left > 0)) {  // open a good file: ranks and reconstructs
      kind = "open";
      ++expensive;
      if (!planned_open) --opens_left;
      // The first opens cycle through every input, later ones pick at random.
      open_good(planned == 4 ? tetra : planned >= 0 ? good[size_t(planned)] : good[size_t(pick(3))]);
      if (HasFatalFailure()) return;
      waited = true;
    } else if (r < 5) {  // a corrupt file: the worker fails, nothing changes
      kind = "open bad";
      ASSERT_TRUE(d.apply(cmd::Open{bad_on_worker[size_t(pick(int(bad_on_worker.size())))]}));
      d.wait_idle();
      ASSERT_TRUE(d.error());
      reported_error = d.error()->message;
      waited = true;
    } else if (r < 8) {  // a missing file: refused at once
      kind = "open refused";
      Status st = d.apply(cmd::Open{(dir.path / "missing.npy").string()});
      ASSERT_FALSE(st);
      reported_error = st.error().message;
    } else if (r < 10 && heads_left > 0) {  // override the head: re-fits that pair
      kind = "select_head";
      const int recipe = pick(recipe_count());
      const int orientation = orientations[size_t(pick(int(orientations.size())))];
      Status st = d.apply(cmd::SelectHead{recipe, orientation});
      if (!sh.cur.model) {
        ASSERT_FALSE(st);
        reported_error = st.error().message;
      } else {
        ASSERT_TRUE(st) << st.error().message;
        if (recipe != sh.cur.head_recipe || orientation != sh.cur.head_orientation) {
          ++expensive;
          --heads_left;
          sh.push();
          sh.cur.head_recipe = recipe;
          sh.cur.head_orientation = orientation;
          sh.cur.edits_id = 0;  // edits belong to the previous pair
        }
        if (chance(0.2)) {  // cancelled while it ranks or re-fits
          ASSERT_TRUE(d.apply(cmd::Cancel{}));
          kind = "select_head + cancel";
        }
        d.wait_idle();
        waited = true;
      }
    } else if (r < 11 && heads_left > 0) {  // back to the best-ranked pair
      kind = "select_head best";
      Status st = d.apply(cmd::SelectHead{-1, 0});
      if (!sh.cur.model) {
        ASSERT_FALSE(st);
        reported_error = st.error().message;
      } else {
        ASSERT_TRUE(st);
        if (sh.cur.head_recipe >= 0) {
          ++expensive;
          --heads_left;
          sh.push();
          sh.cur.head_recipe = sh.cur.head_orientation = -1;
          sh.cur.edits_id = 0;
        }
        d.wait_idle();
        waited = true;
      }
    } else if (r < 25) {  // out of range, or an orientation that was not ranked: refused, nothing changes
      kind = "select_head refused";
      const bool bad_recipe = pick(2) == 0;
      int bad_orientation = 0;
      while (std::find(orientations.begin(), orientations.end(), bad_orientation) != orientations.end())
        ++bad_orientation;
      Status st = d.apply(bad_recipe ? cmd::SelectHead{recipe_count() + pick(3), orientations[0]}
                                     : cmd::SelectHead{0, bad_orientation});
      ASSERT_FALSE(st);
      reported_error = st.error().message;
      if (sh.cur.model) {
        ASSERT_NE(st.error().message.find(bad_recipe ? "recipe index" : "orientation"), std::string::npos)
            << st.error().message;
      }
    } else if (r < 95) {  // swap a loop's candidate (sometimes one that does not exist)
      kind = "swap_sketch";
      int loop = 0, cand = 0;
      bool valid = false;
      if (recon && !recon->loops.empty() && pick(4) != 0) {
        loop = pick(int(recon->loops.size()));
        const int nc = int(recon->loops[size_t(loop)].candidates.size());
        cand = nc > 0 ? pick(nc) : 0;
        valid = nc > 0;
      } else {
        loop = pick(3) == 0 ? -1 : (recon ? int(recon->loops.size()) : 0) + pick(3);
        cand = pick(3);
      }
      const bool noop = valid && edited_choice(*recon, d.state().sketch_edits, loop) == cand &&
                        !d.state().sketch_edits.sketch.count(loop);
      Status st = d.apply(cmd::SwapSketch{loop, cand});
      if (!valid) {
        ASSERT_FALSE(st) << "loop " << loop << " candidate " << cand;
        reported_error = st.error().message;
        ASSERT_NE(st.error().message.find(recon ? "swap sketch: loop" : "no reconstruction"), std::string::npos)
            << st.error().message;
      } else {
        ASSERT_TRUE(st) << st.error().message;
        if (!noop) {
          ASSERT_GT(d.state().edits_id, max_edits_id) << "an edit gets a new id";
          max_edits_id = d.state().edits_id;
          sh.push();
          sh.cur.edits_id = d.state().edits_id;
          ASSERT_EQ(d.state().sketch_edits.candidate.at(loop), cand);
          ++swaps_applied;
        }
      }
    } else if (r < 200) {  // set a dimension: in range (solved or rejected by the solver), out of range, unknown
      kind = "set_parameter";
      int loop = -1;
      const Dimension* dim = nullptr;
      if (recon) {
        for (int tries = 0; tries < 4 && !dim; ++tries) {
          loop = recon->loops.empty() ? 0 : pick(int(recon->loops.size()));
          const ModelSketch* s = recon->loops.empty() ? nullptr : edited_sketch(*recon, d.state().sketch_edits, loop);
          if (s && !s->sketch.dimensions.empty())
            dim = &s->sketch.dimensions[size_t(pick(int(s->sketch.dimensions.size())))];
        }
      }
      const int variant = pick(10);  // 0-5 in range, 6-8 out of range, 9 unknown name
      std::string name = dim && variant < 9 ? dim->name : "no_such_dimension";
      double value = 10;
      if (dim && variant < 6) value = dim->min + (dim->max - dim->min) * std::uniform_real_distribution<double>(0, 1)(rng);
      if (dim && variant >= 6 && variant < 9) value = pick(2) ? dim->max + 1 + (dim->max - dim->min) : dim->min - 1 - (dim->max - dim->min);
      const Snap before = snap_of(d);
      const double old_value = dim ? dim->value : 0;
      const std::string dim_name = name;  // `dim` may not outlive the command
      const bool was_busy = d.busy();
      Status st = d.apply(cmd::SetParameter{loop, name, value});
      if (!recon || !dim || variant >= 6) {
        ASSERT_FALSE(st) << name << " = " << value;
        reported_error = st.error().message;
        ASSERT_TRUE(d.error());
        if (recon) {
          ASSERT_NE(st.error().message.find("set parameter " + dim_name), std::string::npos) << st.error().message;
        }
        if (recon && dim && variant < 9) {
          ASSERT_NE(st.error().message.find("range"), std::string::npos) << st.error().message;
        }
        if (recon && variant == 9) {
          ASSERT_NE(st.error().message.find("no such dimension"), std::string::npos) << st.error().message;
        }
        if (!recon) {
          ASSERT_NE(st.error().message.find("no reconstruction"), std::string::npos) << st.error().message;
        }
      } else if (!st) {  // in range, but the solver (or the sketch it gives) fails: the reason, the state kept
        kind = st.error().kind == ErrorKind::Solver ? "set_parameter rejected (solver)" : "set_parameter rejected";
        reported_error = st.error().message;
        ASSERT_NE(st.error().message.find("set parameter " + dim_name), std::string::npos) << st.error().message;
        if (st.error().kind == ErrorKind::Solver) {  // the solver's status and degrees of freedom
          ASSERT_NE(st.error().message.find("cannot be solved with these values: "), std::string::npos)
              << st.error().message;
          ASSERT_NE(st.error().message.find(" DOF"), std::string::npos) << st.error().message;
        }
        ASSERT_DOUBLE_EQ(find_dim(d, loop, dim_name)->value, old_value);
      } else {
        ASSERT_GT(d.state().edits_id, max_edits_id);
        max_edits_id = d.state().edits_id;
        sh.push();
        sh.cur.edits_id = d.state().edits_id;
        const Dimension* now = find_dim(d, loop, dim_name);
        ASSERT_NE(now, nullptr);
        ASSERT_NEAR(now->value, value, 1e-9 * (1 + std::abs(value)));  // as solved
        ++params_accepted;
      }
      if (!st) {
        ASSERT_TRUE(snap_of(d) == before) << "a rejected value changed the document";
        ASSERT_EQ(d.busy(), was_busy) << "a rejected value queued work";
      }
    } else if (r < 440) {  // undo (200..339) or redo (340..439)
      const bool is_undo = r < 340;
      kind = is_undo ? "undo" : "redo";
      std::vector<Snap>& from = is_undo ? sh.undo : sh.redo;
      std::vector<Snap>& to = is_undo ? sh.redo : sh.undo;
      bool costly = !from.empty() && sh.cur.expensive_to(from.back());
      if (costly && (crossings_left <= 0 || !chance(0.1))) {
        kind += " skipped (would re-fit)";
      } else {
        Status st = is_undo ? d.apply(cmd::Undo{}) : d.apply(cmd::Redo{});
        ASSERT_EQ(bool(st), !from.empty());
        if (st) {
          to.push_back(sh.cur);
          sh.cur = from.back();
          from.pop_back();
        } else {
          reported_error = st.error().message;
        }
        if (costly) {
          ++expensive;
          --crossings_left;
          kind += " across a re-fit";
          d.wait_idle();
          waited = true;
        }
      }
    } else if (r < 450) {  // interpolate between two loops of the chosen pair's profiles
      kind = "interpolate";
      const ProfileStage* ps = d.profiles();
      const int nloops = ps ? int(profile_loop_refs(*ps).size()) : 0;
      const int variant = pick(10);  // 0-2 valid, 3-5 t out of range, 6-9 loop out of range
      int a = nloops > 0 ? pick(nloops) : 0, b = nloops > 0 ? pick(nloops) : 1;
      double t = std::uniform_real_distribution<double>(0, 1)(rng);
      if (variant >= 3 && variant < 6) t = pick(2) ? 1.0 + 0.5 * (1 + pick(3)) : -0.25;
      if (variant >= 6) b = nloops + pick(3);
      Status st = d.apply(cmd::Interpolate{a, b, t});
      const bool valid = ps && variant < 3 && nloops > 0;
      ASSERT_EQ(bool(st), valid) << (st ? "" : st.error().message);
      if (!st) {
        reported_error = st.error().message;
      } else {
        d.wait_idle();  // decodes and fits a sketch: wait for it here
        waited = true;
        const Interpolation* in = d.interpolation();
        if (in) {
          ASSERT_EQ(in->a, a);
          ASSERT_EQ(in->b, b);
          ASSERT_EQ(in->t, t);
          ASSERT_EQ(in->mask.nu(), in->decoded.nu());
          if (in->has_sketch) {
            ASSERT_FALSE(in->best.template_name.empty());
          }
          ++interpolations;
        } else {
          ASSERT_TRUE(d.stages().interpolation.error) << "the interpolation neither arrived nor failed";
        }
      }
    } else if (r < 462) {  // export: every format, refused without a result or a valid solid, or a failing path
      kind = "export";
      const ExportFormat fmt = ExportFormat(pick(4));
      const char* ext[] = {"step", "stl", "json", "py"};
      const bool failing_path = pick(5) == 0;
      const std::string name = failing_path ? (pick(2) ? "a_directory.step" : "no_dir/part." + std::string(ext[int(fmt)]))
                                            : "part_" + std::to_string(n) + "." + ext[int(fmt)];
      const std::string path = (out_dir / name).string();
      const std::set<std::string> files_before = listing(out_dir);
      const CadPreview* cad = d.cad_preview();
      const bool solid_fmt = fmt == ExportFormat::Step || fmt == ExportFormat::Stl;
      const bool allowed = cad && (!solid_fmt || (cad->result.valid && !cad->result.solid.empty())) &&
                           !cad->result.model.extrusions.empty();
      Status st = d.apply(cmd::Export{fmt, path});
      ASSERT_EQ(bool(st), allowed) << (st ? "" : st.error().message);
      d.wait_idle();
      waited = true;
      if (!st) {
        reported_error = st.error().message;
        ASSERT_EQ(listing(out_dir), files_before) << "a refused export wrote something";
      } else if (failing_path) {
        ASSERT_TRUE(d.error()) << "export to " << path << " did not fail";
        reported_error = d.error()->message;
        ASSERT_EQ(listing(out_dir), files_before) << "a failed export left a file";
        kind = "export failing";
      } else {
        ASSERT_EQ(d.message(), "wrote " + path);
        ASSERT_TRUE(fs::exists(path));
        ASSERT_GT(fs::file_size(path), 100u) << path;
        std::set<std::string> expect = files_before;
        expect.insert(name);
        ASSERT_EQ(listing(out_dir), expect) << "an export left a temporary file";
        fs::remove(path);
        ++exports_written;
      }
    } else if (r < 500) {
      kind = "cancel";
      ASSERT_TRUE(d.apply(cmd::Cancel{}));
    } else if (r < 620) {
      kind = "frames";
      const int frames = pick(4) - 1;  // -1 is refused
      Status st = d.apply(cmd::Frames{frames});
      ASSERT_EQ(bool(st), frames >= 0);
      if (!st) reported_error = st.error().message;
    } else if (r < 700) {
      kind = "wireframe";
      const bool on = pick(2) == 1;
      ASSERT_TRUE(d.apply(cmd::SetWireframe{on}));
      if (on != sh.cur.wireframe) { sh.push(); sh.cur.wireframe = on; }
    } else if (r < 780) {
      kind = "transparency";
      const bool on = pick(2) == 1;
      ASSERT_TRUE(d.apply(cmd::SetTransparency{on}));
      if (on != sh.cur.transparent) { sh.push(); sh.cur.transparent = on; }
    } else if (r < 840) {
      kind = "cad_overlay";
      const CadOverlay o = CadOverlay(pick(3));
      ASSERT_TRUE(d.apply(cmd::SetCadOverlay{o}));
      if (o != sh.cur.overlay) { sh.push(); sh.cur.overlay = o; }
    } else if (r < 900) {
      kind = "panel";
      const PanelId panels[] = {PanelId::Heads, PanelId::Profiles, PanelId::Sketches, PanelId::Parameters,
                                PanelId::Export, PanelId::Interpolation};
      const cmd::Panel p{panels[pick(6)], pick(2) == 1};
      ASSERT_TRUE(d.apply(p));
      ASSERT_EQ(d.panel_open(p.id), p.open);
    } else if (r < 950) {
      kind = "view";
      ASSERT_TRUE(d.apply(cmd::View{ViewPreset(pick(5))}));
    } else {
      kind = "dismiss_error";
      ASSERT_TRUE(d.apply(cmd::DismissError{}));
      ASSERT_FALSE(d.error());
      reported_error.clear();
    }
    ++counts[kind];
    if ((n + 1) % 1000 == 0) {
      std::printf("after %d commands, %.1f s:", n + 1,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      for (const auto& [k, v] : counts) std::printf(" %s %d (%.1f s);", k.c_str(), v, seconds_by_kind[k]);
      std::printf("\n");
      std::fflush(stdout);
    }

    // The UI polls once per frame; now and then a script waits for all background work.
    if (!waited && pick(8) == 0) {
      d.wait_idle();
      waited = true;
    } else if (!waited) {
      d.poll();
    }
    seconds_by_kind[kind] += std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();

    // --- consistency after every command ---------------------------------------------------------------
    ASSERT_TRUE(snap_of(d) == sh.cur) << kind << ": " << describe(snap_of(d)) << " but the rules say "
                                      << describe(sh.cur);
    ASSERT_EQ(d.can_undo(), !sh.undo.empty()) << kind;
    ASSERT_EQ(d.can_redo(), !sh.redo.empty()) << kind;
    ASSERT_GE(d.revision(), last_revision);
    last_revision = d.revision();
    if (!d.model()) continue;
    const EditState& s = d.state();
    if (s.edits_id == 0) {
      ASSERT_TRUE(s.sketch_edits.empty()) << "edits without an id";
    }
    if (const HeadGallery* g = d.head_gallery()) {
      ASSERT_FALSE(g->ranking.pairs.empty());
      const RankedHead* h = d.chosen_head();
      ASSERT_NE(h, nullptr);
      if (s.head_recipe >= 0) {
        ASSERT_EQ(h->result.recipe, s.head_recipe) << "the chosen head is not the override";
        ASSERT_EQ(h->orientation_index, s.head_orientation);
      } else {
        ASSERT_EQ(d.chosen_pair(), 0) << "no override: the best-ranked pair";
      }
    }
    if (const ReconstructResult* rr = d.reconstruction()) {
      ASSERT_GE(rr->pair, 0);
      ASSERT_LT(size_t(rr->pair), rr->ranking.pairs.size());
      if (s.head_recipe >= 0) {
        const RankedHead& p = rr->ranking.pairs[size_t(rr->pair)];
        ASSERT_EQ(p.result.recipe, s.head_recipe) << "the reconstruction is not of the chosen pair";
        ASSERT_EQ(p.orientation_index, s.head_orientation);
      }
      if (rr->valid) {
        ASSERT_FALSE(rr->solid.empty());
        ASSERT_TRUE(rr->solid.validity().valid) << rr->solid.validity().failed_check;
      }
      for (const auto& [loop, cand] : s.sketch_edits.candidate) {
        ASSERT_LT(size_t(loop), rr->loops.size());
        ASSERT_LT(size_t(cand), rr->loops[size_t(loop)].candidates.size());
      }
    }
    if (const CadPreview* c = d.cad_preview()) {
      ASSERT_NE(d.reconstruction(), nullptr) << "a CAD preview without its reconstruction";
      for (const auto& [loop, cand] : s.sketch_edits.candidate)
        ASSERT_EQ(c->result.loops[size_t(loop)].chosen, cand) << "the CAD preview lacks a swap";
      if (c->result.valid && !c->result.solid.empty()) {
        ASSERT_TRUE(c->result.solid.validity().valid) << c->result.solid.validity().failed_check;
        ASSERT_GT(c->result.solid.volume(), 0.0);
        ASSERT_FALSE(c->surface.empty()) << "a valid solid without a surface: " << c->note;
        ASSERT_EQ(c->deviation.size(), c->surface.vertices.size());
        ++valid_cads;
      } else {
        ASSERT_TRUE(c->surface.empty());
        ASSERT_FALSE(c->note.empty()) << "no solid and no reason";
      }
    }
    if (const std::optional<Error>& e = d.error()) {  // every error shown is explained
      const Stages& st = d.stages();
      bool explained = e->message == reported_error;
      for (const std::optional<Error>* se : {&st.heads.error, &st.recon.error, &st.cad.error, &st.interpolation.error,
                                             &st.rounding.error})
        explained = explained || (*se && (*se)->message == e->message);
      ASSERT_TRUE(explained) << "unexplained error after " << kind << ": " << e->message;
    }
    if (waited) {  // settled: every stage the state asks for arrived or holds its error
      ASSERT_FALSE(d.busy());
      const Stages& st = d.stages();
      if (!d.head_gallery()) {
        ASSERT_TRUE(st.heads.error) << "no ranking and no error";
      }
      if (d.head_gallery() && !d.profiles()) {
        ASSERT_TRUE(st.profiles.error) << "no profiles and no error";
      }
      if (d.head_gallery() && !d.reconstruction()) {
        ASSERT_TRUE(st.recon.error) << "no reconstruction and no error";
      }
      if (d.reconstruction() && !d.cad_preview()) {
        ASSERT_TRUE(st.cad.error) << "no CAD preview and no error";
      }
    }
  }

  // Walk the stacks down and back up: they hold exactly what the rules say (work queued on the way is
  // cancelled; only the edit states are compared).
  d.wait_idle();
  const Snap top = snap_of(d);
  for (size_t i = sh.undo.size(); i-- > 0;) {
    ASSERT_TRUE(d.apply(cmd::Undo{}));
    ASSERT_TRUE(d.apply(cmd::Cancel{}));
    ASSERT_TRUE(snap_of(d) == sh.undo[i]) << "undo step " << i;
  }
  ASSERT_FALSE(d.apply(cmd::Undo{})) << "more undo states than the rules push";
  for (size_t i = 0; i < sh.undo.size() + sh.redo.size(); ++i) {
    ASSERT_TRUE(d.apply(cmd::Redo{}));
    ASSERT_TRUE(d.apply(cmd::Cancel{}));
  }
  ASSERT_FALSE(d.apply(cmd::Redo{}));
  ASSERT_TRUE(snap_of(d) == (sh.redo.empty() ? top : sh.redo.front()));
  ASSERT_TRUE(d.apply(cmd::Cancel{}));
  d.wait_idle();

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%d commands in %.1f s (%d expensive); exports %d, parameters accepted %d, swaps %d, "
              "interpolations %d, commands seeing a valid CAD solid %d\n",
              kCommands, seconds, expensive, exports_written, params_accepted, swaps_applied, interpolations,
              valid_cads);
  for (const auto& [k, v] : counts) std::printf("  %-34s %5d  %7.2f s\n", k.c_str(), v, seconds_by_kind[k]);
  // Every kind of command was exercised, and enough of them did real work (thresholds for 10,000
  // commands, scaled to the count).
  const double scale = kCommands / 10000.0;
  EXPECT_GE(counts["open"], 5);  // every input opened at least once
  EXPECT_GE(counts["select_head"] + counts["select_head + cancel"], 3);
  if (kCommands >= 10000) {
    EXPECT_GT(counts["undo across a re-fit"] + counts["redo across a re-fit"], 0);
  }
  EXPECT_GT(swaps_applied, int(100 * scale));
  EXPECT_GT(params_accepted, int(100 * scale));
  EXPECT_GT(exports_written, int(20 * scale));
  EXPECT_GT(interpolations, int(5 * scale));
  EXPECT_GT(valid_cads, int(1000 * scale));
  EXPECT_GT(counts["set_parameter"], int(500 * scale));
  EXPECT_GT(counts["export failing"], 0);
  EXPECT_GT(counts["cancel"], 0);
}
