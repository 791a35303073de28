#pragma once
// INTERNAL to core/net (includes torch; never include it from a public header or outside core/net).
// The torch modules of the extrusion network and the 2D profile autoencoder, the differentiable
// assembly of φ and the losses. Layer lists are in core/net/README.md.

#include <torch/torch.h>

#include <string>
#include <vector>

#include "core/net/net_options.h"
#include "core/recipe/recipe.h"

namespace prismcad {
namespace net {

/// Occupancy Networks' VoxelEncoder for 64³: conv_in (1 -> c0, k3, p1, stride 1 or 2), then four
/// Conv3d (k3, p1, stride 2), ReLU before each conv but the first and before the final Linear.
struct VoxelEncoderImpl : torch::nn::Module {
  explicit VoxelEncoderImpl(const ExtrusionNetOptions& o);
  torch::Tensor forward(torch::Tensor x);  // [B, 1, 64, 64, 64] -> [B, embedding]
  std::vector<torch::nn::Conv3d> convs;
  torch::nn::Linear fc{nullptr};
};
TORCH_MODULE(VoxelEncoder);

/// Operation decoder of one recipe: Linear 128-512-512-128n, ReLU after each (paper A.4).
struct OpDecoderImpl : torch::nn::Module {
  OpDecoderImpl(const ExtrusionNetOptions& o, int n);
  torch::Tensor forward(torch::Tensor z);  // [B, E] -> [B, n, E]
  int n = 1;
  torch::nn::Linear l1{nullptr}, l2{nullptr}, l3{nullptr};
};
TORCH_MODULE(OpDecoder);

/// 2D decoder: 1x1 ConvTranspose2d (64 -> c0) on a 1x1 map, then ConvTranspose2d k4 s2 with padding 0
/// for the first (1 -> 4) and padding 1 for the other five (4 -> 128); ReLU between layers, logits out.
struct Decoder2dImpl : torch::nn::Module {
  Decoder2dImpl(int in_channels, const std::vector<int>& channels);
  torch::Tensor forward(torch::Tensor e);  // [B, in] -> [B, 1, 128, 128]
  std::vector<torch::nn::ConvTranspose2d> layers;
};
TORCH_MODULE(Decoder2d);

/// Envelope decoder: ConvTranspose1d k1 s1 (1 -> 1), k4 s1 p0 (1 -> 4), then four k4 s2 p1 (4 -> 64);
/// ReLU between layers; 2 output channels: 0 = start array, 1 = end array (paper A.8).
struct EnvelopeDecoderImpl : torch::nn::Module {
  EnvelopeDecoderImpl(int in_channels, const std::vector<int>& channels);
  torch::Tensor forward(torch::Tensor e);  // [B, in] -> [B, 2, 64]
  std::vector<torch::nn::ConvTranspose1d> layers;
};
TORCH_MODULE(EnvelopeDecoder);

/// What one head produces for b inputs with n extrusions.
struct HeadTensors {
  torch::Tensor profiles;  // [b, n, 128, 128] logits
  torch::Tensor starts;    // [b, n, 64] per extrusion (shared planes applied)
  torch::Tensor ends;      // [b, n, 64]
  torch::Tensor arrays;    // [b, num_arrays, 64] the independently decoded arrays
  torch::Tensor phi;       // [b, 64, 64, 64]
};

struct ExtrusionModelImpl : torch::nn::Module {
  explicit ExtrusionModelImpl(const ExtrusionNetOptions& o);
  torch::Tensor encode(torch::Tensor sdf);   // raw SDF [B, 64, 64, 64] (voxel units) -> z [B, E]
  HeadTensors head(torch::Tensor z, int recipe);
  ExtrusionNetOptions opt;
  VoxelEncoder encoder{nullptr};
  torch::nn::ModuleList op_decoders;
  torch::nn::Linear to_image{nullptr};  // e_i (128) -> image embedding (64), paper A.6
  Decoder2d decoder2d{nullptr};
  EnvelopeDecoder envelope{nullptr};
};
TORCH_MODULE(ExtrusionModel);

/// The fixed downsampler (Conv2d k3 s2 p1, every weight w, not trained): [N, 128, 128] -> [N, 64, 64].
torch::Tensor downsample(torch::Tensor profiles, float w);
/// Differentiable assembly (same conventions as core/recipe/assemble.h).
/// profiles [b, n, 128, 128], starts/ends [b, n, 64] -> φ [b, 64, 64, 64].
torch::Tensor assemble(const Recipe& r, torch::Tensor profiles, torch::Tensor starts, torch::Tensor ends, float w);

/// The 2D profile autoencoder: 6 Conv2d k4 s2 p1 with leaky ReLU (128² -> 2² x 64), flatten (256),
/// Linear -> 64; decoder as Decoder2d.
struct ProfileAEImpl : torch::nn::Module {
  explicit ProfileAEImpl(const ProfileAutoencoderOptions& o);
  torch::Tensor encode(torch::Tensor sdf);  // raw SDF [B, 128, 128] (pixels) -> [B, 64]
  torch::Tensor decode(torch::Tensor e);    // [B, 64] -> [B, 1, 128, 128] logits
  ProfileAutoencoderOptions opt;
  std::vector<torch::nn::Conv2d> convs;
  torch::nn::Linear fc{nullptr};
  Decoder2d decoder{nullptr};
};
TORCH_MODULE(ProfileAE);

/// Parses "cpu" / "cuda" / "cuda:N"; sets the intra-op thread count.
torch::Device make_device(const DeviceOptions& d);

/// Loss of the extrusion network on a batch (only each sample's ground-truth head), paper eq. total.
struct LossTensors {
  torch::Tensor total, vox, profile, start, end;
};

/// Batch tensors on `device` built from samples (see sample.h for conventions).
struct BatchTensors {
  torch::Tensor input;                 // [B, 64, 64, 64] raw SDF
  torch::Tensor target;                // [B, 64, 64, 64] T̂, 1 outside
  std::vector<int> recipe;             // per sample
  std::vector<torch::Tensor> profiles; // per sample [n, 128, 128], 1 outside
  std::vector<torch::Tensor> starts;   // per sample [n, 64]
  std::vector<torch::Tensor> ends;     // per sample [n, 64]
};

/// Copies plain data into a tensor (no sharing), float32, on `device`.
torch::Tensor to_tensor(const float* data, std::vector<int64_t> shape, torch::Device device);

LossTensors extrusion_loss(ExtrusionModel& model, const BatchTensors& b);

/// Writes every parameter and buffer of `m` under "<prefix><name>", optionally as fp16.
void write_module(torch::serialize::OutputArchive& a, torch::nn::Module& m, const std::string& prefix, bool fp16);
/// Reads them back (converting to the module's dtype/device); error text names a missing key.
std::string read_module(torch::serialize::InputArchive& a, torch::nn::Module& m, const std::string& prefix);

}  // namespace net
}  // namespace prismcad
