#include "core/document/document.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/cad/cad_export.h"
#include "core/cad/cad_solid.h"
#include "core/cad/freecad_export.h"
#include "core/mesh/marching_cubes.h"
#include "core/model/model_json.h"
#include "core/recipe/orientation.h"
#include "core/recipe/recipe.h"
#include "core/voxel/rounding.h"

namespace prismcad {
namespace {

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

/// Cache key of the rounding stage: the model and the radius (bit pattern), never 0.
uint64_t rounding_key(const EditState& s) {
  if (!s.model || s.rounding_radius <= 0) return 0;
  uint64_t bits = 0;
  std::memcpy(&bits, &s.rounding_radius, sizeof bits);
  uint64_t h = s.model->id * 0x9E3779B97F4A7C15ull ^ (bits + 0x632BE59BD9B4E019ull + (s.model->id << 6));
  return h ? h : 1;
}

uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t h = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
  return h ? h : 1;
}

/// Cache key of the head ranking: the model (and that a network is configured), never 0.
uint64_t heads_key(const EditState& s, const DocumentOptions& o) {
  if (!s.model || o.extrusion_weights.empty()) return 0;
  return mix(mix(s.model->id, 0x4845414453ull + uint64_t(o.heads.orientations)), uint64_t(o.heads.rank));
}

}  // namespace

/// The extrusion network, loaded on first use on the worker thread and kept for later models.
struct Document::NetSlot {
  std::string path;
  std::optional<ExtrusionNet> net;
  std::optional<Error> error;
};

/// The reconstruction's networks, index and templates, loaded on first use on the worker thread.
struct Document::ReconSlot {
  std::string path;
  std::optional<Reconstructor> rec;
  std::optional<Error> error;
};

/// The profile autoencoder of the interpolation, loaded on first use on the worker thread.
struct Document::AeSlot {
  std::string path;
  std::optional<ProfileAutoencoder> ae;
  std::optional<Error> error;
};

namespace {
/// Loads the reconstruction's assets into `slot` unless they are already there (worker thread).
template <typename Slot>
void ensure_reconstructor(Slot& slot, const ReconstructAssets& assets, const Progress& pr) {
  if (slot.path == assets.extrusion_weights) return;
  pr.report(0.0, "loading the reconstruction assets");
  slot.path = assets.extrusion_weights;
  slot.rec.reset();
  slot.error.reset();
  auto rec = Reconstructor::load(assets);
  if (rec) slot.rec = std::move(*rec);
  else slot.error = rec.error();
}
/// Loads the profile autoencoder into `slot` unless it is already there (worker thread).
template <typename Slot>
void ensure_autoencoder(Slot& slot, const ReconstructAssets& assets) {
  if (slot.path == assets.profile_weights) return;
  slot.path = assets.profile_weights;
  slot.ae.reset();
  slot.error.reset();
  auto ae = ProfileAutoencoder::load(assets.profile_weights);
  if (ae) slot.ae = std::move(*ae);
  else slot.error = ae.error();
}
}  // namespace

Document::Document(DocumentOptions opts)
    : opts_(opts),
      net_(std::make_shared<NetSlot>()),
      recon_(std::make_shared<ReconSlot>()),
      ae_(std::make_shared<AeSlot>()) {
  panels_[PanelId::Viewer] = true;
  state_.fine_resolution = opts_.fine_resolution;
}

Document::~Document() = default;

Status Document::fail(Error e) {
  error_ = e;
  ++revision_;
  return e;
}

void Document::push_undo() {
  undo_.push_back(state_);
  if (undo_.size() > opts_.max_undo) undo_.erase(undo_.begin());
  redo_.clear();
}

void Document::set_state(EditState s) {
  state_ = std::move(s);
  draft_.reset();  // an edit ends a parameter drag's preview
  ++revision_;
  refresh_stages();
}

const RoundedSurface* Document::rounded_preview() const {
  uint64_t key = rounding_key(state_);
  if (key == 0 || stages_.rounding.key != key) return nullptr;
  return stages_.rounding.value.get();
}

bool Document::panel_open(PanelId p) const {
  auto it = panels_.find(p);
  return it != panels_.end() && it->second;
}

void Document::set_recent_files(std::vector<std::string> files) {
  if (files.size() > opts_.max_recent) files.resize(opts_.max_recent);
  recent_ = std::move(files);
}

void Document::add_recent(const std::string& path) {
  recent_.erase(std::remove(recent_.begin(), recent_.end(), path), recent_.end());
  recent_.insert(recent_.begin(), path);
  if (recent_.size() > opts_.max_recent) recent_.resize(opts_.max_recent);
}

const HeadGallery* Document::head_gallery() const {
  uint64_t key = heads_key(state_, opts_);
  if (key == 0 || stages_.heads.key != key) return nullptr;
  return stages_.heads.value.get();
}

int Document::chosen_pair() const {
  const HeadGallery* g = head_gallery();
  if (!g || g->ranking.pairs.empty()) return -1;
  if (state_.head_recipe >= 0) {
    int i = g->find(state_.head_recipe, state_.head_orientation);
    if (i >= 0) return i;
  }
  return 0;
}

const RankedHead* Document::chosen_head() const {
  int i = chosen_pair();
  return i < 0 ? nullptr : &head_gallery()->ranking.pairs[size_t(i)];
}

const ProfileStage* Document::profiles() const {
  int i = chosen_pair();
  if (i < 0 || stages_.profiles.key != mix(stages_.heads.key, uint64_t(i) + 1)) return nullptr;
  return stages_.profiles.value.get();
}

