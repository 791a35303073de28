#pragma once
// Document: what the GUI shows and edits. It holds the opened Model, the edit state (rounding preview
// radius, display toggles), cached stage results computed from them, the error to show, the open
// panels, recent files and undo/redo stacks. It changes only through apply(Command) (core/document/
// command.h) and poll(); the UI reads it through const accessors and never blocks on it.
//
// Long work (opening, rounding, the network's head ranking and the chosen pair's profiles; later fitting
// and CAD) runs on the Worker. apply() validates
// and queues; poll(), called once per frame on the UI thread, applies finished work. A stage result is
// cached under a key made of its inputs (model id, parameters): when an edit changes the key the stage is
// recomputed, and a result that arrives for a stale key is dropped. Pipeline stages add their
// StageResult fields to Stages and their inputs to EditState.
//
// Stage chain: open -> heads (every (head, orientation) pair ranked, core/document/head_stage.h; only
// when DocumentOptions::extrusion_weights names a weights file) -> profiles of the chosen pair (the
// best-ranked one, or the select_head override) and its full reconstruction (core/infer/reconstruct.h;
// only when DocumentOptions::assets names the reconstruction's assets) -> the CAD preview with the
// sketch edits (swap_sketch, set_parameter) applied (core/document/reconstruct_stage.h). A stage's key includes its upstream key, so an
// override recomputes everything after the ranking and nothing before it.
//
// Frame: meshes and STEP open in their own frame (DocumentOptions::align, core/input load_input.h);
// Model::alignment says how it lies in the input's pose, the viewer shows the part in it, and exports
// (STEP, STL, model JSON, FreeCAD) are turned back into the input's pose. turn_frame, snap_frame and
// set_frame voxelize the input's surface again in the new frame (a new Model: every stage reruns).
//
// Fine input: models open with EditState::fine_resolution (DocumentOptions::fine_resolution at first);
// the viewer shows their fine surface (Model::surface) unless EditState::network_grid asks for the 64³
// grid's (set_network_grid), and the CAD preview's deviation is measured against the fine input
// (Stages::target, core/document/deviation_target.h). set_fine makes the open model again with another
// resolution (a new Model: every stage reruns).
//
// Undo: every edit command (open, rounding preview, wireframe, transparency, select head, frame, fine,
// network grid) pushes the EditState it
// replaces; models are shared, so a snapshot is cheap. A failed command (a file that cannot be read, a
// value out of range) sets error() and leaves the document as it was.

#include <atomic>
#include <cstdint>
#include <map>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/document/command.h"
#include "core/document/head_stage.h"
#include "core/document/interpolation_stage.h"
#include "core/document/model.h"
#include "core/document/reconstruct_stage.h"
#include "core/document/worker.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad {

struct DocumentOptions {
  double max_rounding_radius = 8.0;  ///< voxels; set_rounding_preview above this is rejected
  size_t max_undo = 100;             ///< undo states kept (oldest dropped)
  size_t max_recent = 10;            ///< recent files kept
  std::string extrusion_weights;     ///< extrusion network weights; empty: no head ranking stage
  HeadStageOptions heads;            ///< orientation set, gallery surfaces
  ReconstructAssets assets;          ///< reconstruction assets; empty extrusion_weights: no reconstruction
  ReconstructOptions reconstruct;    ///< its options (head/orientation are set from the chosen pair)
  /// true: reconstruct as soon as the ranking is in; false: only while something shows the result
  /// (the sketches, parameters or export panel, or the CAD overlay), as the GUI does.
  bool reconstruct_on_open = true;
  /// How meshes and STEP open: AlignMode::Auto turns them into their own frame (core/align) before
  /// voxelizing, as `prismcad reconstruct` does by default; None keeps the input's pose. Voxel grids
  /// always keep the file's frame. The frame commands (turn_frame, snap_frame, set_frame) change it.
  AlignMode align = AlignMode::Auto;
  /// The fine input's cells per axis for opens (InputOptions::fine_resolution; 0: off, the 64³ grid
  /// only, the view and deviation as before the fine input). `prismcad gui --fine N`; the
  /// SetFineResolution command changes it (EditState::fine_resolution).
  int fine_resolution = 256;
  DeviationTargetOptions deviation;  ///< the deviation overlay's fine SDF (core/document/deviation_target.h)
};

