// Seeded rotations and the alignment's angular error: see eval_rotation.h.
#include "core/eval/eval_rotation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>

namespace prismcad {

Mat3d seeded_rotation(uint64_t seed, const std::string& name) {
  const std::string key = std::filesystem::path(name).filename().string();
  uint64_t h = 1469598103934665603ull;  // FNV-1a: the same on every platform, unlike std::hash
  for (unsigned char ch : key) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  std::mt19937_64 rng(h ^ (seed * 0x9E3779B97F4A7C15ull));
  // Uniform doubles in [0, 1) from the raw 64-bit draws (std::uniform_real_distribution's algorithm
  // is not specified exactly, so the rotation would differ between standard libraries).
  auto uniform = [&] { return double(rng() >> 11) * (1.0 / 9007199254740992.0); };
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double u1 = uniform(), u2 = uniform(), u3 = uniform();
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  const double x = a * std::sin(kTwoPi * u2), y = a * std::cos(kTwoPi * u2);
  const double z = b * std::sin(kTwoPi * u3), w = b * std::cos(kTwoPi * u3);
  return Mat3d::from_rows({1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                          {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                          {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)});
}

const std::array<Mat3d, 24>& box_symmetries() {
  static const std::array<Mat3d, 24> all = [] {
    std::array<Mat3d, 24> out{};
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    size_t n = 0;
    for (const auto& p : perms)
      for (int signs = 0; signs < 8; ++signs) {
        Mat3d m;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) m(r, c) = 0;
        for (int r = 0; r < 3; ++r) m(r, p[r]) = (signs >> r & 1) ? -1.0 : 1.0;
        if (m.determinant() > 0) out[n++] = m;
      }
    return out;
  }();
  return all;
}

double frame_error_degrees(const Mat3d& found, const Mat3d& turn) {
  const Mat3d q = found * turn;
  double best = 1e9;
  for (const Mat3d& s : box_symmetries()) best = std::min(best, rotation_angle(s.transposed() * q));
  return best * 180.0 / 3.14159265358979323846;
}

namespace {

std::string num(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Nearest-rank percentile (p in (0, 100]).
double percentile_of(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  size_t rank = size_t(std::ceil(p / 100.0 * double(v.size())));
  rank = std::max<size_t>(1, std::min(rank, v.size()));
  return v[rank - 1];
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / double(v.size());
}

std::string error_cells(const std::vector<double>& e) {
  if (e.empty()) return "– | – | –";
  size_t within = 0;
  for (double x : e) within += x <= 1.0;
  return num("%.2f°", median_of(e)) + " | " + num("%.2f°", percentile_of(e, 90)) + " | " +
         num("%.1f%%", 100.0 * double(within) / double(e.size()));
}

}  // namespace

std::string rotation_summary_markdown(const std::vector<EvalRecord>& records, int digits) {
  std::map<std::string, const EvalRecord*> unturned;
  std::map<uint64_t, std::vector<const EvalRecord*>> by_seed;
  for (const EvalRecord& r : records) {
    if (r.rotate)
      by_seed[*r.rotate].push_back(&r);
    else
      unturned[record_key(r.input, r.round)] = &r;
  }
  if (by_seed.empty()) return {};
  const std::string f = "%." + std::to_string(digits) + "f";
  std::string out = "\n#### Turned inputs (--rotate)\n\n";
  out += "Exact IoU over the lines with both a turned and an unturned result (a line without a valid solid counts as 0 "
         "in the mean; the median is over valid solids). Angular error of the frame found, modulo the box frame's "
         "symmetries: over the box frames (axis-aligned ground truth, all three axes found from the part) and over all "
         "turned lines (a part with one axis found, a cylinder, may turn freely about it: its error there is no error).\n\n";
  out += "| seed | turned lines | paired | exact IoU turned | median | exact IoU unturned | median | "
         "box frames | error median | p90 | ≤ 1° | error median (all) | p90 | ≤ 1° |\n";
  out += "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [seed, lines] : by_seed) {
    std::vector<double> turned0, unturned0, turned_valid, unturned_valid, err_aligned, err_all;
    for (const EvalRecord* r : lines) {
      if (r->align_error) {
        err_all.push_back(*r->align_error);
        if (r->gt_axis_aligned.value_or(false) && r->align_axes.value_or(3) == 3) err_aligned.push_back(*r->align_error);
      }
      auto u = unturned.find(record_key(r->input, r->round));
      if (u == unturned.end()) continue;
      const EvalRecord& b = *u->second;
      turned0.push_back(r->valid && r->exact_iou ? *r->exact_iou : 0.0);
      unturned0.push_back(b.valid && b.exact_iou ? *b.exact_iou : 0.0);
      if (r->valid && r->exact_iou) turned_valid.push_back(*r->exact_iou);
      if (b.valid && b.exact_iou) unturned_valid.push_back(*b.exact_iou);
    }
    auto cell = [&](const std::vector<double>& v, bool median) {
      return v.empty() ? std::string("–") : num(f.c_str(), median ? median_of(v) : mean_of(v));
    };
    out += "| " + std::to_string(seed) + " | " + std::to_string(lines.size()) + " | " + std::to_string(turned0.size()) +
           " | " + cell(turned0, false) + " | " + cell(turned_valid, true) + " | " + cell(unturned0, false) + " | " +
           cell(unturned_valid, true) + " | " + std::to_string(err_aligned.size()) + " | " + error_cells(err_aligned) + " | " +
           error_cells(err_all) + " |\n";
  }
  return out;
}

}  // namespace prismcad