bool Document::reconstruction_wanted() const {
  return opts_.reconstruct_on_open || state_.cad_overlay != CadOverlay::Off || panel_open(PanelId::Sketches) ||
         panel_open(PanelId::Parameters) || panel_open(PanelId::Export);
}

uint64_t Document::recon_key() const {
  int pair = chosen_pair();
  if (pair < 0 || opts_.assets.extrusion_weights.empty() || !reconstruction_wanted()) return 0;
  return mix(mix(stages_.heads.key, uint64_t(pair) + 1), 0x5245434Full + (state_.head_recipe >= 0 ? 1 : 0));
}

uint64_t Document::target_key() const {
  // Made with a model's first CAD preview (once per model): its key follows the reconstruction's want.
  if (!state_.model || recon_key() == 0) return 0;
  return mix(state_.model->id, 0x44455654ull);
}

const DeviationTarget* Document::deviation_target() const {
  uint64_t k = target_key();
  if (k == 0 || stages_.target.key != k) return nullptr;
  return stages_.target.value.get();
}

uint64_t Document::cad_key() const {
  uint64_t rk = recon_key();
  if (rk == 0 || stages_.recon.key != rk || !stages_.recon.value) return 0;
  if (!deviation_target()) return 0;
  return draft_ ? mix(rk, 0x44524146ull ^ (draft_->id * 0x9E3779B97F4A7C15ull)) : mix(rk, state_.edits_id + 7);
}

const ReconstructResult* Document::reconstruction() const {
  uint64_t k = recon_key();
  if (k == 0 || stages_.recon.key != k) return nullptr;
  return stages_.recon.value.get();
}

const CadPreview* Document::cad_preview() const {
  uint64_t k = cad_key();
  if (k == 0 || stages_.cad.key != k) return nullptr;
  return stages_.cad.value.get();
}

void Document::refresh_stages() {
  refresh_rounding();
  refresh_heads();
  refresh_profiles();
  refresh_recon();
  refresh_target();
  refresh_cad();
  refresh_interpolation();
}

void Document::refresh_target() {
  uint64_t key = target_key();
  StageResult<DeviationTarget>& st = stages_.target;
  if (key == st.key) return;
  if (key == 0 && state_.model && st.value && st.key == mix(state_.model->id, 0x44455654ull)) return;  // kept
  st = StageResult<DeviationTarget>{};
  st.key = key;
  if (key == 0) return;
  st.pending = true;
  std::shared_ptr<const Model> model = state_.model;
  const DeviationTargetOptions o = opts_.deviation;
  worker_.submit("deviation target", [this, model, o, key](const Progress& pr) -> Worker::Completion {
    pr.report(0.0, "fine SDF");
    std::shared_ptr<const DeviationTarget> t = make_deviation_target(*model, o);
    return [this, key, t] {
      if (stages_.target.key != key) return;
      stages_.target.pending = false;
      stages_.target.value = t;
      ++revision_;
      refresh_stages();  // the CAD preview waits for it
    };
  });
}

uint64_t Document::interpolation_key() const {
  if (!interp_active_ || !profiles() || opts_.assets.extrusion_weights.empty()) return 0;
  uint64_t bits = 0;
  std::memcpy(&bits, &interp_.t, sizeof bits);
  return mix(mix(mix(stages_.profiles.key, uint64_t(interp_.a) + 11), uint64_t(interp_.b) + 13), bits);
}

const Interpolation* Document::interpolation() const {
  uint64_t k = interpolation_key();
  if (k == 0 || stages_.interpolation.key != k) return nullptr;
  return stages_.interpolation.value.get();
}

Status Document::interpolate(const cmd::Interpolate& c) {
  const ProfileStage* ps = profiles();
  if (!ps) return fail(Error(ErrorKind::InvalidValue, "interpolate: no profiles yet"));
  if (opts_.assets.extrusion_weights.empty())
    return fail(Error(ErrorKind::Unsupported, "interpolate: the profile autoencoder is not configured"));
  const int n = int(profile_loop_refs(*ps).size());
  if (c.a < 0 || c.b < 0 || c.a >= n || c.b >= n)
    return fail(Error(ErrorKind::InvalidValue, "interpolate: loops " + std::to_string(c.a) + " and " +
                                                   std::to_string(c.b) + " (there are " + std::to_string(n) + ")"));
  if (!(c.t >= 0.0 && c.t <= 1.0))
    return fail(Error(ErrorKind::InvalidValue, "interpolate: t = " + std::to_string(c.t) + " is not in [0, 1]"));
  interp_ = c;
  interp_active_ = true;
  ++revision_;
  refresh_interpolation();
  return {};
}

