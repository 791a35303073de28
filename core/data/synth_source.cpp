// On-the-fly synthetic sample sources (see synth_source.h).
#include "core/data/synth_source.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/sketch/rasterize.h"
#include "core/voxel/distance_transform.h"

namespace prismcad {

SynthSampleSource::SynthSampleSource(std::shared_ptr<const SynthGenerator> gen, SynthSourceOptions opt)
    : gen_(std::move(gen)), opt_(opt) {
  next_claim_ = next_out_ = opt_.first;
  start();
}

SynthSampleSource::~SynthSampleSource() { stop(); }

void SynthSampleSource::start() {
  stopping_ = false;
  for (int t = 0; t < opt_.threads; ++t) workers_.emplace_back([this] { work(); });
}

void SynthSampleSource::stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (auto& w : workers_) w.join();
  workers_.clear();
}

void SynthSampleSource::work() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [&] {
      return stopping_ || (next_claim_ < next_out_ + uint64_t(std::max(1, opt_.window)) &&
                           (opt_.count == 0 || next_claim_ < opt_.first + opt_.count));
    });
    if (stopping_) return;
    const uint64_t idx = next_claim_++;
    lock.unlock();
    auto r = gen_->generate(opt_.seed, idx);
    lock.lock();
    if (stopping_) return;
    ready_.emplace(idx, std::move(r));
    cv_.notify_all();
  }
}

Expected<std::vector<SynthResult>> SynthSampleSource::next_results(int n) {
  std::vector<SynthResult> out;
  for (int i = 0; i < n; ++i) {
    if (opt_.count != 0 && next_out_ >= opt_.first + opt_.count) break;
    Expected<SynthResult> r = Error(ErrorKind::Generic, "synth source: no sample");
    if (workers_.empty()) {
      r = gen_->generate(opt_.seed, next_out_);
      ++next_out_;
      next_claim_ = next_out_;
    } else {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return ready_.count(next_out_) > 0; });
      auto it = ready_.find(next_out_);
      r = std::move(it->second);
      ready_.erase(it);
      ++next_out_;
      cv_.notify_all();
    }
    if (!r) return r.error();
    {
      std::lock_guard<std::mutex> lock(mu_);
      stats_.add(r->info);
    }
    out.push_back(std::move(*r));
  }
  return out;
}

Expected<std::vector<Sample>> SynthSampleSource::next(int n) {
  auto r = next_results(n);
  if (!r) return r.error();
  std::vector<Sample> out;
  out.reserve(r->size());
  for (auto& x : *r) out.push_back(std::move(x.sample));
  return out;
}

std::string SynthSampleSource::state() const {
  std::lock_guard<std::mutex> lock(mu_);
  return "synth " + std::to_string(opt_.seed) + " " + std::to_string(next_out_);
}

Status SynthSampleSource::restore(const std::string& state) {
  std::istringstream is(state);
  std::string tag;
  uint64_t seed = 0, next = 0;
  if (!(is >> tag >> seed >> next) || tag != "synth")
    return Error(ErrorKind::Format, "synth source: cannot restore from state '" + state + "'");
  if (seed != opt_.seed)
    return Error(ErrorKind::InvalidValue, "synth source: state is for seed " + std::to_string(seed) +
                                              ", this source has seed " + std::to_string(opt_.seed));
  stop();
  ready_.clear();
  next_claim_ = next_out_ = next;
  start();
  return {};
}

std::string SynthSampleSource::describe() const {
  std::ostringstream os;
  os << "synthetic samples, seed " << opt_.seed << ", from index " << opt_.first;
  if (opt_.count) os << ", " << opt_.count << " samples";
  os << ", " << opt_.threads << " threads; loops: " << gen_->library().describe();
  return os.str();
}

SynthStats SynthSampleSource::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

// ---- 2D profile samples ----
SynthProfileSource::SynthProfileSource(std::shared_ptr<const SynthGenerator> gen, ProfileSourceOptions opt)
    : gen_(std::move(gen)), opt_(opt), next_(opt.first) {}