/// Everything an undo restores.
struct EditState {
  std::shared_ptr<const Model> model;  ///< null: nothing opened
  double rounding_radius = 0.0;        ///< voxels; 0 = preview off
  bool wireframe = false;
  bool transparent = false;
  int head_recipe = -1;       ///< select_head override: recipe index; -1 = the best-ranked pair
  int head_orientation = -1;  ///< with head_recipe: index into all_orientations()
  SketchEdits sketch_edits;   ///< swaps and re-solved sketches over the chosen pair's reconstruction
  uint64_t edits_id = 0;      ///< identifies sketch_edits (cache key); 0 = none
  CadOverlay cad_overlay = CadOverlay::Off;
  int fine_resolution = 256;  ///< the fine input of the open model and of later opens (0: off)
  bool network_grid = false;  ///< the viewer shows the network's 64³ grid instead of the fine surface
};

/// A cached result of one stage: valid when `key` matches the current inputs' key.
template <typename T>
struct StageResult {
  uint64_t key = 0;                   ///< inputs it was (or is being) computed for; 0 = none
  std::shared_ptr<const T> value;     ///< null while pending or after an error
  std::optional<Error> error;
  bool pending = false;
};

/// The target rounded with the preview radius (paper's rounding augmentation) and its surface.
struct RoundedSurface {
  double radius = 0.0;  ///< voxels
  TriMesh surface;      ///< model frame
};

/// Stage results, filled by the worker. Later stages (heads, profiles, sketches, CAD) add fields.
struct Stages {
  StageResult<RoundedSurface> rounding;
  StageResult<HeadGallery> heads;      ///< every pair ranked, with gallery surfaces
  StageResult<ProfileStage> profiles;  ///< the chosen pair's profiles, envelopes, planes, loops
  StageResult<ReconstructResult> recon;  ///< the chosen pair's reconstruction (no edits)
  StageResult<DeviationTarget> target; ///< what the deviation is measured against (once per model)
  StageResult<CadPreview> cad;         ///< the reconstruction with the edits, tessellated, deviation
  StageResult<Interpolation> interpolation;  ///< the last interpolate command's shape and sketch
};

/// The last camera preset asked for; `serial` grows on each request so the UI sees repeats.
struct ViewRequest {
  ViewPreset preset = ViewPreset::Iso;
  uint64_t serial = 0;
};

class Document {
 public:
  explicit Document(DocumentOptions opts = {});
  ~Document();
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;

  /// Applies a command. Errors (also kept in error() for the UI): a missing file, a value out of
  /// range, nothing to undo. Long work is queued: its own failure arrives through poll().
  Status apply(const Command& c);
  /// Applies finished background work (UI thread, once per frame). True when anything changed.
  bool poll();
  /// Waits for all background work, polling, until none is left (scripts, tests).
  void wait_idle();

  const EditState& state() const { return state_; }
  const Model* model() const { return state_.model.get(); }
  const Stages& stages() const { return stages_; }
  /// The rounded surface for the current radius, or null (off, pending or failed).
  const RoundedSurface* rounded_preview() const;
  /// The ranked pairs of the current model, or null (no weights, pending or failed).
  const HeadGallery* head_gallery() const;
  /// Index into head_gallery()->ranking.pairs of the chosen pair (the override when it was ranked,
  /// else the best), or -1 when there is no ranking.
  int chosen_pair() const;
  const RankedHead* chosen_head() const;
  /// The chosen pair's profiles, or null (pending, failed, no ranking).
  const ProfileStage* profiles() const;
  /// The chosen pair's reconstruction without edits, or null (pending, failed, not configured).
  const ReconstructResult* reconstruction() const;
  /// The CAD preview for the current edits (or the parameter drag's preview), or null (pending,
  /// failed, no reconstruction). During a drag, while the next value's rebuild is pending
  /// (stages().cad.pending), the last value's preview stays here.
  const CadPreview* cad_preview() const;
  /// What the CAD preview's deviation is measured against (the fine input), or null (pending, not
  /// wanted: it is made with the first CAD preview of a model).
  const DeviationTarget* deviation_target() const;
  /// The sketch edits the CAD preview shows: a parameter drag's while one is in progress, else the
  /// edit state's.
  const SketchEdits& shown_edits() const { return draft_ ? draft_->edits : state_.sketch_edits; }
  bool previewing() const { return draft_.has_value(); }
  /// The id of the parameter drag's current value (grows with every preview_parameter), 0 when no
  /// drag is in progress.
  uint64_t draft_id() const { return draft_ ? draft_->id : 0; }
  /// The id of the drag value whose rebuild cad_preview() shows (0: none, or the edit state's).
  /// A drag that outpaces the builder still sees each finished rebuild: a value's preview is shown
  /// when it is newer than the one on screen, although a later value's rebuild is pending.
  uint64_t cad_shown_draft() const { return cad_shown_draft_; }
  /// The interpolation asked for by the last interpolate command, or null (none, pending, failed).
  const Interpolation* interpolation() const;
  const cmd::Interpolate& interpolation_request() const { return interp_; }
  const std::optional<Error>& error() const { return error_; }
  /// A short line for the status bar ("opened bracket.npy", "cancelled").
  const std::string& message() const { return message_; }
  const ViewRequest& view_request() const { return view_; }
  bool panel_open(PanelId p) const;
  const std::vector<std::string>& recent_files() const { return recent_; }
  void set_recent_files(std::vector<std::string> files);
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  bool busy() const { return worker_.busy() || opening_; }
  Worker::Status job_status() const { return worker_.status(); }
  /// Grows on every change of the edit state or a stage (the UI re-uploads meshes when it changes).
  uint64_t revision() const { return revision_; }
  const DocumentOptions& options() const { return opts_; }

