#include "core/document/document.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/mesh/marching_cubes.h"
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
  return mix(s.model->id, 0x4845414453ull + uint64_t(o.heads.orientations));
}

}  // namespace

/// The extrusion network, loaded on first use on the worker thread and kept for later models.
struct Document::NetSlot {
  std::string path;
  std::optional<ExtrusionNet> net;
  std::optional<Error> error;
};

Document::Document(DocumentOptions opts) : opts_(opts), net_(std::make_shared<NetSlot>()) {
  panels_[PanelId::Viewer] = true;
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

void Document::refresh_stages() {
  refresh_rounding();
  refresh_heads();
  refresh_profiles();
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
    else r = compute_head_gallery(*slot->net, model->sdf, ho, pr);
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
  worker_.submit("opening " + file_name(path), [this, path, id](const Progress& pr) -> Worker::Completion {
    auto loaded = load_model(path, id, pr);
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
  push_undo();
  if (s.head_recipe >= 0)
    message_ = std::string("head ") + recipe_at(s.head_recipe).id + ", orientation " + std::to_string(s.head_orientation);
  else
    message_ = "best-ranked head";
  set_state(std::move(s));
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