void Document::refresh_interpolation() {
  uint64_t key = interpolation_key();
  StageResult<Interpolation>& st = stages_.interpolation;
  if (key == st.key) return;
  st = StageResult<Interpolation>{};
  st.key = key;
  if (key == 0) return;
  st.pending = true;
  std::shared_ptr<const ProfileStage> ps = stages_.profiles.value;
  std::shared_ptr<ReconSlot> rslot = recon_;
  std::shared_ptr<AeSlot> aslot = ae_;
  const ReconstructAssets assets = opts_.assets;
  const ReconstructOptions ro = opts_.reconstruct;
  const cmd::Interpolate c = interp_;
  worker_.submit("interpolating", [this, ps, rslot, aslot, assets, ro, c, key](const Progress& pr) -> Worker::Completion {
    ensure_reconstructor(*rslot, assets, pr);
    ensure_autoencoder(*aslot, assets);
    Expected<std::shared_ptr<const Interpolation>> r = Error(ErrorKind::Generic, "interpolation did not run");
    if (rslot->error) r = *rslot->error;
    else if (aslot->error) r = *aslot->error;
    else r = compute_interpolation(*aslot->ae, *rslot->rec, *ps, c.a, c.b, c.t, ro);
    return [this, key, r = std::move(r)] {
      if (stages_.interpolation.key != key) return;
      stages_.interpolation.pending = false;
      if (r) stages_.interpolation.value = *r;
      else {
        stages_.interpolation.error = r.error();
        error_ = r.error();
      }
      ++revision_;
    };
  });
}

void Document::refresh_recon() {
  uint64_t key = recon_key();
  StageResult<ReconstructResult>& st = stages_.recon;
  if (key == st.key) return;
  if (key == 0 && state_.model && !reconstruction_wanted()) return;  // closing a panel keeps the result
  st = StageResult<ReconstructResult>{};
  st.key = key;
  if (key == 0) return;
  st.pending = true;
  std::shared_ptr<const HeadGallery> gallery = stages_.heads.value;
  std::shared_ptr<ReconSlot> slot = recon_;
  const ReconstructAssets assets = opts_.assets;
  ReconstructOptions ro = opts_.reconstruct;
  ro.orientations = opts_.heads.orientations;
  ro.rank = opts_.heads.rank;
  ro.keep_phi = false;  // the gallery's surfaces come from the head stage
  if (state_.head_recipe >= 0) {
    // An override reconstructs exactly that pair (no fallback to the next-ranked one).
    const RankedHead& p = gallery->ranking.pairs[size_t(chosen_pair())];
    ro.head = p.result.recipe;
    ro.orientation = p.orientation_index;
    ro.max_pairs = 1;
  }
  worker_.submit("reconstructing", [this, gallery, slot, assets, ro, key](const Progress& pr) -> Worker::Completion {
    Expected<ReconstructResult> r = Error(ErrorKind::Generic, "reconstruction did not run");
    ensure_reconstructor(*slot, assets, pr);
    if (slot->error) r = *slot->error;
    else r = slot->rec->run(gallery->canonical.sdf, gallery->canonical.transform, ro, &pr, gallery->fine);
    std::shared_ptr<const ReconstructResult> value;
    std::optional<Error> err;
    if (r) {
      // The other pairs' profile images stay with the head stage: every CAD preview copies this
      // result, and 108 pairs' images made each parameter edit's rebuild copy megabytes.
      for (size_t i = 0; i < r->ranking.pairs.size(); ++i)
        if (int(i) != r->pair) {
          r->ranking.pairs[i].result.phi = Grid3f();
          r->ranking.pairs[i].result.profiles.clear();
        }
      value = std::make_shared<const ReconstructResult>(std::move(*r));
    }
    else err = r.error();
    return [this, key, value, err] {
      if (stages_.recon.key != key) return;
      stages_.recon.pending = false;
      stages_.recon.value = value;
      stages_.recon.error = err;
      if (err) {
        if (err->kind == ErrorKind::Cancelled) message_ = "reconstruction cancelled";
        else error_ = err;
      }
      ++revision_;
      refresh_stages();
    };
  });
}

void Document::refresh_cad() {
  uint64_t key = cad_key();
  StageResult<CadPreview>& st = stages_.cad;
  if (key == st.key) return;
  // While a drag's rebuild is pending the last preview stays on screen (the viewer shows the shape of
  // the previous value rather than nothing): it is kept as `value` of the new, pending key.
  std::shared_ptr<const CadPreview> shown = (draft_ || drag_committed_) && st.value ? st.value : nullptr;
  drag_committed_ = false;
  st = StageResult<CadPreview>{};
  st.key = key;
  cad_latest_->store(key);
  if (key == 0) return;
  st.value = shown;
  st.pending = true;
  std::shared_ptr<const ReconstructResult> base = stages_.recon.value;
  std::shared_ptr<const DeviationTarget> target = stages_.target.value;
  SketchEdits edits = shown_edits();
  const ReconstructOptions ro = opts_.reconstruct;
  const uint64_t draft = draft_ ? draft_->id : 0;
  cad_latest_->store(key);
  std::shared_ptr<std::atomic<uint64_t>> latest = cad_latest_;
  worker_.submit("building CAD", [this, base, target, edits, ro, key, draft, latest](const Progress& pr) -> Worker::Completion {
    // A drag queues a rebuild per frame: one whose key was replaced before it started is skipped.
    if (latest->load() != key) return [] {};
    pr.report(0.0, "CAD");
    auto r = compute_cad_preview(*base, edits, *target, ro);
    return [this, key, draft, base, r = std::move(r)] {
      if (stages_.cad.key != key) {
        // The drag moved on while this value was built. Its preview is still newer than the one on
        // screen, so it is shown while the latest value's rebuild stays pending: a drag faster than
        // the builder shows a preview per finished rebuild instead of nothing new until it stops.
        if (r && draft && draft_ && draft > cad_shown_draft_ && stages_.cad.pending && stages_.recon.value == base) {
          stages_.cad.value = *r;
          cad_shown_draft_ = draft;
          ++revision_;
        }
        return;
      }
      stages_.cad.pending = false;
      if (r) {
        stages_.cad.value = *r;
        cad_shown_draft_ = draft;
      } else {
        stages_.cad.error = r.error();
        error_ = r.error();
      }
      ++revision_;
    };
  });
}