 private:
  Status fail(Error e);
  void push_undo();
  void set_state(EditState s);  ///< replaces the edit state and refreshes stages
  void refresh_stages();
  void add_recent(const std::string& path);
  Status open(const std::string& path);
  Status set_rounding(double r);
  Status select_head(const cmd::SelectHead& h);
  void refresh_rounding();
  void refresh_heads();
  void refresh_profiles();
  void refresh_recon();
  void refresh_cad();
  void refresh_target();
  uint64_t target_key() const;
  Status set_fine(int cells);
  uint64_t recon_key() const;
  uint64_t cad_key() const;
  Status swap_sketch(const cmd::SwapSketch& c);
  Status set_parameter(const cmd::SetParameter& c);
  Status export_result(const cmd::Export& c);
  Status interpolate(const cmd::Interpolate& c);
  Status preview_parameter(const cmd::PreviewParameter& c);
  Status export_interpolation(const cmd::ExportInterpolation& c);
  /// The frame edits: realign the open model's surface with `mode` / `rotation` on the worker; the
  /// new model replaces the open one as one undoable edit (`what` words the status line).
  Status set_frame(AlignMode mode, const Mat3d& rotation, const std::string& what);
  /// Reloads the open model on the worker (`load` makes the new one), then puts it in the state as one
  /// undoable step, the loops' edits and the interpolation dropped; `apply` edits that state and
  /// returns the status message. A cancelled load says `cancelled`; a failed one is the error.
  void reload_model(const std::string& task, const std::string& cancelled,
                    std::function<Expected<std::shared_ptr<const Model>>(const Progress&)> load,
                    std::function<std::string(EditState&)> apply);
  Status turn_frame(const cmd::TurnFrame& c);
  Status snap_frame(const cmd::SnapFrame& c);
  void refresh_interpolation();
  uint64_t interpolation_key() const;
  bool reconstruction_wanted() const;

  DocumentOptions opts_;
  EditState state_;
  Stages stages_;
  std::vector<EditState> undo_, redo_;
  std::optional<Error> error_;
  std::string message_;
  ViewRequest view_;
  std::map<PanelId, bool> panels_;
  std::vector<std::string> recent_;
  uint64_t next_model_id_ = 1;
  uint64_t revision_ = 0;
  bool opening_ = false;
  struct NetSlot;                    ///< the loaded network; only the worker thread touches it
  std::shared_ptr<NetSlot> net_;
  struct ReconSlot;                  ///< the loaded Reconstructor; only the worker thread touches it
  std::shared_ptr<ReconSlot> recon_;
  uint64_t next_edits_id_ = 1;
  /// A parameter drag in progress (preview_parameter): the edits it shows instead of the edit state's,
  /// until the next edit command. Not undoable.
  struct Draft {
    SketchEdits edits;
    uint64_t id = 0;
  };
  std::optional<Draft> draft_;
  bool drag_committed_ = false;  ///< set_parameter ends a drag: its last preview stays until the rebuild
  uint64_t cad_shown_draft_ = 0;  ///< see cad_shown_draft()
  /// The CAD stage's current key, read by queued rebuilds so that one for a stale key is skipped.
  std::shared_ptr<std::atomic<uint64_t>> cad_latest_ = std::make_shared<std::atomic<uint64_t>>(0);
  cmd::Interpolate interp_;
  bool interp_active_ = false;
  struct AeSlot;                     ///< the profile autoencoder; only the worker thread touches it
  std::shared_ptr<AeSlot> ae_;
  Worker worker_;  // last: destroyed (joined) first, before the state its completions touch
};

}  // namespace prismcad
