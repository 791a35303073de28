#pragma once
// Training samples and where they come from. A SampleSource hands out batches; the trainer does not
// know whether they are generated on the fly (core/data/synth) or read from disk (SampleDirSource, the
// directory layout `prismcad synth` writes). Everything is in the recipe frame (extrusion 0 along z)
// and in voxel units; conventions for profiles and arrays are those of core/recipe/assemble.h.
//
// On-disk sample (one directory per sample; the directory of samples holds one subdirectory each,
// taken in sorted name order):
//   input.npy     float32 (64, 64, 64)  input SDF, voxel units, negative inside (rounded)
//   target.npy    uint8   (64, 64, 64)  target occupancy before rounding, 1 inside
//   profile_<i>.npy  float32 (128, 128) ground-truth profile of extrusion i, 1 outside / 0 inside
//   envelopes.npy float32 (2n, 64)      row 2i: start array of extrusion i, row 2i+1: its end array,
//                                       1 outside / 0 inside (paper convention)
//   recipe.json   {"format": "prismcad-sample", "version": 1, "recipe": "B",
//                  "extrusions": [{"axis": "z", "op": "new", "start": 8.0, "end": 30.0}, ...],
//                  optional: "rounding_radius", "seed", anything else (ignored)}
// Profile samples for the 2D autoencoder: a directory of subdirectories with sdf.npy (float32 128²,
// pixels of the 128² image, negative inside) and mask.npy (float32 128², 1 outside / 0 inside).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct Sample {
  Grid3f input_sdf;      ///< 64³, voxel units, negative inside
  Grid3u8 target;        ///< 64³ occupancy before rounding, 1 inside (the loss uses T̂ = 1 - target)
  int recipe = 0;        ///< index 0..17 (recipe_at)
  std::vector<Grid2f> profiles;             ///< per extrusion, 128², 1 outside / 0 inside
  std::vector<std::vector<float>> starts;   ///< per extrusion, 64, 1 outside / 0 inside
  std::vector<std::vector<float>> ends;     ///< per extrusion, 64
};

/// Checks sizes against the recipe; error names the field.
Status validate_sample(const Sample& s);

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  /// The next `n` samples (fewer only at the end of a finite, non-repeating source; error on failure).
  virtual Expected<std::vector<Sample>> next(int n) = 0;
  /// Opaque position, saved in checkpoints so a resumed run sees the same samples.
  virtual std::string state() const = 0;
  virtual Status restore(const std::string& state) = 0;
  virtual std::string describe() const = 0;
};

/// Reads / writes one sample directory (format above). Writes go through write_file_atomic.
Expected<Sample> read_sample_dir(const std::string& dir);
Status write_sample_dir(const std::string& dir, const Sample& s, const std::string& extra_json = "{}");

/// Samples from a directory of sample directories, shuffled per epoch with `seed`, repeating forever
/// (`repeat` false: one pass in name order, for validation).
class SampleDirSource : public SampleSource {
 public:
  static Expected<std::unique_ptr<SampleDirSource>> open(const std::string& root, uint64_t seed, bool repeat);
  Expected<std::vector<Sample>> next(int n) override;
  std::string state() const override;
  Status restore(const std::string& state) override;
  std::string describe() const override;
  size_t size() const { return dirs_.size(); }

 private:
  void reshuffle();
  std::string root_;
  std::vector<std::string> dirs_;
  std::vector<size_t> order_;
  uint64_t seed_ = 0;
  uint64_t epoch_ = 0;
  size_t pos_ = 0;
  bool repeat_ = true;
};

/// A fixed list of samples in memory (validation sets, tests), cycled.
class VectorSampleSource : public SampleSource {
 public:
  explicit VectorSampleSource(std::vector<Sample> samples) : samples_(std::move(samples)) {}
  Expected<std::vector<Sample>> next(int n) override;
  std::string state() const override { return std::to_string(pos_); }
  Status restore(const std::string& state) override;
  std::string describe() const override { return std::to_string(samples_.size()) + " samples in memory"; }

 private:
  std::vector<Sample> samples_;
  size_t pos_ = 0;
};

// ---- 2D autoencoder samples ----
struct ProfileSample {
  Grid2f sdf;   ///< 128², pixel units, negative inside
  Grid2f mask;  ///< 128², 1 outside / 0 inside
};

class ProfileSampleSource {
 public:
  virtual ~ProfileSampleSource() = default;
  virtual Expected<std::vector<ProfileSample>> next(int n) = 0;
  virtual std::string state() const = 0;
  virtual Status restore(const std::string& state) = 0;
  virtual std::string describe() const = 0;
};

class ProfileDirSource : public ProfileSampleSource {
 public:
  static Expected<std::unique_ptr<ProfileDirSource>> open(const std::string& root, uint64_t seed, bool repeat);
  Expected<std::vector<ProfileSample>> next(int n) override;
  std::string state() const override;
  Status restore(const std::string& state) override;
  std::string describe() const override;

 private:
  std::string root_;
  std::vector<std::string> dirs_;
  std::vector<size_t> order_;
  uint64_t seed_ = 0, epoch_ = 0;
  size_t pos_ = 0;
  bool repeat_ = true;
};

Expected<ProfileSample> read_profile_sample_dir(const std::string& dir);
Status write_profile_sample_dir(const std::string& dir, const ProfileSample& s);

}  // namespace prismcad
