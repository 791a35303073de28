#pragma once
// Sample sources that generate synthetic data on the fly (core/net/sample.h interfaces), for
// prismcad-train and for `prismcad synth`.
//
// SynthSampleSource: samples first, first+1, ... of one seed, produced by N worker threads into a
// bounded window of pending indices and handed out strictly in index order, so the stream is the same
// whatever the thread count and timing. state() is "synth <seed> <next index>"; restore() restarts the
// workers at that index, so a resumed run sees exactly the samples it would have seen.
//
// SynthProfileSource: single-loop 128² images for the 2D profile autoencoder (sdf in pixels, negative
// inside; mask 1 outside / 0 inside). A loop is a template variation (synth_loops.h) or a loop of a
// designed part's profile, at a random 90° turn / mirror, scaled so its longest side spans 75-100 % of
// the image less a 4-pixel margin, at a random offset. A fraction of the images mimic the inference
// query (a zoomed binary mask, paper section 4.4): the loop is rasterised at a coarse size (12-60
// pixels), upsampled by nearest neighbour to 128² and turned into a distance by the EDT; the rest use
// the exact distance to the curves.

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/data/synth.h"

namespace prismcad {

struct SynthSourceOptions {
  uint64_t seed = kTrainSeed;  ///< stream (see synth.h for the standard seeds)
  uint64_t first = 0;          ///< index of the first sample
  uint64_t count = 0;          ///< number of samples; 0: endless
  int threads = 1;             ///< worker threads; 0: generate in the caller's thread
  int window = 32;             ///< most samples generated ahead of the consumer
};

class SynthSampleSource : public SampleSource {
 public:
  SynthSampleSource(std::shared_ptr<const SynthGenerator> gen, SynthSourceOptions opt);
  ~SynthSampleSource() override;
  SynthSampleSource(const SynthSampleSource&) = delete;
  SynthSampleSource& operator=(const SynthSampleSource&) = delete;

  Expected<std::vector<Sample>> next(int n) override;
  /// Like next(), with the model and info of each sample.
  Expected<std::vector<SynthResult>> next_results(int n);
  std::string state() const override;
  Status restore(const std::string& state) override;
  std::string describe() const override;
  /// Counts over the samples handed out so far.
  SynthStats stats() const;

 private:
  void start();
  void stop();
  void work();
  std::shared_ptr<const SynthGenerator> gen_;
  SynthSourceOptions opt_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::vector<std::thread> workers_;
  std::map<uint64_t, Expected<SynthResult>> ready_;
  uint64_t next_claim_ = 0, next_out_ = 0;
  bool stopping_ = false;
  SynthStats stats_;
};

struct ProfileSourceOptions {
  uint64_t seed = kTrainSeed;
  uint64_t first = 0;
  int size = 128;                 ///< image size, pixels
  double margin = 4.0;            ///< free border, pixels
  double model_loop_fraction = 0.4;  ///< loops taken from designed parts (else straight from the library)
  double mask_fraction = 0.3;     ///< images built from a coarse binary mask (else exact distances)
};

class SynthProfileSource : public ProfileSampleSource {
 public:
  SynthProfileSource(std::shared_ptr<const SynthGenerator> gen, ProfileSourceOptions opt);
  Expected<std::vector<ProfileSample>> next(int n) override;
  std::string state() const override;
  Status restore(const std::string& state) override;
  std::string describe() const override;
  /// Sample `index` (pure function of seed and index); *family gets the loop's family.
  ProfileSample generate(uint64_t index, std::string* family = nullptr) const;

 private:
  std::shared_ptr<const SynthGenerator> gen_;
  ProfileSourceOptions opt_;
  uint64_t next_ = 0;
};

}  // namespace prismcad
