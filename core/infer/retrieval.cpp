#include "core/infer/retrieval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/infer/compose_sketch.h"
#include "core/infer/fit_sketch.h"
#include "core/sketch/rasterize.h"

namespace prismcad {

namespace {

constexpr char kMagic[8] = {'P', 'C', 'R', 'I', 'D', 'X', '0', '1'};
constexpr const char* kFormat = "prismcad.retrieval_index";
constexpr int kVersion = 1;

Grid2u8 coarse_mask(const Profile& p) {
  RasterOptions ro;
  ro.size = 64;
  ro.margin = 2;
  return rasterize_normalized(p, ro).mask;
}

}  // namespace

Profile turn_profile(const Profile& p, int quarter_turns) {
  const double dq = (((quarter_turns % 4) + 4) % 4) * (M_PI / 2);
  Profile out;
  for (const Loop2& loop : p.loops) {
    Loop2 l;
    l.reserve(loop.size());
    for (Curve2 c : loop) {
      c.a = turn_point(c.a, quarter_turns);
      c.b = turn_point(c.b, quarter_turns);
      c.center = turn_point(c.center, quarter_turns);
      if (c.kind == CurveKind::Arc) c.angle0 += dq;
      l.push_back(c);
    }
    out.loops.push_back(std::move(l));
  }
  return out;
}

int rotation_count(const Profile& p) {
  const Grid2u8 m0 = coarse_mask(p);
  const double kSame = 0.97;
  if (mask_iou(m0, coarse_mask(turn_profile(p, 1))) >= kSame) return 1;
  if (mask_iou(m0, coarse_mask(turn_profile(p, 2))) >= kSame) return 2;
  return 4;
}

Expected<std::string> file_fingerprint(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : *bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string(buf);
}

Expected<RetrievalIndex> build_retrieval_index(const ProfileAutoencoder& ae, const VariationSet& variations,
                                               const IndexBuildOptions& opt, const Progress* progress) {
  RetrievalIndex index;
  index.dim = ae.options().embedding;
  std::vector<Grid2f> batch;
  std::vector<RetrievalEntry> batch_entries;
  auto flush = [&]() -> Status {
    if (batch.empty()) return {};
    auto emb = ae.encode(batch);
    if (!emb) return emb.error().context("retrieval index");
    for (size_t i = 0; i < emb->size(); ++i) {
      index.entries.push_back(batch_entries[i]);
      index.embeddings.insert(index.embeddings.end(), (*emb)[i].begin(), (*emb)[i].end());
    }
    batch.clear();
    batch_entries.clear();
    return {};
  };
  RasterOptions ro;  // 128², margin 4: the autoencoder's training frame
  std::map<std::string, int> turns_of_template;
  const size_t n = variations.variations.size();
  for (size_t vi = 0; vi < n; ++vi) {
    const SketchVariation& v = variations.variations[vi];
    if (v.profile.loops.size() != 1) continue;
    if (!opt.only_templates.empty() &&
        std::find(opt.only_templates.begin(), opt.only_templates.end(), v.template_name) == opt.only_templates.end())
      continue;
    if (progress && progress->cancelled()) return Error(ErrorKind::Cancelled, "retrieval index: cancelled");
    const int turns = opt.quarter_turns ? rotation_count(v.profile) : 1;
    for (int q = 0; q < turns; ++q) {
      const Profile p = q == 0 ? v.profile : turn_profile(v.profile, q);
      batch.push_back(rasterize_normalized(p, ro).sdf);
      batch_entries.push_back({v.template_name, v.index, q});
      if (int(batch.size()) >= opt.batch)
        if (auto st = flush(); !st) return st.error();
    }
    if (progress) progress->report(double(vi + 1) / double(n), "retrieval index");
  }
  if (auto st = flush(); !st) return st.error();
  return index;
}

Status write_retrieval_index(const std::string& path, const RetrievalIndex& index) {
  if (index.dim <= 0 || index.embeddings.size() != index.entries.size() * size_t(index.dim))
    return Error(ErrorKind::InvalidValue, path + ": retrieval index sizes do not match");
  nlohmann::json names = nlohmann::json::array(), var = nlohmann::json::array(), turns = nlohmann::json::array();
  for (const auto& e : index.entries) {
    names.push_back(e.template_name);
    var.push_back(e.variation);
    turns.push_back(e.quarter_turns);
  }
  nlohmann::json h = {{"format", kFormat}, {"version", kVersion}, {"dim", index.dim},
                      {"count", index.entries.size()}, {"weights_fingerprint", index.weights_fingerprint},
                      {"variations_fingerprint", index.variations_fingerprint},
                      {"template", names}, {"variation", var}, {"quarter_turns", turns}};
  const std::string header = h.dump();
  std::string bytes(kMagic, kMagic + 8);
  const uint32_t len = uint32_t(header.size());
  unsigned char lb[4] = {uint8_t(len), uint8_t(len >> 8), uint8_t(len >> 16), uint8_t(len >> 24)};
  bytes.append(reinterpret_cast<const char*>(lb), 4);
  bytes += header;
  const size_t off = bytes.size();
  bytes.resize(off + index.embeddings.size() * 4);
  for (size_t i = 0; i < index.embeddings.size(); ++i) {
    uint32_t u;
    std::memcpy(&u, &index.embeddings[i], 4);
    for (int b = 0; b < 4; ++b) bytes[off + 4 * i + b] = char((u >> (8 * b)) & 0xff);
  }
  return write_file_atomic(path, bytes);
}

Expected<RetrievalIndex> read_retrieval_index(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  const std::string& b = *bytes;
  auto bad = [&](const std::string& what) { return Error(ErrorKind::Format, path + ": not a retrieval index: " + what); };
  if (b.size() < 12 || std::memcmp(b.data(), kMagic, 8) != 0) return bad("bad magic (expected PCRIDX01)");
  const auto* u = reinterpret_cast<const unsigned char*>(b.data());
  const uint32_t len = uint32_t(u[8]) | uint32_t(u[9]) << 8 | uint32_t(u[10]) << 16 | uint32_t(u[11]) << 24;
  if (len > b.size() - 12) return bad("header length " + std::to_string(len) + " past the end of the file");
  nlohmann::json h;
  try {
    h = nlohmann::json::parse(b.substr(12, len));
  } catch (const std::exception& e) {
    return bad(std::string("header: ") + e.what());
  }
  RetrievalIndex index;
  try {
    if (h.at("format").get<std::string>() != kFormat) return bad("format is not " + std::string(kFormat));
    if (h.at("version").get<int>() != kVersion) return bad("unsupported version " + h.at("version").dump());
    index.dim = h.at("dim").get<int>();
    const size_t count = h.at("count").get<size_t>();
    index.weights_fingerprint = h.at("weights_fingerprint").get<std::string>();
    index.variations_fingerprint = h.at("variations_fingerprint").get<std::string>();
    const auto& names = h.at("template");
    const auto& var = h.at("variation");
    const auto& turns = h.at("quarter_turns");
    if (index.dim <= 0 || index.dim > 4096) return bad("embedding size " + std::to_string(index.dim));
    if (names.size() != count || var.size() != count || turns.size() != count) return bad("entry table sizes differ from count");
    const size_t off = 12 + size_t(len);
    if (count > (b.size() - off) / 4 / size_t(index.dim) || b.size() - off != count * size_t(index.dim) * 4)
      return bad("expected " + std::to_string(count) + " x " + std::to_string(index.dim) + " float32 embeddings, file has " +
                 std::to_string(b.size() - off) + " bytes after the header");
    index.entries.resize(count);
    for (size_t i = 0; i < count; ++i) {
      index.entries[i] = {names[i].get<std::string>(), var[i].get<int>(), turns[i].get<int>()};
      if (index.entries[i].quarter_turns < 0 || index.entries[i].quarter_turns > 3) return bad("quarter turns out of range");
    }
    index.embeddings.resize(count * size_t(index.dim));
    for (size_t i = 0; i < index.embeddings.size(); ++i) {
      const unsigned char* p = u + off + 4 * i;
      const uint32_t w = uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
      std::memcpy(&index.embeddings[i], &w, 4);
      if (!std::isfinite(index.embeddings[i])) return bad("embedding " + std::to_string(i / size_t(index.dim)) + " is not finite");
    }
  } catch (const std::exception& e) {
    return bad(std::string("header: ") + e.what());
  }
  return index;
}

std::vector<RetrievalHit> nearest_entries(const RetrievalIndex& index, const std::vector<float>& query, int k) {
  std::vector<RetrievalHit> hits;
  if (int(query.size()) != index.dim || k <= 0) return hits;
  hits.reserve(index.entries.size());
  for (size_t i = 0; i < index.entries.size(); ++i) {
    const float* e = index.embedding(i);
    double d = 0;
    for (int j = 0; j < index.dim; ++j) {
      const double t = double(e[j]) - double(query[size_t(j)]);
      d += t * t;
    }
    hits.push_back({int(i), std::sqrt(d)});
  }
  const size_t kk = std::min(hits.size(), size_t(k));
  std::partial_sort(hits.begin(), hits.begin() + long(kk), hits.end(), [](const RetrievalHit& a, const RetrievalHit& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.entry < b.entry);
  });
  hits.resize(kk);
  return hits;
}

}  // namespace prismcad
