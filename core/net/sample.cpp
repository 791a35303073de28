// Sample directories (format in sample.h) and the file-backed sample sources.
#include "core/net/sample.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/recipe/recipe.h"
#include "core/voxel/npy_io.h"

namespace fs = std::filesystem;

namespace prismcad {
namespace {

// Reads a C-order little-endian float32 or uint8 .npy of exactly `shape` into floats.
Expected<std::vector<float>> read_npy_values(const std::string& path, const std::vector<uint64_t>& shape) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  auto h = parse_npy_header(*bytes, path);
  if (!h) return h.error();
  if (h->shape != shape) {
    std::string want, got;
    for (auto s : shape) want += std::to_string(s) + " ";
    for (auto s : h->shape) got += std::to_string(s) + " ";
    return Error(ErrorKind::Format, path + ": shape (" + got + ") but expected (" + want + ")");
  }
  if (h->fortran_order || h->big_endian)
    return Error(ErrorKind::Unsupported, path + ": only C-order little-endian arrays are read here");
  uint64_t count = 1;
  for (auto s : shape) count *= s;
  const bool f4 = h->kind == 'f' && h->item_size == 4;
  const bool u1 = (h->kind == 'u' || h->kind == 'b') && h->item_size == 1;
  if (!f4 && !u1) return Error(ErrorKind::Unsupported, path + ": dtype " + h->descr + " (expected <f4 or |u1)");
  if (bytes->size() < h->data_offset + count * uint64_t(h->item_size))
    return Error(ErrorKind::Format, path + ": truncated data");
  std::vector<float> v(count);
  const char* p = bytes->data() + h->data_offset;
  if (f4) {
    std::memcpy(v.data(), p, count * 4);
  } else {
    for (uint64_t i = 0; i < count; ++i) v[i] = float(static_cast<unsigned char>(p[i]));
  }
  return v;
}

std::vector<std::string> list_subdirs(const std::string& root, const char* marker) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::directory_iterator(root, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    if (it->is_directory() && fs::exists(it->path() / marker)) out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<size_t> shuffled(size_t n, uint64_t seed, uint64_t epoch, bool shuffle) {
  std::vector<size_t> o(n);
  for (size_t i = 0; i < n; ++i) o[i] = i;
  if (shuffle) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + epoch);
    std::shuffle(o.begin(), o.end(), rng);
  }
  return o;
}

Status parse_state(const std::string& state, uint64_t* epoch, size_t* pos) {
  std::istringstream s(state);
  if (!(s >> *epoch >> *pos)) return Error(ErrorKind::Format, "sample source state '" + state + "' is not 'epoch position'");
  return {};
}

}  // namespace

Status validate_sample(const Sample& s) {
  if (s.recipe < 0 || s.recipe >= recipe_count())
    return Error(ErrorKind::InvalidValue, "sample: recipe index " + std::to_string(s.recipe) + " out of range");
  const Recipe& r = recipe_at(s.recipe);
  const size_t n = size_t(r.num_extrusions());
  if (s.input_sdf.dims() != std::array<int, 3>{64, 64, 64}) return Error(ErrorKind::InvalidValue, "sample: input_sdf must be 64³");
  if (s.target.dims() != std::array<int, 3>{64, 64, 64}) return Error(ErrorKind::InvalidValue, "sample: target must be 64³");
  if (s.profiles.size() != n || s.starts.size() != n || s.ends.size() != n)
    return Error(ErrorKind::InvalidValue, std::string("sample: recipe ") + r.id + " needs " + std::to_string(n) +
                                              " profiles, starts and ends");
  for (size_t i = 0; i < n; ++i) {
    if (s.profiles[i].nu() != 128 || s.profiles[i].nv() != 128)
      return Error(ErrorKind::InvalidValue, "sample: profile " + std::to_string(i) + " must be 128²");
    if (s.starts[i].size() != 64 || s.ends[i].size() != 64)
      return Error(ErrorKind::InvalidValue, "sample: start/end of extrusion " + std::to_string(i) + " must have 64 entries");
  }
  return {};
}

