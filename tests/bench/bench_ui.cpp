// GUI frame benchmarks on the headless backend (EGL; llvmpipe on the CI machine), 1280x800 with the
// bundled sample loaded:
//   BM_FrameIdle    a frame where nothing changed (the viewport image is reused);
//   BM_FrameOrbit   a frame while orbiting (the scene is redrawn every frame);
//   BM_FrameWireframeOrbit  the same in wireframe;
//   BM_FrameEmpty   no model;
//   BM_RoundingPreview  the document's rounding stage for r = 3 (worker, round_sdf + marching cubes);
//   BM_FrameHeadGallery  an idle frame with the head gallery open (108 ranked pairs; the visible
//                        thumbnails were rendered in the set-up frames and are cached textures);
//   BM_FrameHeadGalleryOrbit  the same while orbiting the viewer;
//   BM_FrameOrbitDrag, BM_FrameHeadGalleryOrbitDrag  orbiting by a mouse drag over the viewport (drawn
//                        at half resolution while the drag lasts, UiState::view_interacting);
//   BM_FrameHeadGalleryFullRedraw  the idle gallery frame with every pixel redrawn (what an idle frame
//                        cost before frames redrew only their damage, app/gui/draw_damage.h);
//   BM_FrameHeadGalleryHover  the mouse moving from thumbnail to thumbnail (hover highlight, tooltip);
//   BM_FrameProfiles  an idle frame with the profiles panel open;
//   BM_ParameterDrag     a slider dragged at 60 frames a second: one preview_parameter per 16 ms
//                        frame; per value, the time until the viewer shows it or a later value
//                        (Document::cad_shown_draft; median and worst, ms), and the release's
//                        set_parameter until its CAD;
//   BM_SetParameterRebuild  parameter edit to updated CAD preview: set_parameter (libslvs re-solve, on
//                        the calling thread) + the worker's rebuild (reassemble, OCCT build, tessellate,
//                        deviation), as a slider release does.
//   BM_OpenMesh/0, /256  opening a 104,624-triangle STL plate (the marching cubes of a 168 x 98 x 24 plate
//                        with five round holes, written to a temporary file) in a Document without a
//                        network, --fine 0 and 256 (256: the view shows the mesh's own triangles);
//   BM_FineSurface       of that, what the fine surface adds: the mesh copied and split at its creases.
// Each frame ends with glFinish so the GPU (software) work is inside the measurement.
#include <benchmark/benchmark.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <unistd.h>

#include <filesystem>

#include "app/gui/gui_session.h"
#include "core/mesh/marching_cubes.h"
#include "core/mesh/mesh_io.h"
#include "app/gui/run_headless.h"
#include "render/gl.h"
#include "render/gl_context.h"

using namespace prismcad;
using namespace prismcad::app;

