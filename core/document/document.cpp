#include "core/document/document.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/mesh/marching_cubes.h"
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

}  // namespace

Document::Document(DocumentOptions opts) : opts_(opts) { panels_[PanelId::Viewer] = true; }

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

void Document::refresh_stages() {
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