Expected<Sample> read_sample_dir(const std::string& dir) {
  Sample s;
  auto text = read_file_bytes(dir + "/recipe.json");
  if (!text) return text.error();
  try {
    auto j = nlohmann::json::parse(*text);
    if (j.value("format", std::string()) != "prismcad-sample")
      return Error(ErrorKind::Format, dir + "/recipe.json: \"format\" is not \"prismcad-sample\"");
    auto idx = recipe_index(j.at("recipe").get<std::string>());
    if (!idx) return idx.error().context(dir + "/recipe.json");
    s.recipe = *idx;
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, dir + "/recipe.json: " + e.what());
  }
  const int n = recipe_at(s.recipe).num_extrusions();
  auto in = read_npy_values(dir + "/input.npy", {64, 64, 64});
  if (!in) return in.error();
  s.input_sdf = Grid3f(64, 64, 64);
  s.input_sdf.values() = std::move(*in);
  auto tg = read_npy_values(dir + "/target.npy", {64, 64, 64});
  if (!tg) return tg.error();
  s.target = Grid3u8(64, 64, 64);
  for (size_t i = 0; i < s.target.size(); ++i) s.target[i] = (*tg)[i] != 0 ? 1 : 0;
  for (int e = 0; e < n; ++e) {
    auto p = read_npy_values(dir + "/profile_" + std::to_string(e) + ".npy", {128, 128});
    if (!p) return p.error();
    Grid2f g(128, 128);
    g.values() = std::move(*p);
    g.set_origin({0.25, 0.25});
    g.set_spacing(0.5);
    s.profiles.push_back(std::move(g));
  }
  auto env = read_npy_values(dir + "/envelopes.npy", {uint64_t(2 * n), 64});
  if (!env) return env.error();
  for (int e = 0; e < n; ++e) {
    s.starts.emplace_back(env->begin() + (2 * e) * 64, env->begin() + (2 * e + 1) * 64);
    s.ends.emplace_back(env->begin() + (2 * e + 1) * 64, env->begin() + (2 * e + 2) * 64);
  }
  return s;
}

Status write_sample_dir(const std::string& dir, const Sample& s, const std::string& extra_json) {
  if (Status v = validate_sample(s); !v) return v;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error(ErrorKind::Io, "cannot create " + dir + ": " + ec.message());
  const Recipe& r = recipe_at(s.recipe);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(extra_json);
  } catch (const std::exception& e) {
    return Error(ErrorKind::InvalidValue, std::string("sample extra JSON: ") + e.what());
  }
  j["format"] = "prismcad-sample";
  j["version"] = 1;
  j["recipe"] = std::string(1, r.id);
  if (!j.contains("extrusions")) {
    nlohmann::json ex = nlohmann::json::array();
    for (const ExtrusionSpec& e : r.extrusions) ex.push_back({{"axis", axis_name(e.axis)}, {"op", op_name(e.op)}});
    j["extrusions"] = ex;
  }
  if (Status st = write_npy(dir + "/input.npy", s.input_sdf); !st) return st;
  if (Status st = write_npy(dir + "/target.npy", s.target); !st) return st;
  const int n = r.num_extrusions();
  Grid2f env(2 * n, 64);
  for (int e = 0; e < n; ++e) {
    if (Status st = write_npy(dir + "/profile_" + std::to_string(e) + ".npy", s.profiles[e]); !st) return st;
    for (int k = 0; k < 64; ++k) {
      env(2 * e, k) = s.starts[e][k];
      env(2 * e + 1, k) = s.ends[e][k];
    }
  }
  if (Status st = write_npy(dir + "/envelopes.npy", env); !st) return st;
  return write_file_atomic(dir + "/recipe.json", j.dump(2) + "\n");
}

// ---- SampleDirSource ----
Expected<std::unique_ptr<SampleDirSource>> SampleDirSource::open(const std::string& root, uint64_t seed, bool repeat) {
  auto src = std::unique_ptr<SampleDirSource>(new SampleDirSource());
  src->root_ = root;
  src->dirs_ = list_subdirs(root, "recipe.json");
  if (src->dirs_.empty()) return Error(ErrorKind::Io, root + ": no sample directories (subdirectories with recipe.json)");
  src->seed_ = seed;
  src->repeat_ = repeat;
  src->reshuffle();
  return src;
}

