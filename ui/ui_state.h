#pragma once
// UiState: what the UI keeps between frames that is not part of the Document — the camera, the GL
// resources that draw the viewport (uploaded meshes, the viewport framebuffer), the file browser's
// directory and selection, and which document revision was last uploaded. The Document holds what
// undo restores and what scripts set; UiState holds how it is looked at.
// GL resources need a current context: call init_gl() once after creating it, release before it goes.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/mesh_renderer.h"
#include "render/texture.h"
#include "render/thumbnail.h"

namespace prismcad::ui {

struct UiOptions {
  bool headless = false;          ///< scripted run: no input, no persistent settings
  float rounding_slider_max = 8;  ///< voxels; the slider's range (the Document validates too)
  std::string start_dir = ".";    ///< file browser's first directory when no model was opened
};

struct FileBrowserState {
  std::string dir;               ///< shown directory, as the user gave it (relative stays relative)
  int filter = 0;                ///< 0 = all supported, i = supported_extensions()[i - 1]
  std::string selected;          ///< file name selected in `dir`
  char path_buf[1024] = {0};     ///< the editable path field
  bool synced = false;           ///< path_buf initialised for `dir`
  struct Entry { std::string name; bool is_dir = false; };
  std::vector<Entry> entries;    ///< listing of `listed_dir` (directories first, then by name)
  std::string listed_dir;        ///< what `entries` lists; relisted when `dir` or the filter changes
  int listed_filter = -1;
  std::string list_error;        ///< why `dir` could not be listed
};

struct ViewerGl {
  render::MeshRenderer target;   ///< the model's surface
  render::MeshRenderer rounded;  ///< the rounding preview
  render::Framebuffer viewport;  ///< the 3D view is drawn here ...
  render::Texture viewport_image;  ///< ... and copied here, which ImGui::Image shows (render/texture.h)
  uint64_t target_model_id = 0;  ///< what is uploaded
  bool target_network = false;   ///< ... and whether it is the network grid's surface
  const void* rounded_ptr = nullptr;
  render::MeshRenderer cad;      ///< the CAD preview's surface (vertex colours: deviation)
  const void* cad_ptr = nullptr; ///< the CadPreview uploaded, and with which colouring
  int cad_mode = -1;
  /// The target's signed distance as a 3D texture: the deviation overlay colours each pixel of the CAD
  /// surface by it (exact per pixel; vertex colours smeared over the tessellation's big flat triangles).
  render::Texture3D target_sdf;
  uint64_t sdf_target_key = 0;   ///< Stages::target.key of the DeviationTarget whose display grid target_sdf holds
  /// What the viewport framebuffer shows; the scene is redrawn only when this changes (an idle frame
  /// then costs the UI alone, which matters on a software renderer).
  struct SceneKey {
    uint64_t revision = ~0ull;
    double yaw = 0, pitch = 0, distance = 0, tx = 0, ty = 0, tz = 0;
    int w = 0, h = 0;
    int scale = 1;  ///< pixels of the view per pixel drawn along each axis (2 while the user moves the view)
    bool operator==(const SceneKey& o) const {
      return revision == o.revision && yaw == o.yaw && pitch == o.pitch && distance == o.distance && tx == o.tx &&
             ty == o.ty && tz == o.tz && w == o.w && h == o.h && scale == o.scale;
    }
  } drawn;
  size_t scene_draws = 0;        ///< times the scene was drawn (tests, benchmarks)
};

/// Head gallery: one thumbnail per ranked pair, rendered once per ranking (the first time it is
/// visible) and kept as a texture.
struct HeadsGl {
  render::MeshRenderer renderer;          ///< shared by the thumbnails (each upload replaces the mesh)
  std::vector<render::Thumbnail> thumbs;  ///< per ranking.pairs entry
  /// The thumbnails copied into plain textures once rendered: llvmpipe samples a texture that is no
  /// framebuffer attachment faster.
  std::vector<std::unique_ptr<render::Texture>> textures;
  std::vector<bool> rendered;
  uint64_t ranking_key = 0;               ///< Stages::heads.key the thumbnails show
  size_t renders = 0;                     ///< thumbnails rendered so far (tests, benchmarks)
  struct Rect { float x0 = 0, y0 = 0, x1 = 0, y1 = 0; };
  std::vector<Rect> buttons;              ///< last frame's screen rectangle of each pair's button (tests)
};

/// Profiles panel: per extrusion, the profile image with its loops' outlines, as textures.
struct ProfilesGl {
  std::vector<std::unique_ptr<render::Texture>> images;
  const void* stage = nullptr;            ///< the ProfileStage the textures show
};

/// Sketch browser and parameter panel state between frames.
struct SketchUiState {
  /// Parameter field values while being edited: (loop, dimension) -> value shown; committed on release.
  std::vector<std::pair<std::pair<int, std::string>, double>> editing;
  struct Button { int loop = 0, candidate = 0; float x0 = 0, y0 = 0, x1 = 0, y1 = 0; };
  std::vector<Button> buttons;  ///< last frame's candidate pictures, screen rectangles (tests)
};

struct UiState {
  UiOptions options;
  SketchUiState sketches;
  char export_path[512] = "part";  ///< export panel: file name without extension
  float interpolation_t = -1;      ///< the t slider while held (-1: follow the document)
  bool interpolation_playing = false;  ///< Play: t steps on by itself
  int interpolation_direction = 1;     ///< +1 or -1, the way Play steps t
  char interpolation_dir[512] = "interpolation";  ///< where Export frames writes
  int interpolation_frames = 10;
  std::unique_ptr<render::Texture> interp_gl;  ///< the decoded shape shown
  const void* interp_shown = nullptr;
  render::OrbitCamera camera;
  /// The user is moving the view (a drag over the viewport: orbit or pan; or the wheel: zoom): the
  /// scene is then drawn at half resolution and shown scaled up, which a software renderer draws in
  /// a third less time, and redrawn at full resolution on the first frame after. Scripts and
  /// headless runs move the view by commands, never by the mouse, so their screenshots are always
  /// full resolution.
  bool view_interacting = false;
  uint64_t seen_view_serial = 0;   ///< last ViewRequest applied to the camera
  uint64_t framed_model_id = 0;    ///< model the camera was last fitted to
  float rounding_slider = 0;       ///< slider value while dragging (committed on release)
  bool frame_pick = false;         ///< frame panel: the next click on the viewer snaps z to that face
  FileBrowserState browser;
  std::unique_ptr<ViewerGl> gl;    ///< null until init_gl()
  std::unique_ptr<HeadsGl> heads_gl;
  std::unique_ptr<ProfilesGl> profiles_gl;
  int thumbnail_size = 112;        ///< head gallery thumbnails, pixels
  float last_frame_ms = 0;         ///< shown in the status bar when not headless

  explicit UiState(UiOptions opts = {});
  /// Compiles shaders and creates GL objects (context current). Errors: shader compile or link.
  Status init_gl();
  /// Deletes GL objects (context current).
  void release_gl() {
    gl.reset();
    heads_gl.reset();
    profiles_gl.reset();
    interp_gl.reset();
    interp_shown = nullptr;
  }
};

}  // namespace prismcad::ui
