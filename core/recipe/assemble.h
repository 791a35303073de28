#pragma once
// CPU assembly of the differentiable voxel model φ (paper section 3.1) from profile images and envelope
// arrays, exactly as the network assembles it (core/net computes the same thing with torch, and a test
// checks they agree). With ground-truth profiles and planes it is also the ground-truth voxelizer of the
// synthetic models, so the targets are exactly what a perfect network would produce.
//
// Conventions (all in the recipe frame, voxel units, grid of n³ voxels covering [0, n]³, n = 64):
// - Values are logits of "outside": negative inside, positive outside (paper: φ < 0 is the solid).
// - Profile images are 2n × 2n (128²). Image pixel (p, q) has its centre at (0.5 + 0.5 p, 0.5 + 0.5 q)
//   voxel units along the image's (u, v) axes, i.e. the image has origin 0.25 and spacing 0.5, so that
//   pixel 2o sits exactly on the centre of voxel o. The fixed downsampler (paper A.7: Conv2d, kernel 3,
//   stride 2, zero padding 1) then averages pixels 2o-1, 2o, 2o+1 symmetrically around voxel o.
//   Its weight is downsample_weight for each of the 9 taps: 1/9 (a mean, our default: the downsampled
//   logits keep the scale of the 128² logits that L_profile supervises and of the envelope logits they
//   are max-ed with) or the paper's 1/3 (sum 3: the same signs, three times the magnitude).
// - Image axes -> grid axes (recipe.h profile_axes): along z, u = x and v = y; along x, u = y, v = z;
//   along y, u = z, v = x.
// - Envelope arrays have n entries; entry k applies to the slice k (covering [k, k+1]) along the
//   extrusion axis; index 0 is at the low end (coordinate 0).
// - One extrusion: f_i = max(downsample(P_i)[u, v], S_i[w], E_i[w]). Combination in recipe order:
//   join φ = min(φ, f_i); cut φ = max(φ, -f_i); intersect φ = max(φ, f_i).

#include <vector>

#include "core/common/expected.h"
#include "core/recipe/recipe.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct AssemblyOptions {
  int n = 64;                           ///< voxel grid size; profiles are 2n², arrays n long
  float downsample_weight = 1.0f / 9;   ///< each of the 9 fixed downsampler weights (paper: 1/3)
  /// Instead of the 3x3 average, take the one pixel 2o at the voxel centre. Ground-truth voxelization
  /// uses it: it is the exact point-sampled voxelization of the true profile, whereas averaging a
  /// binary image rounds off corners (a corner voxel with the edges inside its first third has 4 of
  /// its 9 taps inside). The network always uses the average (the fixed Conv2d of paper A.7).
  bool centre_sample = false;
};

/// Origin and spacing (voxel units) of a profile image of a grid of n voxels: 0.25 and 0.5.
inline double profile_image_origin() { return 0.25; }
inline double profile_image_spacing() { return 0.5; }

/// The fixed downsampler: 2n² -> n² (kernel 3, stride 2, zero padding 1, every weight `weight`).
Grid2f downsample_profile(const Grid2f& image, float weight);
/// The centre-sampling variant: pixel (2o, 2p) of the image.
Grid2f centre_sample_profile(const Grid2f& image);

/// Per-extrusion start and end logit arrays from the recipe's decoded arrays (applying shared planes:
/// start_i = sign * arrays[start.array], ...). arrays.size() must be recipe.num_arrays().
Status extrusion_envelopes(const Recipe& recipe, const std::vector<std::vector<float>>& arrays,
                           std::vector<std::vector<float>>* starts, std::vector<std::vector<float>>* ends);

/// φ (n³ logits) from per-extrusion profiles (2n² logits) and start/end arrays (n logits).
/// Errors name the extrusion and the size that is wrong.
Expected<Grid3f> assemble_phi(const Recipe& recipe, const std::vector<Grid2f>& profiles,
                              const std::vector<std::vector<float>>& starts,
                              const std::vector<std::vector<float>>& ends, const AssemblyOptions& opt = {});

/// φ from the recipe's independently decoded arrays (as the network outputs them).
Expected<Grid3f> assemble_phi_from_arrays(const Recipe& recipe, const std::vector<Grid2f>& profiles,
                                          const std::vector<std::vector<float>>& arrays,
                                          const AssemblyOptions& opt = {});

// ---- Ground truth in the paper's binary convention: 1 outside, 0 inside. ----

/// Start array for a start plane at coordinate `start` (voxel units): 1 where the slice centre
/// k + 0.5 < start, else 0.
std::vector<float> start_array_from_plane(double start, int n = 64);
/// End array for an end plane at `end`: 1 where k + 0.5 > end, else 0.
std::vector<float> end_array_from_plane(double end, int n = 64);
/// Binary (1 outside, 0 inside) -> signed logits +1 / -1, so assembly of binaries gives the voxels.
std::vector<float> signed_from_binary(const std::vector<float>& b);
Grid2f signed_from_binary(const Grid2f& b);

/// Ground-truth voxelization: occupancy (1 inside) of the recipe built from binary profiles (2n², 1
/// outside) and per-extrusion planes (start, end) in voxel units along each extrusion's axis. It is
/// assemble_phi with centre_sample forced on: voxel (i, j, k) is inside exactly when the recipe's
/// Booleans of "profile pixel at the voxel centre is inside and start < slice centre < end" say so.
Expected<Grid3u8> voxelize_recipe(const Recipe& recipe, const std::vector<Grid2f>& binary_profiles,
                                  const std::vector<std::pair<double, double>>& planes,
                                  const AssemblyOptions& opt = {});

/// Paper's T̂ from an occupancy grid: 1 outside (occupancy 0), 0 inside.
Grid3f outside_target(const Grid3u8& occupancy);

}  // namespace prismcad