void Document::refresh_heads() {
  uint64_t key = heads_key(state_, opts_);
  StageResult<HeadGallery>& st = stages_.heads;
  if (key == st.key) return;
  st = StageResult<HeadGallery>{};
  st.key = key;
  if (key == 0) return;
  st.pending = true;
  std::shared_ptr<const Model> model = state_.model;
  std::shared_ptr<NetSlot> slot = net_;
  const std::string weights = opts_.extrusion_weights;
  const HeadStageOptions ho = opts_.heads;
  worker_.submit("ranking heads", [this, model, slot, weights, ho, key](const Progress& pr) -> Worker::Completion {
    Expected<std::shared_ptr<const HeadGallery>> r = Error(ErrorKind::Generic, "head ranking did not run");
    if (slot->path != weights) {
      pr.report(0.0, "loading the network");
      slot->path = weights;
      slot->net.reset();
      slot->error.reset();
      auto net = ExtrusionNet::load(weights);
      if (net) slot->net = std::move(*net);
      else slot->error = net.error();
    }
    if (slot->error) r = *slot->error;
    else if (pr.cancelled()) r = Error(ErrorKind::Cancelled, "head ranking cancelled");
    else r = compute_head_gallery(*slot->net, model->sdf, ho, pr, model->canonical ? &*model->canonical : nullptr, model->fine);
    return [this, key, r = std::move(r)] {
      if (stages_.heads.key != key) return;  // stale: another model meanwhile
      stages_.heads.pending = false;
      if (r) {
        stages_.heads.value = *r;
      } else {
        stages_.heads.error = r.error();
        if (r.error().kind == ErrorKind::Cancelled) message_ = "head ranking cancelled";
        else error_ = r.error();
      }
      ++revision_;
      refresh_stages();  // downstream of the ranking
    };
  });
}

void Document::refresh_profiles() {
  int pair = chosen_pair();
  uint64_t key = pair < 0 ? 0 : mix(stages_.heads.key, uint64_t(pair) + 1);
  StageResult<ProfileStage>& st = stages_.profiles;
  if (key == st.key) return;
  st = StageResult<ProfileStage>{};
  st.key = key;
  if (key == 0) return;
  st.pending = true;
  std::shared_ptr<const HeadGallery> gallery = stages_.heads.value;
  worker_.submit("profiles", [this, gallery, pair, key](const Progress& pr) -> Worker::Completion {
    pr.report(0.0, "loops");
    auto r = compute_profile_stage(gallery->ranking.pairs[size_t(pair)]);
    return [this, key, r = std::move(r)] {
      if (stages_.profiles.key != key) return;
      stages_.profiles.pending = false;
      if (r) stages_.profiles.value = *r;
      else stages_.profiles.error = r.error();
      ++revision_;
    };
  });
}

void Document::refresh_rounding() {
  uint64_t key = rounding_key(state_);
  StageResult<RoundedSurface>& st = stages_.rounding;
  if (key == st.key) return;
  st = StageResult<RoundedSurface>{};
  st.key = key;
  if (key == 0) return;
  st.pending = true;
  std::shared_ptr<const Model> model = state_.model;
  double r = state_.rounding_radius;
  char label[64];
  std::snprintf(label, sizeof label, "rounding r = %.2f", r);
  worker_.submit(label, [this, model, r, key](const Progress& pr) -> Worker::Completion {
    pr.report(0.0, "rounding");
    Grid3f rounded = round_sdf(model->sdf, r);
    if (pr.cancelled()) {
      return [this, key] {
        if (stages_.rounding.key != key) return;
        stages_.rounding.pending = false;
        stages_.rounding.error = Error(ErrorKind::Cancelled, "rounding preview cancelled");
        message_ = "rounding preview cancelled";
        ++revision_;
      };
    }
    pr.report(0.8, "surface");
    auto mesh = marching_cubes(rounded);
    std::shared_ptr<RoundedSurface> out;
    std::optional<Error> err;
    if (mesh) {
      out = std::make_shared<RoundedSurface>();
      out->radius = r;
      out->surface = std::move(*mesh);
    } else {
      err = mesh.error().context("rounding preview");
    }
    return [this, key, out, err] {
      if (stages_.rounding.key != key) return;  // stale: the radius or model changed meanwhile
      stages_.rounding.pending = false;
      stages_.rounding.value = out;
      stages_.rounding.error = err;
      if (err) error_ = err;
      ++revision_;
    };
  });
}

Status Document::open(const std::string& path) {
  if (path.empty()) return fail(Error(ErrorKind::InvalidValue, "open: no file name given"));
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    message_ = "could not open " + file_name(path);
    return fail(Error(ErrorKind::Io, path + ": no such file"));
  }
  if (std::filesystem::is_directory(path, ec)) {
    message_ = "could not open " + file_name(path);
    return fail(Error(ErrorKind::Io, path + ": is a directory, not a model file"));
  }
  uint64_t id = next_model_id_++;
  opening_ = true;
  const DocumentOptions opts = opts_;
  const int fine = state_.fine_resolution;
  worker_.submit("opening " + file_name(path), [this, path, id, opts, fine](const Progress& pr) -> Worker::Completion {
    InputOptions io;
    io.align = opts.align;
    io.fine_resolution = fine;
    auto loaded = load_model(path, id, pr, io);
    return [this, path, loaded = std::move(loaded)]() mutable {
      opening_ = false;
      if (!loaded) {
        if (loaded.error().kind == ErrorKind::Cancelled) {
          message_ = "opening " + file_name(path) + " cancelled";
          ++revision_;
        } else {
          message_ = "could not open " + file_name(path);
          (void)fail(loaded.error());
        }
        return;
      }
      push_undo();
      EditState s = state_;
      s.model = std::move(*loaded);
      s.rounding_radius = 0.0;
      s.head_recipe = s.head_orientation = -1;
      s.sketch_edits = {};
      s.edits_id = 0;
      interp_active_ = false;  // loop indices belong to the previous model
      error_.reset();
      message_ = "opened " + file_name(path);
      for (const auto& w : s.model->warnings) message_ += "; " + w;
      add_recent(path);
      set_state(std::move(s));
    };
  });
  message_ = "opening " + file_name(path);
  ++revision_;
  return {};
}