ProfileSample SynthProfileSource::generate(uint64_t index, std::string* family) const {
  SynthRng rng(sample_seed(opt_.seed ^ 0x2D2D2D2D2D2Dull, index));
  const LoopLibrary& lib = gen_->library();
  Loop2 loop;
  std::string fam;
  if (rng.chance(opt_.model_loop_fraction)) {
    const int recipe = rng.below(recipe_count());
    auto m = design_model(recipe, lib, rng, gen_->options().design);
    if (m && !m->extrusions.empty()) {
      const SynthExtrusion& e = m->extrusions[size_t(rng.below(int(m->extrusions.size())))];
      const SynthLoop& l = e.loops[size_t(rng.below(int(e.loops.size())))];
      loop = l.loop;
      fam = l.family;
    }
  }
  if (loop.empty()) {
    const int f = lib.sample_family(rng);
    fam = lib.family_name(f);
    loop = lib.sample_loop(f, rng, nullptr);
  }
  loop = pose_loop(loop, rng.below(4), rng.chance(0.5));
  const int N = opt_.size;
  const double n = N, avail = n - 2 * opt_.margin;
  const Box2d b = loop_bounds(loop);
  const double longest = std::max(b.size().x, b.size().y);
  const bool from_mask = rng.chance(opt_.mask_fraction);
  const double coarse = rng.uniform(12, 60);  // mask mode: loop size in coarse pixels
  double side = avail * rng.uniform(0.75, 1.0);  // pixels
  // A coarse pixel whose centre is inside covers up to half a coarse pixel beyond the loop: keep room.
  const double pad = from_mask ? side / coarse : 0.0;
  side -= pad;
  const double s = side / longest;
  const Vec2d sz = b.size() * s;
  // Pixel position of the loop's bounding box: random inside the margin.
  const Vec2d lo{opt_.margin + pad / 2 + rng.uniform(0, avail - pad - sz.x),
                 opt_.margin + pad / 2 + rng.uniform(0, avail - pad - sz.y)};
  Profile p;
  p.loops.push_back(loop);
  ProfileSample out;
  if (from_mask) {
    // Coarse binary mask, zoomed to n² by nearest neighbour, distance by EDT.
    const double k = coarse / side;  // coarse pixels per fine pixel
    const int nc = int(std::ceil(n * k));
    RasterFrame cf;
    cf.width = cf.height = nc;
    cf.scale = 1.0 / (s * k);
    cf.offset = b.lo - lo * (1.0 / s);
    RasterOptions ro;
    ro.size = nc;
    const Grid2u8 cm = rasterize_mask(p, cf, ro);
    Grid2u8 fine(N, N, 0);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        const int ci = std::min(nc - 1, int((i + 0.5) * k)), cj = std::min(nc - 1, int((j + 0.5) * k));
        fine(i, j) = cm(ci, cj);
      }
    out.sdf = signed_distance_from_occupancy(fine);
    out.mask = Grid2f(N, N, 1.0f);
    for (size_t i = 0; i < fine.size(); ++i) out.mask[i] = fine[i] ? 0.0f : 1.0f;
  } else {
    RasterFrame f;
    f.width = f.height = N;
    f.scale = 1.0 / s;
    f.offset = b.lo - lo * (1.0 / s);
    RasterOptions ro;
    ro.size = N;
    out.sdf = rasterize_sdf(p, f, ro);
    out.mask = Grid2f(N, N, 1.0f);
    for (size_t i = 0; i < out.sdf.size(); ++i) out.mask[i] = out.sdf[i] < 0 ? 0.0f : 1.0f;
  }
  if (family) *family = fam;
  return out;
}

Expected<std::vector<ProfileSample>> SynthProfileSource::next(int n) {
  std::vector<ProfileSample> out;
  for (int i = 0; i < n; ++i) out.push_back(generate(next_++));
  return out;
}

std::string SynthProfileSource::state() const {
  return "synth-profile " + std::to_string(opt_.seed) + " " + std::to_string(next_);
}

Status SynthProfileSource::restore(const std::string& state) {
  std::istringstream is(state);
  std::string tag;
  uint64_t seed = 0, next = 0;
  if (!(is >> tag >> seed >> next) || tag != "synth-profile" || seed != opt_.seed)
    return Error(ErrorKind::Format, "synth profile source: cannot restore from state '" + state + "'");
  next_ = next;
  return {};
}

std::string SynthProfileSource::describe() const {
  return "synthetic profile loops, seed " + std::to_string(opt_.seed) + "; loops: " + gen_->library().describe();
}

}  // namespace prismcad