namespace {

const std::string kSample = std::string(PRISMCAD_ASSETS_DIR) + "/samples/bracket.npy";

struct Fixture {
  std::unique_ptr<render::GlContext> ctx;
  std::unique_ptr<GuiSession> session;
  render::Framebuffer fb;
  bool ok = false;
  explicit Fixture(bool load, bool wireframe = false, PanelId panel = PanelId::Viewer) {
    render::ContextOptions o;
    auto c = render::create_context(default_headless_backend(), o);
    if (!c) return;
    ctx = std::move(*c);
    ui::UiOptions uo;
    uo.headless = true;
    session = std::make_unique<GuiSession>(uo);
    if (!session->init(*ctx) || !fb.resize(o.width, o.height)) return;
    if (load) {
      (void)session->apply(cmd::Open{kSample});
      session->doc().wait_idle();
    }
    if (wireframe) (void)session->apply(cmd::SetWireframe{true});
    if (panel != PanelId::Viewer) (void)session->apply(cmd::Panel{panel, true});
    for (int i = 0; i < 3; ++i) frame();
    ok = true;
  }
  ~Fixture() { session.reset(); }
  void frame(bool full_redraw = false) {
    GuiSession::FrameInput in;
    in.width = fb.width();
    in.height = fb.height();
    in.target = &fb;
    in.full_redraw = full_redraw;
    session->frame(in);
    glFinish();
  }
};

/// `dragged`: the orbit is a mouse drag over the viewport (the viewer then draws at half resolution,
/// UiState::view_interacting, as the drag handler sets it); else the camera moves on its own (a script,
/// the wheel), drawn at full resolution.
void run(benchmark::State& state, bool load, bool orbit, bool wireframe = false, PanelId panel = PanelId::Viewer,
         bool dragged = false) {
  Fixture f(load, wireframe, panel);
  if (!f.ok) {
    state.SkipWithError("no headless GL context");
    return;
  }
  for (auto _ : state) {
    if (orbit) f.session->ui_state().camera.orbit(2, 0);
    if (dragged) f.session->ui_state().view_interacting = true;
    f.frame();
  }
}

void BM_FrameIdle(benchmark::State& s) { run(s, true, false); }
void BM_FrameOrbit(benchmark::State& s) { run(s, true, true); }
void BM_FrameWireframeOrbit(benchmark::State& s) { run(s, true, true, true); }
void BM_FrameEmpty(benchmark::State& s) { run(s, false, false); }
void BM_FrameHeadGallery(benchmark::State& s) { run(s, true, false, false, PanelId::Heads); }
void BM_FrameHeadGalleryOrbit(benchmark::State& s) { run(s, true, true, false, PanelId::Heads); }
void BM_FrameOrbitDrag(benchmark::State& s) { run(s, true, true, false, PanelId::Viewer, true); }
void BM_FrameHeadGalleryOrbitDrag(benchmark::State& s) { run(s, true, true, false, PanelId::Heads, true); }
void BM_FrameProfiles(benchmark::State& s) { run(s, true, false, false, PanelId::Profiles); }

void BM_FrameHeadGalleryFullRedraw(benchmark::State& state) {
  Fixture f(true, false, PanelId::Heads);
  if (!f.ok) {
    state.SkipWithError("no headless GL context");
    return;
  }
  for (auto _ : state) f.frame(true);
}

void BM_FrameHeadGalleryHover(benchmark::State& state) {
  Fixture f(true, false, PanelId::Heads);
  if (!f.ok || !f.session->ui_state().heads_gl) {
    state.SkipWithError("no headless GL context");
    return;
  }
  // The thumbnails on screen (rendered ones), hovered one after the other.
  std::vector<ImVec2> centres;
  const auto& gl = *f.session->ui_state().heads_gl;
  for (size_t i = 0; i < gl.buttons.size(); ++i)
    if (gl.rendered[i] && gl.buttons[i].y1 < float(f.fb.height()))
      centres.emplace_back((gl.buttons[i].x0 + gl.buttons[i].x1) / 2, (gl.buttons[i].y0 + gl.buttons[i].y1) / 2);
  if (centres.empty()) {
    state.SkipWithError("no thumbnail on screen");
    return;
  }
  size_t k = 0;
  long pixels = 0;
  for (auto _ : state) {
    ImGui::GetIO().MousePos = centres[k++ % centres.size()];
    f.frame();
    pixels += f.session->last_frame_pixels();
  }
  state.counters["redrawn_pixels"] = double(pixels) / double(std::max<int64_t>(1, state.iterations()));
}

void BM_RoundingPreview(benchmark::State& state) {
  Document doc;
  (void)doc.apply(cmd::Open{kSample});
  doc.wait_idle();
  double r = 3.0;
  for (auto _ : state) {
    (void)doc.apply(cmd::SetRoundingPreview{r});
    doc.wait_idle();
    r = r == 3.0 ? 3.0001 : 3.0;  // a new key each time, so the stage recomputes
  }
}

/// Options of a document that reconstructs on open (no head surfaces), or false with the benchmark
/// skipped when the assets are missing.
bool reconstructing_options(benchmark::State& state, DocumentOptions* o) {
  *o = default_document_options();
  if (o->assets.extrusion_weights.empty()) {
    state.SkipWithError("no reconstruction assets");
    return false;
  }
  o->reconstruct_on_open = true;
  o->heads.surfaces = false;
  return true;
}

/// Opens the sample and finds the first loop whose sketch has a dimension; false with the benchmark
/// skipped when there is none.
bool first_dimension(benchmark::State& state, Document& doc, int* loop, Dimension* dim) {
  (void)doc.apply(cmd::Open{kSample});
  doc.wait_idle();
  const ReconstructResult* r = doc.reconstruction();
  *loop = -1;
  for (int i = 0; r && i < int(r->loops.size()) && *loop < 0; ++i) {
    const ModelSketch* s = edited_sketch(*r, doc.state().sketch_edits, i);
    if (s && !s->sketch.dimensions.empty()) {
      *loop = i;
      *dim = s->sketch.dimensions[0];
    }
  }
  if (*loop < 0) {
    const auto& e = doc.stages().recon.error;
    state.SkipWithError(e ? e->message.c_str() : "no sketch with a dimension");
    return false;
  }
  return true;
}

void BM_SetParameterRebuild(benchmark::State& state) {
  DocumentOptions o;
  if (!reconstructing_options(state, &o)) return;
  Document doc(o);
  int loop = -1;
  Dimension dim;
  if (!first_dimension(state, doc, &loop, &dim)) return;
  bool up = true;
  for (auto _ : state) {
    const double v = dim.value * (up ? 1.02 : 1.0);
    up = !up;
    if (!doc.apply(cmd::SetParameter{loop, dim.name, v})) {
      state.SkipWithError(doc.error()->message.c_str());
      return;
    }
    doc.wait_idle();
  }
  if (const CadPreview* cad = doc.cad_preview()) {
    state.counters["worker_ms"] = cad->rebuild_ms;
    state.counters["solid_ms"] = cad->solid_ms;
    state.counters["tessellate_ms"] = cad->tessellate_ms;
  }
}

void BM_ParameterDrag(benchmark::State& state) {
  DocumentOptions o;
  if (!reconstructing_options(state, &o)) return;
  Document doc(o);
  int loop = -1;
  Dimension dim;
  if (!first_dimension(state, doc, &loop, &dim)) return;
  using Clock = std::chrono::steady_clock;
  std::vector<double> latency, release;
  for (auto _ : state) {
    // 30 frames of drag over +-5% of the value, then the release.
    // Each value waits until the preview on screen is of it or of a later value (cad_shown_draft).
    std::vector<std::pair<uint64_t, Clock::time_point>> waiting;
    const Clock::time_point start = Clock::now();
    auto settle = [&] {
      const uint64_t shown = doc.cad_shown_draft();
      size_t done = 0;
      while (done < waiting.size() && waiting[done].first <= shown) {
        latency.push_back(std::chrono::duration<double, std::milli>(Clock::now() - waiting[done].second).count());
        ++done;
      }
      waiting.erase(waiting.begin(), waiting.begin() + long(done));
    };
    for (int f = 0; f < 30; ++f) {
      const double v = dim.value * (1.0 + 0.05 * std::sin(f * 0.21));
      const Clock::time_point asked = Clock::now();
      if (doc.apply(cmd::PreviewParameter{loop, dim.name, v})) waiting.emplace_back(doc.draft_id(), asked);
      const Clock::time_point frame_end = start + std::chrono::microseconds(16667 * (f + 1));
      do {
        doc.poll();
        settle();
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      } while (Clock::now() < frame_end);
    }
    const Clock::time_point rel = Clock::now();
    (void)doc.apply(cmd::SetParameter{loop, dim.name, dim.value});
    doc.wait_idle();
    const double rel_ms = std::chrono::duration<double, std::milli>(Clock::now() - rel).count();
    // Values still waiting at the release were overtaken by it.
    for (const auto& w : waiting) latency.push_back(std::chrono::duration<double, std::milli>(Clock::now() - w.second).count());
    release.push_back(rel_ms);
  }
  std::sort(latency.begin(), latency.end());
  std::sort(release.begin(), release.end());
  if (!latency.empty()) {
    state.counters["median_ms"] = latency[latency.size() / 2];
    state.counters["worst_ms"] = latency.back();
  }
  if (!release.empty()) {
    state.counters["release_median_ms"] = release[release.size() / 2];
    state.counters["release_worst_ms"] = release.back();
  }
}

}  // namespace