void Document::reload_model(const std::string& task, const std::string& cancelled,
                            std::function<Expected<std::shared_ptr<const Model>>(const Progress&)> load,
                            std::function<std::string(EditState&)> apply) {
  opening_ = true;
  worker_.submit(task, [this, cancelled, load = std::move(load), apply = std::move(apply)](const Progress& pr) -> Worker::Completion {
    auto loaded = load(pr);
    return [this, cancelled, apply, loaded = std::move(loaded)]() mutable {
      opening_ = false;
      if (!loaded) {
        if (loaded.error().kind == ErrorKind::Cancelled) {
          message_ = cancelled;
          ++revision_;
        } else {
          (void)fail(loaded.error());
        }
        return;
      }
      push_undo();
      EditState s = state_;
      s.model = std::move(*loaded);
      s.sketch_edits = {};  // the loops belong to the previous reconstruction
      s.edits_id = 0;
      interp_active_ = false;
      error_.reset();
      message_ = apply(s);
      set_state(std::move(s));
    };
  });
}

Status Document::set_frame(AlignMode mode, const Mat3d& rotation, const std::string& what) {
  if (!state_.model) return fail(Error(ErrorKind::InvalidValue, "frame: no model is open"));
  std::shared_ptr<const Model> model = state_.model;
  if (!model->source)
    return fail(Error(ErrorKind::InvalidValue, "frame: " + file_name(model->path) +
                                                   " is a voxel grid, which keeps its file's frame (prismcad reconstruct --align turns grids)"));
  uint64_t id = next_model_id_++;
  InputOptions io;
  io.align = mode;
  io.rotation = rotation;
  io.fine_resolution = state_.fine_resolution;
  reload_model(
      "aligning " + file_name(model->path), "frame change cancelled",
      [model, io, id](const Progress& pr) { return realign_model(*model, io, id, pr); },
      [what](EditState& s) {
        s.head_recipe = s.head_orientation = -1;  // the pairs and sketches belong to the old frame
        char buf[96];
        std::snprintf(buf, sizeof buf, ": %.2f deg from the input's pose", s.model->alignment.rotated ? s.model->alignment.angle_degrees : 0.0);
        return "frame " + what + buf;
      });
  message_ = "aligning: " + what;
  ++revision_;
  return {};
}

namespace {

/// The rotation the open model's grid is in (input -> aligned), the identity when not turned.
Mat3d current_rotation(const Model& m) { return m.alignment.rotated ? m.alignment.rotation : Mat3d::identity(); }

}  // namespace

Status Document::turn_frame(const cmd::TurnFrame& c) {
  if (c.axis < 0 || c.axis > 2)
    return fail(Error(ErrorKind::InvalidValue, "turn frame: axis " + std::to_string(c.axis) + " is not 0 (x), 1 (y) or 2 (z)"));
  if (!state_.model) return fail(Error(ErrorKind::InvalidValue, "frame: no model is open"));
  const int q = ((c.quarters % 4) + 4) % 4;
  if (q == 0) return {};
  Vec3d axis{0, 0, 0};
  (c.axis == 0 ? axis.x : c.axis == 1 ? axis.y : axis.z) = 1;
  // A quarter turn about an aligned axis, rounded to its exact 0 / ±1 entries (no drift over turns).
  Mat3d turn = Mat3d::rotation(axis, q * 1.5707963267948966);
  for (double& v : turn.m) v = std::round(v);
  const char* names[] = {"x", "y", "z"};
  return set_frame(AlignMode::Given, turn * current_rotation(*state_.model),
                   "turned " + std::to_string(90 * q) + " deg about " + names[c.axis]);
}

Status Document::snap_frame(const cmd::SnapFrame& c) {
  const Vec3d n{c.normal[0], c.normal[1], c.normal[2]};
  if (!(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z)) || !(norm(n) > 1e-12))
    return fail(Error(ErrorKind::InvalidValue, "snap frame: the face normal is zero or not finite"));
  if (!state_.model) return fail(Error(ErrorKind::InvalidValue, "frame: no model is open"));
  const Vec3d u = normalized(n), z{0, 0, 1};
  // The smallest turn taking u to +z (about u x z); u = -z turns half way round x.
  Mat3d snap;
  const Vec3d axis = cross(u, z);
  const double angle = std::atan2(norm(axis), dot(u, z));
  if (norm(axis) > 1e-12)
    snap = Mat3d::rotation(axis, angle);
  else if (dot(u, z) < 0)
    snap = Mat3d::from_rows({1, 0, 0}, {0, -1, 0}, {0, 0, -1});
  char buf[64];
  std::snprintf(buf, sizeof buf, "snapped to a face (%.2f deg)", angle * 180.0 / 3.14159265358979323846);
  return set_frame(AlignMode::Given, snap * current_rotation(*state_.model), buf);
}

