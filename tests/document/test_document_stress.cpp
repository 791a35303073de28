// Random-command stress test of the Document (issue 9): 10,000 seeded random commands of every kind
// the UI issues — open (good voxel and mesh files, a corrupt file, a missing path, a directory, an
// empty name), rounding preview (valid and out of range), wireframe and transparency toggles, undo,
// redo, panels, views, frames, cancel, dismiss error, select head (no network configured) — applied
// as the UI does (poll between commands, wait_idle now and then). A shadow model replays the rules
// of document.h (what an edit pushes, what a failure leaves alone, the undo cap); after every
// command the document must agree with it: the edit state, can_undo / can_redo, panels, the view
// serial, a growing revision. At the end the undo and redo stacks are walked to count them exactly.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/document/document.h"
#include "core/voxel/binvox_io.h"
#include "core/voxel/npy_io.h"

using namespace prismcad;
namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/";

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("prismcad_stress_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& n) const { return (path / n).string(); }
};

/// A small signed distance grid of a box [lo, hi) (voxel units), so opening and rounding stay fast.
Grid3f box_sdf(int nx, int ny, int nz, Vec3d lo, Vec3d hi) {
  Grid3f g(nx, ny, nz, 0.0f);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Vec3d c{i + 0.5, j + 0.5, k + 0.5};
        const double dx = std::max(lo.x - c.x, c.x - hi.x), dy = std::max(lo.y - c.y, c.y - hi.y),
                     dz = std::max(lo.z - c.z, c.z - hi.z);
        const double out = std::sqrt(std::pow(std::max(dx, 0.0), 2) + std::pow(std::max(dy, 0.0), 2) +
                                     std::pow(std::max(dz, 0.0), 2));
        g(i, j, k) = float(out > 0 ? out : std::max(dx, std::max(dy, dz)));
      }
  return g;
}

/// What an undo restores, as the test can see it.
struct Snap {
  const Model* model = nullptr;
  double radius = 0;
  bool wireframe = false;
  bool transparent = false;
  bool operator==(const Snap& o) const {
    return model == o.model && radius == o.radius && wireframe == o.wireframe && transparent == o.transparent;
  }
};

Snap snap_of(const Document& d) {
  const EditState& s = d.state();
  return {s.model.get(), s.rounding_radius, s.wireframe, s.transparent};
}

/// The document's rules, replayed.
struct Shadow {
  size_t max_undo = 0;
  Snap cur;
  std::vector<Snap> undo, redo;
  std::map<PanelId, bool> panels{{PanelId::Viewer, true}};
  uint64_t view_serial = 0;
  void push() {
    undo.push_back(cur);
    if (undo.size() > max_undo) undo.erase(undo.begin());
    redo.clear();
  }
};

}  // namespace

