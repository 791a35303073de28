#pragma once
// Worker: one background thread that runs long work (opening a big STEP, voxelizing, rounding, later
// the network and fitting) off the UI thread. A job runs on the worker and returns a completion that
// the owner applies on its own thread when it polls, so the owner's state is only touched by the owner.
// The running job's Progress can be read and cancelled from any thread. Jobs run in submission order.

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/common/progress.h"

namespace prismcad {

class Worker {
 public:
  using Completion = std::function<void()>;
  using Job = std::function<Completion(const Progress&)>;

  Worker();
  /// Cancels the running job, drops the queued ones and joins the thread.
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  /// Queues `job` labelled `name` (shown in the status bar).
  void submit(std::string name, Job job);
  /// Completions of the jobs that finished since the last call, in order (owner's thread).
  std::vector<Completion> take_completions();
  /// Cancels the running job and every queued one (their completions still arrive, reporting
  /// cancellation as the jobs decide).
  void cancel_all();
  /// True while a job is queued or running, or a completion is waiting to be taken.
  bool busy() const;
  /// Blocks until no job is queued or running (completions may be waiting).
  void wait_idle() const;

  struct Status {
    bool running = false;
    std::string name;
    double fraction = 0.0;
    size_t queued = 0;
  };
  Status status() const;

 private:
  void loop();
  struct Entry {
    std::string name;
    Job job;
    Progress progress;
  };
  mutable std::mutex mu_;
  mutable std::condition_variable cv_, idle_cv_;
  std::deque<Entry> queue_;
  std::vector<Completion> done_;
  bool running_ = false, stop_ = false;
  std::string running_name_;
  Progress running_progress_;
  std::thread thread_;
};

}  // namespace prismcad