Status Document::set_fine(int cells) {
  if (cells < 0 || cells % 64 != 0 || cells > 1024)
    return fail(Error(ErrorKind::InvalidValue, "fine resolution " + std::to_string(cells) +
                                                   ": expected 0 (off) or a multiple of 64 in [64, 1024]"));
  if (cells == state_.fine_resolution) return {};
  if (!state_.model) {  // later opens use it
    push_undo();
    EditState s = state_;
    s.fine_resolution = cells;
    message_ = cells ? "fine input " + std::to_string(cells) + "³" : std::string("fine input off");
    set_state(std::move(s));
    return {};
  }
  std::shared_ptr<const Model> model = state_.model;
  uint64_t id = next_model_id_++;
  reload_model(
      "fine input " + std::to_string(cells) + "³", "fine resolution change cancelled",
      [model, cells, id](const Progress& pr) { return refine_model(*model, cells, id, pr); },
      [cells](EditState& s) {
        s.fine_resolution = cells;
        return cells ? "fine input " + std::to_string(cells) + "³: " + s.model->surface_label : std::string("fine input off: the 64³ grid only");
      });
  message_ = "fine input " + std::to_string(cells) + "³ ...";
  ++revision_;
  return {};
}

Status Document::set_rounding(double r) {
  if (!std::isfinite(r) || r < 0 || r > opts_.max_rounding_radius) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "rounding preview radius %g is out of range [0, %g] voxels", r,
                  opts_.max_rounding_radius);
    return fail(Error(ErrorKind::InvalidValue, buf));
  }
  if (!state_.model) return fail(Error(ErrorKind::InvalidValue, "rounding preview: no model is open"));
  if (r == state_.rounding_radius) return {};
  push_undo();
  EditState s = state_;
  s.rounding_radius = r;
  set_state(std::move(s));
  return {};
}

Status Document::select_head(const cmd::SelectHead& h) {
  if (!state_.model) return fail(Error(ErrorKind::InvalidValue, "select head: no model is open"));
  if (opts_.extrusion_weights.empty())
    return fail(Error(ErrorKind::Unsupported, "select head: no extrusion network weights are configured"));
  EditState s = state_;
  if (h.recipe < 0) {
    s.head_recipe = s.head_orientation = -1;
  } else {
    if (h.recipe >= recipe_count())
      return fail(Error(ErrorKind::InvalidValue, "select head: recipe index " + std::to_string(h.recipe) +
                                                     " is out of range [0, " + std::to_string(recipe_count() - 1) + "]"));
    bool in_set = false;
    for (const Orientation& o : orientation_set(opts_.heads.orientations))
      in_set = in_set || orientation_index(o) == h.orientation;
    if (!in_set)
      return fail(Error(ErrorKind::InvalidValue,
                        "select head: orientation " + std::to_string(h.orientation) + " is not among the " +
                            std::to_string(int(opts_.heads.orientations)) + " orientations ranked"));
    s.head_recipe = h.recipe;
    s.head_orientation = h.orientation;
  }
  if (s.head_recipe == state_.head_recipe && s.head_orientation == state_.head_orientation) return {};
  s.sketch_edits = {};  // edits belong to the previous pair's reconstruction
  s.edits_id = 0;
  push_undo();
  if (s.head_recipe >= 0)
    message_ = std::string("head ") + recipe_at(s.head_recipe).id + ", orientation " + std::to_string(s.head_orientation);
  else
    message_ = "best-ranked head";
  set_state(std::move(s));
  return {};
}

Status Document::swap_sketch(const cmd::SwapSketch& c) {
  const ReconstructResult* r = reconstruction();
  if (!r) return fail(Error(ErrorKind::InvalidValue, "swap sketch: no reconstruction yet"));
  if (c.loop < 0 || c.loop >= int(r->loops.size()))
    return fail(Error(ErrorKind::InvalidValue, "swap sketch: loop " + std::to_string(c.loop) + " does not exist (" +
                                                   std::to_string(r->loops.size()) + " loops)"));
  const LoopResult& l = r->loops[size_t(c.loop)];
  if (c.candidate < 0 || c.candidate >= int(l.candidates.size()))
    return fail(Error(ErrorKind::InvalidValue, "swap sketch: loop " + std::to_string(c.loop) + " has no candidate " +
                                                   std::to_string(c.candidate) + " (" +
                                                   std::to_string(l.candidates.size()) + " candidates)"));
  if (edited_choice(*r, state_.sketch_edits, c.loop) == c.candidate && !state_.sketch_edits.sketch.count(c.loop))
    return {};
  EditState s = state_;
  s.sketch_edits.candidate[c.loop] = c.candidate;
  s.sketch_edits.sketch.erase(c.loop);
  s.edits_id = next_edits_id_++;
  push_undo();
  message_ = "loop " + std::to_string(c.loop) + ": " + l.candidates[size_t(c.candidate)].template_name;
  set_state(std::move(s));
  return {};
}