TEST(DocumentStress, TenThousandRandomCommandsKeepTheDocumentConsistent) {
  TempDir dir;
  // Good inputs: two npy grids, a binvox, a mesh (voxelized at 64³ on open).
  std::vector<std::string> good;
  ASSERT_TRUE(write_npy(dir.file("box.npy"), box_sdf(16, 16, 16, {4, 4, 4}, {12, 12, 10})));
  ASSERT_TRUE(write_npy(dir.file("slab.npy"), box_sdf(20, 14, 12, {3, 3, 2}, {17, 11, 6})));
  Grid3u8 occ(12, 12, 12, 0);
  for (int i = 3; i < 9; ++i)
    for (int j = 2; j < 10; ++j)
      for (int k = 4; k < 8; ++k) occ(i, j, k) = 1;
  ASSERT_TRUE(write_binvox(dir.file("block.binvox"), occ));
  good = {dir.file("box.npy"), dir.file("slab.npy"), dir.file("block.binvox"), kData + "mesh/ascii_tetra.stl"};
  // Bad inputs: files that exist but fail on the worker, and paths that fail at once.
  const std::vector<std::string> bad_on_worker = {kData + "voxel/bad_magic.npy", kData + "voxel/bad_nan.npy",
                                                  kData + "mesh/truncated_binary.stl"};
  const std::vector<std::string> bad_at_once = {dir.file("missing.npy"), dir.path.string(), ""};

  DocumentOptions opts;
  opts.max_undo = 24;  // small, so the oldest-state drop is exercised often
  Document d(opts);
  Shadow sh;
  sh.max_undo = opts.max_undo;

  std::mt19937 rng(20261213);
  auto pick = [&](int n) { return int(std::uniform_int_distribution<int>(0, n - 1)(rng)); };
  const std::vector<PanelId> panels = {PanelId::FileBrowser, PanelId::HelpKeys, PanelId::Viewer};
  const std::vector<ViewPreset> views = {ViewPreset::Top, ViewPreset::Front, ViewPreset::Side, ViewPreset::Iso,
                                         ViewPreset::Fit};
  std::map<std::string, int> counts;
  uint64_t last_revision = d.revision();
  const auto t0 = std::chrono::steady_clock::now();
  const int kCommands = 10000;

  for (int n = 0; n < kCommands; ++n) {
    SCOPED_TRACE("command " + std::to_string(n));
    const int r = pick(100);
    if (r < 4) {  // open a good file: queued; its completion pushes the state it replaces
      // The mesh is voxelized at 64³ on open (slow, and its rounding too): one open in eight.
      const std::string& path = pick(8) == 0 ? good.back() : good[size_t(pick(int(good.size()) - 1))];
      ASSERT_TRUE(d.apply(cmd::Open{path}));
      d.wait_idle();
      ASSERT_NE(d.model(), nullptr);
      ASSERT_NE(d.model(), sh.cur.model) << "a successful open gives a new model";
      ASSERT_EQ(d.model()->path, path);
      ASSERT_FALSE(d.error());
      sh.push();
      sh.cur = Snap{d.model(), 0.0, sh.cur.wireframe, sh.cur.transparent};
      ASSERT_EQ(d.recent_files().front(), path);
      ++counts["open"];
    } else if (r < 6) {  // a corrupt file: the worker fails, nothing changes
      ASSERT_TRUE(d.apply(cmd::Open{bad_on_worker[size_t(pick(int(bad_on_worker.size())))]}));
      d.wait_idle();
      ASSERT_TRUE(d.error());
      ++counts["open bad"];
    } else if (r < 8) {  // missing, a directory, no name: refused at once
      ASSERT_FALSE(d.apply(cmd::Open{bad_at_once[size_t(pick(int(bad_at_once.size())))]}));
      ASSERT_TRUE(d.error());
      ++counts["open refused"];
    } else if (r < 22) {  // rounding preview, sometimes out of range or with no model
      const double radii[] = {0.0, 0.5, 1.0, 1.5, 2.0, 3.7, 8.0, 8.5, -1.0, std::nan("")};
      const double radius = radii[pick(10)];
      const bool valid = std::isfinite(radius) && radius >= 0 && radius <= opts.max_rounding_radius;
      Status st = d.apply(cmd::SetRoundingPreview{radius});
      if (!valid || !sh.cur.model) {
        ASSERT_FALSE(st);
        ASSERT_TRUE(d.error());
      } else {
        ASSERT_TRUE(st) << st.error().message;
        if (radius != sh.cur.radius) {
          sh.push();
          sh.cur.radius = radius;
        }
      }
      ++counts["rounding"];
    } else if (r < 32) {
      const bool on = pick(2) == 1;
      ASSERT_TRUE(d.apply(cmd::SetWireframe{on}));
      if (on != sh.cur.wireframe) { sh.push(); sh.cur.wireframe = on; }
      ++counts["wireframe"];
    } else if (r < 42) {
      const bool on = pick(2) == 1;
      ASSERT_TRUE(d.apply(cmd::SetTransparency{on}));
      if (on != sh.cur.transparent) { sh.push(); sh.cur.transparent = on; }
      ++counts["transparency"];
    } else if (r < 60) {
      Status st = d.apply(cmd::Undo{});
      ASSERT_EQ(bool(st), !sh.undo.empty());
      if (st) {
        sh.redo.push_back(sh.cur);
        sh.cur = sh.undo.back();
        sh.undo.pop_back();
      }
      ++counts["undo"];
    } else if (r < 72) {
      Status st = d.apply(cmd::Redo{});
      ASSERT_EQ(bool(st), !sh.redo.empty());
      if (st) {
        sh.undo.push_back(sh.cur);
        sh.cur = sh.redo.back();
        sh.redo.pop_back();
      }
      ++counts["redo"];
    } else if (r < 80) {
      const cmd::Panel p{panels[size_t(pick(3))], pick(2) == 1};
      ASSERT_TRUE(d.apply(p));
      sh.panels[p.id] = p.open;
      ++counts["panel"];
    } else if (r < 86) {
      ASSERT_TRUE(d.apply(cmd::View{views[size_t(pick(5))]}));
      ++sh.view_serial;
      ++counts["view"];
    } else if (r < 89) {
      const int frames = pick(4) - 1;  // -1 is refused
      ASSERT_EQ(bool(d.apply(cmd::Frames{frames})), frames >= 0);
      ++counts["frames"];
    } else if (r < 93) {
      ASSERT_TRUE(d.apply(cmd::Cancel{}));
      ++counts["cancel"];
    } else if (r < 97) {
      ASSERT_TRUE(d.apply(cmd::DismissError{}));
      ASSERT_FALSE(d.error());
      ++counts["dismiss_error"];
    } else {  // no network weights are configured: refused, nothing changes
      ASSERT_FALSE(d.apply(cmd::SelectHead{pick(18), 0}));
      ++counts["select_head"];
    }

    // The UI polls once per frame; now and then a script waits for all background work.
    if (pick(10) == 0) d.wait_idle();
    else d.poll();

    ASSERT_TRUE(snap_of(d) == sh.cur) << "edit state differs from the replayed rules";
    ASSERT_EQ(d.can_undo(), !sh.undo.empty());
    ASSERT_EQ(d.can_redo(), !sh.redo.empty());
    for (PanelId p : panels) ASSERT_EQ(d.panel_open(p), sh.panels[p]) << panel_name(p);
    ASSERT_EQ(d.view_request().serial, sh.view_serial);
    ASSERT_GE(d.revision(), last_revision);
    last_revision = d.revision();
    ASSERT_LE(d.recent_files().size(), opts.max_recent);
    if (d.model()) {
      ASSERT_GT(d.model()->sdf.size(), 0u);
    }
    const RoundedSurface* rp = d.rounded_preview();
    if (rp) {
      ASSERT_EQ(rp->radius, sh.cur.radius);
    }
    if (sh.cur.radius == 0) {
      ASSERT_EQ(rp, nullptr);
    }
  }

  // Settled: no work left; the preview, if on, is either computed for this radius or failed.
  d.wait_idle();
  ASSERT_FALSE(d.busy());
  if (sh.cur.model && sh.cur.radius > 0) {
    const bool has = d.rounded_preview() != nullptr;
    ASSERT_TRUE(has || d.stages().rounding.error) << "the preview neither arrived nor failed";
  }
  // The stacks hold exactly what the rules say: walk down and back up.
  const Snap top = snap_of(d);
  for (size_t i = sh.undo.size(); i-- > 0;) {
    ASSERT_TRUE(d.apply(cmd::Undo{}));
    ASSERT_TRUE(snap_of(d) == sh.undo[i]) << "undo step " << i;
  }
  ASSERT_FALSE(d.apply(cmd::Undo{})) << "more undo states than the rules push";
  for (size_t i = 0; i < sh.undo.size() + sh.redo.size(); ++i) ASSERT_TRUE(d.apply(cmd::Redo{}));
  ASSERT_FALSE(d.apply(cmd::Redo{}));
  const Snap end = sh.redo.empty() ? top : sh.redo.front();
  ASSERT_TRUE(snap_of(d) == end);
  d.wait_idle();

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string summary;
  for (const auto& [k, v] : counts) summary += k + " " + std::to_string(v) + ", ";
  std::printf("%d commands in %.1f s: %s\n", kCommands, seconds, summary.c_str());
  EXPECT_GT(counts["open"], 100);
  EXPECT_GT(counts["undo"], 1000);
}
