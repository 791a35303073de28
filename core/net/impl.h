#pragma once
// INTERNAL to core/net (torch): the state behind the torch-free handles.
#include "core/net/extrusion_net.h"
#include "core/net/modules.h"
#include "core/net/profile_autoencoder.h"

namespace prismcad {

struct ExtrusionNet::Impl {
  ExtrusionNetOptions opt;
  net::ExtrusionModel model{nullptr};
  torch::Device device{torch::kCPU};
};

struct ProfileAutoencoder::Impl {
  ProfileAutoencoderOptions opt;
  net::ProfileAE model{nullptr};
  torch::Device device{torch::kCPU};
};

namespace net {
/// Archive keys shared by weight files and checkpoints.
inline const char* kExtrusionFormat = "prismcad-extrusion-net";
inline const char* kProfileFormat = "prismcad-profile-autoencoder";

/// Loads an archive from a file; error names the file.
Expected<std::shared_ptr<torch::serialize::InputArchive>> open_archive(const std::string& path);
/// Writes an archive atomically.
Status save_archive(torch::serialize::OutputArchive& a, const std::string& path);
/// Reads a string entry, or "" when absent.
std::string read_string(torch::serialize::InputArchive& a, const std::string& key);

/// The training state of a checkpoint beside the model: Adam's state, the step, torch's CPU RNG and the
/// sample source's position (SampleSource::state()), so a resumed run continues exactly.
void write_training_state(torch::serialize::OutputArchive& a, torch::optim::Adam& adam, int64_t step,
                          const std::string& source_state);
/// Reads it back into `adam`; error names the file and the missing entry.
Status read_training_state(torch::serialize::InputArchive& a, const std::string& path, torch::optim::Adam& adam,
                           int64_t* step, std::string* source_state);
/// Sets the learning rate of every parameter group of `adam`.
void set_learning_rate(torch::optim::Adam& adam, double lr);
}  // namespace net
}  // namespace prismcad
