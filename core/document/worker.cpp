#include "core/document/worker.h"

namespace prismcad {

Worker::Worker() : thread_([this] { loop(); }) {}

Worker::~Worker() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
    running_progress_.cancel();
    for (auto& e : queue_) e.progress.cancel();
    queue_.clear();
  }
  cv_.notify_all();
  thread_.join();
}

void Worker::submit(std::string name, Job job) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    queue_.push_back(Entry{std::move(name), std::move(job), Progress()});
  }
  cv_.notify_all();
}

std::vector<Worker::Completion> Worker::take_completions() {
  std::lock_guard<std::mutex> lk(mu_);
  std::vector<Completion> out;
  out.swap(done_);
  return out;
}

void Worker::cancel_all() {
  std::lock_guard<std::mutex> lk(mu_);
  running_progress_.cancel();
  for (auto& e : queue_) e.progress.cancel();
}

bool Worker::busy() const {
  std::lock_guard<std::mutex> lk(mu_);
  return running_ || !queue_.empty() || !done_.empty();
}

void Worker::wait_idle() const {
  std::unique_lock<std::mutex> lk(mu_);
  idle_cv_.wait(lk, [this] { return !running_ && queue_.empty(); });
}

Worker::Status Worker::status() const {
  std::lock_guard<std::mutex> lk(mu_);
  Status s;
  s.running = running_;
  s.name = running_name_;
  s.fraction = running_ ? running_progress_.fraction() : 0.0;
  s.queued = queue_.size();
  return s;
}

void Worker::loop() {
  for (;;) {
    Entry e;
    {
      std::unique_lock<std::mutex> lk(mu_);
      cv_.wait(lk, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      e = std::move(queue_.front());
      queue_.pop_front();
      running_ = true;
      running_name_ = e.name;
      running_progress_ = e.progress;
    }
    Completion c = e.job(e.progress);
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (c) done_.push_back(std::move(c));
      running_ = false;
      running_name_.clear();
    }
    idle_cv_.notify_all();
  }
}

}  // namespace prismcad