void SampleDirSource::reshuffle() { order_ = shuffled(dirs_.size(), seed_, epoch_, repeat_); }

Expected<std::vector<Sample>> SampleDirSource::next(int n) {
  std::vector<Sample> out;
  while (int(out.size()) < n) {
    if (pos_ >= order_.size()) {
      if (!repeat_) break;
      ++epoch_;
      pos_ = 0;
      reshuffle();
    }
    auto s = read_sample_dir(dirs_[order_[pos_++]]);
    if (!s) return s.error();
    if (Status v = validate_sample(*s); !v) return v.error().context(dirs_[order_[pos_ - 1]]);
    out.push_back(std::move(*s));
  }
  return out;
}

std::string SampleDirSource::state() const { return std::to_string(epoch_) + " " + std::to_string(pos_); }

Status SampleDirSource::restore(const std::string& state) {
  if (Status st = parse_state(state, &epoch_, &pos_); !st) return st;
  reshuffle();
  return {};
}

std::string SampleDirSource::describe() const {
  return root_ + " (" + std::to_string(dirs_.size()) + " samples" + (repeat_ ? ", shuffled)" : ")");
}

// ---- VectorSampleSource ----
Expected<std::vector<Sample>> VectorSampleSource::next(int n) {
  if (samples_.empty()) return Error(ErrorKind::InvalidValue, "empty sample list");
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) out.push_back(samples_[pos_++ % samples_.size()]);
  return out;
}

Status VectorSampleSource::restore(const std::string& state) {
  try {
    pos_ = size_t(std::stoull(state));
  } catch (...) {
    return Error(ErrorKind::Format, "vector source state '" + state + "'");
  }
  return {};
}

// ---- profile samples ----
Expected<ProfileSample> read_profile_sample_dir(const std::string& dir) {
  ProfileSample s;
  auto a = read_npy_values(dir + "/sdf.npy", {128, 128});
  if (!a) return a.error();
  auto b = read_npy_values(dir + "/mask.npy", {128, 128});
  if (!b) return b.error();
  s.sdf = Grid2f(128, 128);
  s.sdf.values() = std::move(*a);
  s.mask = Grid2f(128, 128);
  s.mask.values() = std::move(*b);
  return s;
}

Status write_profile_sample_dir(const std::string& dir, const ProfileSample& s) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error(ErrorKind::Io, "cannot create " + dir + ": " + ec.message());
  if (Status st = write_npy(dir + "/sdf.npy", s.sdf); !st) return st;
  return write_npy(dir + "/mask.npy", s.mask);
}

Expected<std::unique_ptr<ProfileDirSource>> ProfileDirSource::open(const std::string& root, uint64_t seed, bool repeat) {
  auto src = std::unique_ptr<ProfileDirSource>(new ProfileDirSource());
  src->root_ = root;
  src->dirs_ = list_subdirs(root, "sdf.npy");
  if (src->dirs_.empty()) return Error(ErrorKind::Io, root + ": no profile sample directories (with sdf.npy)");
  src->seed_ = seed;
  src->repeat_ = repeat;
  src->order_ = shuffled(src->dirs_.size(), seed, 0, repeat);
  return src;
}

Expected<std::vector<ProfileSample>> ProfileDirSource::next(int n) {
  std::vector<ProfileSample> out;
  while (int(out.size()) < n) {
    if (pos_ >= order_.size()) {
      if (!repeat_) break;
      ++epoch_;
      pos_ = 0;
      order_ = shuffled(dirs_.size(), seed_, epoch_, repeat_);
    }
    auto s = read_profile_sample_dir(dirs_[order_[pos_++]]);
    if (!s) return s.error();
    out.push_back(std::move(*s));
  }
  return out;
}

std::string ProfileDirSource::state() const { return std::to_string(epoch_) + " " + std::to_string(pos_); }

Status ProfileDirSource::restore(const std::string& state) {
  if (Status st = parse_state(state, &epoch_, &pos_); !st) return st;
  order_ = shuffled(dirs_.size(), seed_, epoch_, repeat_);
  return {};
}

std::string ProfileDirSource::describe() const {
  return root_ + " (" + std::to_string(dirs_.size()) + " profiles" + (repeat_ ? ", shuffled)" : ")");
}

}  // namespace prismcad
