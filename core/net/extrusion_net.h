#pragma once
// The extrusion network (paper section 3, appendix A.3-A.8): a voxel encoder turns a 64³ SDF in the
// recipe frame into an embedding z; each of the 18 decoder heads (one per recipe, core/recipe) splits
// z into extrusion embeddings and decodes per extrusion a 128² profile image and start/end envelope
// arrays, then assembles φ (64³ logits, negative inside) exactly as core/recipe/assemble.h describes.
//
// Inference (evaluate): the canonical input is turned into each requested orientation, every head is
// decoded, and each (head, orientation) pair is scored by BCE(φ, input occupancy) and IoU(φ < 0, input
// SDF < 0), both in the recipe frame. Results are plain grids; no torch type appears here. The
// class is a cheap handle (copies share the weights). Not thread-safe for concurrent calls.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/net/net_options.h"
#include "core/recipe/orientation.h"
#include "core/recipe/recipe.h"
#include "core/voxel/grid.h"

namespace prismcad {

/// The output of one (head, orientation) pair. Profiles have the frame of assemble.h (origin 0.25,
/// spacing 0.5 voxel units along the extrusion's (u, v) image axes); all values are logits of outside.
struct HeadResult {
  int recipe = 0;               ///< recipe index 0..17
  int orientation = 0;          ///< index into the orientation list given to evaluate()
  Orientation orient;           ///< that orientation
  float bce = 0;                ///< BCE(φ, T̂ of the input), mean over 64³ voxels
  float iou = 0;                ///< IoU of φ < 0 with input SDF < 0, a fraction
  Grid3f phi;                   ///< 64³ in the RECIPE frame (from_recipe_frame() maps it back); empty unless kept
  std::vector<Grid2f> profiles;             ///< per extrusion, 128² (empty unless kept)
  std::vector<std::vector<float>> starts;   ///< per extrusion, 64 (shared planes applied)
  std::vector<std::vector<float>> ends;     ///< per extrusion, 64
};

struct EvaluateOptions {
  bool keep_phi = true;        ///< copy φ out (1 MB per pair; 216 pairs for 18 heads x 12 orientations)
  bool keep_profiles = true;   ///< copy the profile images out
  std::vector<int> heads;      ///< recipe indices to evaluate; empty = all 18
};

class ExtrusionNet {
 public:
  struct Impl;
  /// A freshly initialised network (torch's default initialisation, seeded).
  static Expected<ExtrusionNet> create(const ExtrusionNetOptions& opt, uint64_t seed, const DeviceOptions& dev = {});
  /// Loads a weights file written by save() (or the model part of a training checkpoint).
  static Expected<ExtrusionNet> load(const std::string& path, const DeviceOptions& dev = {});
  /// Writes options + weights (fp16 halves the size; loading converts back to float32). Atomic.
  Status save(const std::string& path, bool fp16 = true) const;

  const ExtrusionNetOptions& options() const;
  int64_t parameter_count() const;

  /// Every head (or opts.heads) for every orientation of a canonical 64³ SDF (voxel units). Results
  /// are ordered by orientation, then head.
  Expected<std::vector<HeadResult>> evaluate(const Grid3f& canonical_sdf, const std::vector<Orientation>& orientations,
                                             const EvaluateOptions& opts = {}) const;
  /// Just the voxel embedding z (embedding floats) of a recipe-frame 64³ SDF.
  Expected<std::vector<float>> encode(const Grid3f& recipe_frame_sdf) const;

  Impl& impl() const { return *impl_; }
  const std::shared_ptr<Impl>& shared_impl() const { return impl_; }
  explicit ExtrusionNet(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

 private:
  std::shared_ptr<Impl> impl_;
};

/// The network's own (torch) assembly of φ from given per-extrusion profiles (128²), starts and ends
/// (64); tests compare it with core/recipe's assemble_phi.
Expected<Grid3f> assemble_phi_torch(const Recipe& recipe, const std::vector<Grid2f>& profiles,
                                    const std::vector<std::vector<float>>& starts,
                                    const std::vector<std::vector<float>>& ends, float downsample_weight);

/// Mean binary cross entropy with logits (torch), the loss used throughout.
Expected<double> bce_with_logits(const std::vector<float>& logits, const std::vector<float>& targets);

}  // namespace prismcad
