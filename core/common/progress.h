#pragma once
// Progress: reports how far long work has come and lets the caller cancel it. Nested: a stage hands a
// child covering a sub-range of its own [0, 1] to each sub-step. Thread-safe to read and cancel from
// another thread (the UI thread); the work polls cancelled() and returns ErrorKind::Cancelled.

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace prismcad {

class Progress {
 public:
  using Callback = std::function<void(double fraction, const std::string& stage)>;

  Progress() : state_(std::make_shared<State>()) {}
  explicit Progress(Callback cb) : state_(std::make_shared<State>()) { state_->callback = std::move(cb); }

  /// A child that maps its own [0, 1] onto [lo, hi] of this one; shares the cancel flag.
  Progress child(double lo, double hi) const {
    Progress c = *this;
    c.lo_ = lo_ + (hi_ - lo_) * lo;
    c.hi_ = lo_ + (hi_ - lo_) * hi;
    return c;
  }

  /// Reports `fraction` in [0, 1] of this (sub)range, with a stage name.
  void report(double fraction, const std::string& stage = {}) const {
    double f = lo_ + (hi_ - lo_) * (fraction < 0 ? 0 : fraction > 1 ? 1 : fraction);
    state_->fraction.store(f);
    if (state_->callback) state_->callback(f, stage);
  }

  void cancel() const { state_->cancelled.store(true); }
  bool cancelled() const { return state_->cancelled.load(); }
  double fraction() const { return state_->fraction.load(); }

 private:
  struct State {
    std::atomic<bool> cancelled{false};
    std::atomic<double> fraction{0.0};
    Callback callback;
  };
  std::shared_ptr<State> state_;
  double lo_ = 0.0, hi_ = 1.0;
};

}  // namespace prismcad