Status Document::set_parameter(const cmd::SetParameter& c) {
  const ReconstructResult* r = reconstruction();
  if (!r) return fail(Error(ErrorKind::InvalidValue, "set parameter: no reconstruction yet"));
  // After a drag, from the sketch its last preview showed (the same solution branch).
  auto sk = edit_sketch_parameter(*r, shown_edits(), c.loop, c.name, c.value);
  if (!sk) {
    message_ = "rejected " + c.name + " = " + std::to_string(c.value);
    if (draft_) {  // the drag ends: back to the last committed state
      draft_.reset();
      refresh_cad();
    }
    return fail(sk.error());
  }
  EditState s = state_;
  s.sketch_edits.sketch[c.loop] = std::move(*sk);
  s.edits_id = next_edits_id_++;
  push_undo();
  drag_committed_ = draft_.has_value();
  char buf[160];
  std::snprintf(buf, sizeof buf, "loop %d: %s = %g", c.loop, c.name.c_str(), c.value);
  message_ = buf;
  set_state(std::move(s));
  return {};
}

Status Document::preview_parameter(const cmd::PreviewParameter& c) {
  const ReconstructResult* r = reconstruction();
  if (!r) return fail(Error(ErrorKind::InvalidValue, "preview parameter: no reconstruction yet"));
  // Warm start from what the drag shows, so consecutive values stay on one branch of the solution.
  auto sk = edit_sketch_parameter(*r, shown_edits(), c.loop, c.name, c.value);
  if (!sk) {
    // A drag passes values the solver rejects: the last good preview stays, the release reports it.
    message_ = "rejected " + c.name + " = " + std::to_string(c.value) + ": " + sk.error().message;
    ++revision_;
    return sk.error();
  }
  Draft d;
  d.edits = state_.sketch_edits;
  d.edits.sketch[c.loop] = std::move(*sk);
  d.id = next_edits_id_++;
  draft_ = std::move(d);
  char buf[160];
  std::snprintf(buf, sizeof buf, "loop %d: %s = %g (preview)", c.loop, c.name.c_str(), c.value);
  message_ = buf;
  ++revision_;
  refresh_cad();
  return {};
}

Status Document::export_interpolation(const cmd::ExportInterpolation& c) {
  const ProfileStage* ps = profiles();
  if (!interp_active_ || !ps)
    return fail(Error(ErrorKind::InvalidValue, "export interpolation: no interpolation yet (interpolate two loops first)"));
  if (opts_.assets.extrusion_weights.empty())
    return fail(Error(ErrorKind::Unsupported, "export interpolation: the profile autoencoder is not configured"));
  if (c.dir.empty()) return fail(Error(ErrorKind::InvalidValue, "export interpolation: no directory given"));
  if (c.frames < 2 || c.frames > 1000)
    return fail(Error(ErrorKind::InvalidValue, "export interpolation: " + std::to_string(c.frames) +
                                                   " frames (between 2 and 1000)"));
  std::error_code ec;
  if (std::filesystem::exists(c.dir, ec) && !std::filesystem::is_directory(c.dir, ec))
    return fail(Error(ErrorKind::Io, c.dir + ": exists and is not a directory"));
  std::shared_ptr<const ProfileStage> keep = stages_.profiles.value;
  std::shared_ptr<ReconSlot> rslot = recon_;
  std::shared_ptr<AeSlot> aslot = ae_;
  const ReconstructAssets assets = opts_.assets;
  const ReconstructOptions ro = opts_.reconstruct;
  const cmd::Interpolate req = interp_;
  const cmd::ExportInterpolation ex = c;
  worker_.submit("exporting interpolation", [this, keep, rslot, aslot, assets, ro, req, ex](const Progress& pr) -> Worker::Completion {
    ensure_reconstructor(*rslot, assets, pr);
    ensure_autoencoder(*aslot, assets);
    Status st;
    if (rslot->error) st = *rslot->error;
    else if (aslot->error) st = *aslot->error;
    else st = export_interpolation_frames(*aslot->ae, *rslot->rec, *keep, req.a, req.b, ex.frames, ex.dir, ro, &pr);
    return [this, st, ex] {
      if (st) message_ = "wrote " + std::to_string(ex.frames) + " interpolation frames to " + ex.dir;
      else if (st.error().kind == ErrorKind::Cancelled) message_ = "interpolation export cancelled";
      else (void)fail(st.error());
      ++revision_;
    };
  });
  message_ = "exporting " + std::to_string(c.frames) + " interpolation frames";
  ++revision_;
  return {};
}

Status Document::export_result(const cmd::Export& c) {
  const CadPreview* cad = cad_preview();
  if (!cad) return fail(Error(ErrorKind::InvalidValue, "export: no CAD result yet"));
  if (c.path.empty()) return fail(Error(ErrorKind::InvalidValue, "export: no file name given"));
  const bool needs_solid = c.format == ExportFormat::Step || c.format == ExportFormat::Stl;
  if (needs_solid && (!cad->result.valid || cad->result.solid.empty()))
    return fail(Error(ErrorKind::Geometry, std::string("export ") + export_format_name(c.format) +
                                               ": the CAD result is not a valid solid"));
  if (cad->result.model.extrusions.empty())
    return fail(Error(ErrorKind::InvalidValue, "export: the reconstruction made no model"));
  std::shared_ptr<const CadPreview> keep = stages_.cad.value;
  const std::string path = c.path;
  const ExportFormat fmt = c.format;
  const InputAlignment alignment = state_.model ? state_.model->alignment : InputAlignment{};
  worker_.submit("exporting " + file_name(path), [this, keep, path, fmt, alignment](const Progress&) -> Worker::Completion {
    Status st;
    // An aligned model is shown in its frame; the files lie where the input did (its pose).
    ParametricModel model = keep->result.model;
    const CadSolid* solid = &keep->result.solid;
    CadSolid turned;
    if (alignment.rotated) {
      model.transform = alignment.aligned_to_input().compose(model.transform);
      if (fmt == ExportFormat::Step || fmt == ExportFormat::Stl) {
        auto b = build_solid(model);
        if (!b) st = b.error().context("export: turning the solid back into the input's pose");
        else if (!b->validity().valid) st = Error(ErrorKind::Geometry, "export: the solid turned back into the input's pose is not valid");
        else turned = std::move(*b);
        solid = &turned;
      }
    }
    if (st) switch (fmt) {
      case ExportFormat::Step: st = write_step(*solid, path); break;
      case ExportFormat::Stl: st = write_stl(*solid, path); break;
      case ExportFormat::ModelJson: st = write_model_file(path, model); break;
      case ExportFormat::FreeCad: {
        FreeCadExportOptions fo;
        if (keep->result.valid && !keep->result.solid.empty()) fo.solids = keep->result.solid.validity().solids;
        st = write_freecad_script(path, model, fo);
        break;
      }
    }
    return [this, st, path] {
      if (st) message_ = "wrote " + path;
      else (void)fail(st.error());
      ++revision_;
    };
  });
  return {};
}