BENCHMARK(BM_FrameIdle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameOrbit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameWireframeOrbit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameEmpty)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameHeadGallery)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameHeadGalleryOrbit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameOrbitDrag)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameHeadGalleryOrbitDrag)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameProfiles)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameHeadGalleryFullRedraw)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameHeadGalleryHover)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParameterDrag)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_SetParameterRebuild)->Unit(benchmark::kMillisecond)->Iterations(20);
BENCHMARK(BM_RoundingPreview)->Unit(benchmark::kMillisecond)->Iterations(3);
namespace {
/// The benchmark's STL plate (see the list above), written once.
const std::string& plate_stl() {
  static std::string path;
  if (!path.empty()) return path;
  const int nx = 176, ny = 106, nz = 32;
  Grid3f g(nx, ny, nz, 0.0f);
  const double holes[5][3] = {{30, 30, 10}, {126, 30, 10}, {30, 76, 10}, {126, 76, 10}, {78, 53, 14}};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Vec3d c{i + 0.5, j + 0.5, k + 0.5};
        const double dx = std::max(4 - c.x, c.x - 172), dy = std::max(4 - c.y, c.y - 102), dz = std::max(4 - c.z, c.z - 28);
        const double out = std::sqrt(std::pow(std::max(dx, 0.0), 2) + std::pow(std::max(dy, 0.0), 2) + std::pow(std::max(dz, 0.0), 2));
        double d = out > 0 ? out : std::max({dx, dy, dz});
        for (const auto& h : holes) d = std::max(d, h[2] - std::hypot(c.x - h[0], c.y - h[1]));
        g(i, j, k) = float(d);
      }
  auto mesh = marching_cubes(g);
  path = (std::filesystem::temp_directory_path() / ("prismcad_bench_plate_" + std::to_string(::getpid()) + ".stl")).string();
  if (!mesh || !write_mesh(path, *mesh)) path.clear();
  return path;
}
}  // namespace

void BM_OpenMesh(benchmark::State& state) {
  const std::string& path = plate_stl();
  if (path.empty()) {
    state.SkipWithError("could not write the plate");
    return;
  }
  DocumentOptions o;
  o.fine_resolution = int(state.range(0));
  for (auto _ : state) {
    Document doc(o);
    (void)doc.apply(cmd::Open{path});
    doc.wait_idle();
    if (!doc.model()) state.SkipWithError("the plate did not open");
    else state.counters["triangles"] = double(doc.model()->surface.triangle_count());
  }
}

void BM_FineSurface(benchmark::State& state) {
  const std::string& path = plate_stl();
  auto mesh = read_mesh(path);
  if (!mesh) {
    state.SkipWithError("could not read the plate");
    return;
  }
  for (auto _ : state) {
    auto copy = std::make_shared<TriMesh>(*mesh);
    TriMesh shown = split_creases(*copy, 30.0);
    benchmark::DoNotOptimize(shown.vertices.data());
  }
  state.counters["triangles"] = double(mesh->triangles.size());
}

BENCHMARK(BM_OpenMesh)->Arg(0)->Arg(256)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FineSurface)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_MAIN();
