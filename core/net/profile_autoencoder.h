#pragma once
// The 2D profile autoencoder (paper section 4.4, appendix A.5-A.6): a CNN encoder maps a 128² signed
// distance image of one profile loop to a 64-long embedding, a deconvolution decoder maps it back to
// 128² logits of "outside". Trained with BCE against the loop's binary mask (1 outside, 0 inside).
// Retrieval (core/infer) embeds template variations and decoded profile loops with encode().
// The 2 x 2 x 64 output of the encoder's last Conv2d is flattened (256) and a Linear maps it to 64.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/net/net_options.h"
#include "core/net/sample.h"
#include "core/net/trainer.h"
#include "core/voxel/grid.h"

namespace prismcad {

class ProfileAutoencoder {
 public:
  struct Impl;
  static Expected<ProfileAutoencoder> create(const ProfileAutoencoderOptions& opt, uint64_t seed, const DeviceOptions& dev = {});
  static Expected<ProfileAutoencoder> load(const std::string& path, const DeviceOptions& dev = {});
  Status save(const std::string& path, bool fp16 = true) const;
  const ProfileAutoencoderOptions& options() const;
  int64_t parameter_count() const;

  /// Embeddings of 128² SDF images (pixel units, negative inside), one vector of `embedding` floats each.
  Expected<std::vector<std::vector<float>>> encode(const std::vector<Grid2f>& sdf_images) const;
  /// 128² logits from embeddings.
  Expected<std::vector<Grid2f>> decode(const std::vector<std::vector<float>>& embeddings) const;

  Impl& impl() const { return *impl_; }
  const std::shared_ptr<Impl>& shared_impl() const { return impl_; }
  explicit ProfileAutoencoder(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

 private:
  std::shared_ptr<Impl> impl_;
};

/// Adam on BCE(decode(encode(sdf)), mask); checkpoints as ExtrusionTrainer's.
class ProfileTrainer {
 public:
  struct Impl;
  static Expected<ProfileTrainer> create(const ProfileAutoencoderOptions& ae, const TrainerOptions& opt);
  static Expected<ProfileTrainer> resume(const std::string& checkpoint, const TrainerOptions& opt, std::string* source_state);
  Expected<LossBreakdown> train_step(const std::vector<ProfileSample>& batch);  ///< total = profile BCE
  Expected<LossBreakdown> evaluate(const std::vector<ProfileSample>& batch) const;
  Status save_checkpoint(const std::string& path, const std::string& source_state) const;
  int64_t step() const;
  void set_learning_rate(double lr);  ///< as ExtrusionTrainer::set_learning_rate
  ProfileAutoencoder autoencoder() const;
  explicit ProfileTrainer(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace prismcad
