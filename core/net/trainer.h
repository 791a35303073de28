#pragma once
// Training of the extrusion network: Adam (paper A.9: learning rate 2e-4) on L = BCE(φ, T̂) +
// L_profile + L_start + L_end with logits, where each sample trains only its ground-truth head (paper
// section 3.2). Checkpoints hold options, weights (float32), optimiser state, step, torch's CPU RNG
// state and the sample source's position, so a resumed run continues exactly (same next loss).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/net/extrusion_net.h"
#include "core/net/sample.h"

namespace prismcad {

struct TrainerOptions {
  double learning_rate = 2e-4;  ///< paper A.9
  uint64_t seed = 1;            ///< weight initialisation and torch RNG
  DeviceOptions device;         ///< cpu (default) or cuda; torch threads
  /// create(): start from these weights (a weights file or a checkpoint's model) instead of a fresh
  /// initialisation; the network options then come from the file. Adam starts afresh.
  std::string init_weights;
};

/// Learning rate at optimiser step `step` (0-based: the step about to be taken): `base` until
/// `decay_start`, then a cosine from `base` down to `final_rate` at `total_steps`, and `final_rate` after.
/// decay_start <= 0 or >= total_steps: constant `base`.
double scheduled_learning_rate(int64_t step, double base, double final_rate, int64_t decay_start, int64_t total_steps);

/// Loss terms, each a mean over the batch (see the paper's equations).
struct LossBreakdown {
  double total = 0, vox = 0, profile = 0, start = 0, end = 0;
  int samples = 0;
};

class ExtrusionTrainer {
 public:
  struct Impl;
  static Expected<ExtrusionTrainer> create(const ExtrusionNetOptions& net, const TrainerOptions& opt);
  /// Restores a checkpoint; `source_state` receives the sample source position saved with it.
  static Expected<ExtrusionTrainer> resume(const std::string& checkpoint, const TrainerOptions& opt,
                                           std::string* source_state);

  /// One optimiser step on `batch`; returns the loss before the step.
  Expected<LossBreakdown> train_step(const std::vector<Sample>& batch);
  /// Loss without gradients (validation).
  Expected<LossBreakdown> evaluate(const std::vector<Sample>& batch) const;

  Status save_checkpoint(const std::string& path, const std::string& source_state) const;
  int64_t step() const;
  /// Sets Adam's learning rate for the following steps (a resumed run otherwise keeps the checkpoint's).
  void set_learning_rate(double lr);
  /// The network being trained (shares its weights).
  ExtrusionNet net() const;

  explicit ExtrusionTrainer(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace prismcad
