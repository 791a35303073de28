#pragma once
// Architecture options of the extrusion network (paper section 3, appendix A.4-A.8) and of the 2D
// profile autoencoder (A.5-A.6). The paper configuration and a lighter one for CPU training are
// presets; any field can be changed, and the options travel inside weight files and checkpoints so a
// loader rebuilds the same architecture. See core/net/README.md for the layers each field builds.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"

namespace prismcad {

struct ExtrusionNetOptions {
  std::string name = "paper";  ///< preset name, informative only

  // ---- voxel encoder (Occupancy Networks' VoxelEncoder, adapted to 64³) ----
  /// conv_in then 4 stride-2 Conv3d (kernel 3, padding 1), ReLU before each but the first, then a
  /// Linear from the flattened last feature map to `embedding`. Paper: {32, 64, 128, 256, 512}.
  std::vector<int> encoder_channels = {32, 64, 128, 256, 512};
  /// conv_in with stride 2 (64³ -> 32³) instead of 1: ~30x fewer encoder MACs (the lighter preset).
  bool strided_first_layer = false;
  int embedding = 128;   ///< z, the voxel embedding (paper 128), also each extrusion embedding e_i

  // ---- operation decoder, one per recipe: Linear embedding-hidden-hidden-embedding*n, ReLU after each ----
  int op_hidden = 512;   ///< paper 512

  // ---- shared 2D profile decoder (e_i -> Linear -> image embedding -> 7 ConvTranspose2d -> 128²) ----
  int image_embedding = 64;  ///< paper 64
  /// Output channels of the 6 layers before the last (which has 1): paper {512, 64, 64, 32, 32, 16}.
  std::vector<int> decoder2d_channels = {512, 64, 64, 32, 32, 16};

  // ---- shared envelope decoder (e_i -> 6 ConvTranspose1d -> 2 x 64: start, end) ----
  /// Output channels of the 5 layers before the last (which has 2): paper {512, 64, 64, 32, 32}.
  std::vector<int> envelope_channels = {512, 64, 64, 32, 32};

  // ---- fixed downsampler and input ----
  float downsample_weight = 1.0f / 9;  ///< each of the 9 fixed weights (paper 1/3; we average, see README)
  /// Encoder input = clamp(sdf * input_scale, -input_clamp, input_clamp); SDF in voxel units.
  float input_scale = 1.0f / 16;
  float input_clamp = 2.0f;

  static ExtrusionNetOptions paper();
  /// Lighter preset for 2-core CPU training: strided conv_in, encoder {16, 32, 64, 128, 256}, op hidden
  /// 256, 2D decoder {256, 32, 32, 16, 16, 8}, envelope decoder {256, 32, 32, 16, 16}.
  static ExtrusionNetOptions light();
  /// "paper" or "light".
  static Expected<ExtrusionNetOptions> preset(const std::string& name);

  std::string to_json() const;
  static Expected<ExtrusionNetOptions> from_json(const std::string& text);
};

struct ProfileAutoencoderOptions {
  std::string name = "paper";
  /// 6 Conv2d, kernel 4, stride 2, padding 1, leaky ReLU: 128² -> 2². Paper {64, 64, 128, 256, 512, 64}.
  std::vector<int> encoder_channels = {64, 64, 128, 256, 512, 64};
  int embedding = 64;  ///< flatten(2 x 2 x 64 = 256) -> Linear -> 64 (see README)
  std::vector<int> decoder_channels = {512, 64, 64, 32, 32, 16};  ///< as the 3D network's 2D decoder
  float leaky_slope = 0.01f;  ///< PyTorch's default negative slope
  /// Input = clamp(sdf * input_scale, -input_clamp, input_clamp); SDF in pixels of the 128² image.
  float input_scale = 1.0f / 16;
  float input_clamp = 2.0f;

  static ProfileAutoencoderOptions paper();
  /// Half the channels: {32, 32, 64, 128, 256, 64}, decoder {256, 32, 32, 16, 16, 8}.
  static ProfileAutoencoderOptions light();
  static Expected<ProfileAutoencoderOptions> preset(const std::string& name);
  std::string to_json() const;
  static Expected<ProfileAutoencoderOptions> from_json(const std::string& text);
};

/// Where tensors live. "cpu" or "cuda" (falls back with an error when CUDA is unavailable).
struct DeviceOptions {
  std::string device = "cpu";
  int threads = 2;   ///< torch intra-op threads on CPU (0 = leave torch's default)
  /// Use oneDNN (mkldnn) for convolutions on CPU. Fast once warm, but the first call of each tensor
  /// shape creates its kernels (seconds for the first evaluate() of a process). Off: torch's native
  /// im2col + BLAS convolutions. Process-wide setting in torch.
  bool onednn = true;
};

/// True when the linked LibTorch can use a CUDA device.
bool cuda_available();

}  // namespace prismcad