Status Document::apply(const Command& c) {
  struct Visitor {
    Document& d;
    Status operator()(const cmd::Open& o) { return d.open(o.path); }
    Status operator()(const cmd::Frames& f) {
      if (f.count < 0) return d.fail(Error(ErrorKind::InvalidValue, "frames: count must be >= 0"));
      return {};
    }
    Status operator()(const cmd::SetRoundingPreview& r) { return d.set_rounding(r.radius); }
    Status operator()(const cmd::Panel& p) {
      d.panels_[p.id] = p.open;
      ++d.revision_;
      d.refresh_stages();  // a panel that shows the reconstruction asks for it
      return {};
    }
    Status operator()(const cmd::View& v) {
      d.view_.preset = v.preset;
      ++d.view_.serial;
      ++d.revision_;
      return {};
    }
    Status operator()(const cmd::SetWireframe& w) {
      if (w.on == d.state_.wireframe) return {};
      d.push_undo();
      EditState s = d.state_;
      s.wireframe = w.on;
      d.set_state(std::move(s));
      return {};
    }
    Status operator()(const cmd::SetTransparency& t) {
      if (t.on == d.state_.transparent) return {};
      d.push_undo();
      EditState s = d.state_;
      s.transparent = t.on;
      d.set_state(std::move(s));
      return {};
    }
    Status operator()(const cmd::Undo&) {
      if (d.undo_.empty()) return d.fail(Error(ErrorKind::InvalidValue, "nothing to undo"));
      d.redo_.push_back(d.state_);
      EditState s = std::move(d.undo_.back());
      d.undo_.pop_back();
      d.set_state(std::move(s));
      return {};
    }
    Status operator()(const cmd::Redo&) {
      if (d.redo_.empty()) return d.fail(Error(ErrorKind::InvalidValue, "nothing to redo"));
      d.undo_.push_back(d.state_);
      EditState s = std::move(d.redo_.back());
      d.redo_.pop_back();
      d.set_state(std::move(s));
      return {};
    }
    Status operator()(const cmd::Cancel&) {
      d.worker_.cancel_all();
      return {};
    }
    Status operator()(const cmd::SelectHead& h) { return d.select_head(h); }
    Status operator()(const cmd::SwapSketch& w) { return d.swap_sketch(w); }
    Status operator()(const cmd::SetCadOverlay& o) {
      if (o.mode == d.state_.cad_overlay) return {};
      d.push_undo();
      EditState s = d.state_;
      s.cad_overlay = o.mode;
      d.set_state(std::move(s));
      return {};
    }
    Status operator()(const cmd::Export& e) { return d.export_result(e); }
    Status operator()(const cmd::Interpolate& i) { return d.interpolate(i); }
    Status operator()(const cmd::SetParameter& p) { return d.set_parameter(p); }
    Status operator()(const cmd::PreviewParameter& p) { return d.preview_parameter(p); }
    Status operator()(const cmd::ExportInterpolation& e) { return d.export_interpolation(e); }
    Status operator()(const cmd::TurnFrame& t) { return d.turn_frame(t); }
    Status operator()(const cmd::SnapFrame& f) { return d.snap_frame(f); }
    Status operator()(const cmd::SetFrame& f) {
      Mat3d r;
      auto mode = parse_align(f.align, &r);
      if (!mode) return d.fail(mode.error().context("set frame"));
      return d.set_frame(*mode, r, std::string("set to ") + align_mode_name(*mode));
    }
    Status operator()(const cmd::SetFineResolution& f) { return d.set_fine(f.cells); }
    Status operator()(const cmd::SetNetworkGrid& g) {
      if (g.on == d.state_.network_grid) return {};
      d.push_undo();
      EditState s = d.state_;
      s.network_grid = g.on;
      d.set_state(std::move(s));
      return {};
    }
    Status operator()(const cmd::DismissError&) {
      d.error_.reset();
      ++d.revision_;
      return {};
    }
  };
  return std::visit(Visitor{*this}, c);
}

bool Document::poll() {
  auto done = worker_.take_completions();
  for (auto& c : done) c();
  return !done.empty();
}

void Document::wait_idle() {
  do {
    worker_.wait_idle();
    poll();
  } while (worker_.busy());
}

}  // namespace prismcad
