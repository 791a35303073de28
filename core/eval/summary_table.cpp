// Markdown summary tables of evaluation records: see summary_table.h.
#include "core/eval/summary_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "core/eval/results_file.h"

namespace prismcad {

SampleStats sample_stats(std::vector<double> v) {
  SampleStats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / double(v.size() - 1));
  }
  const size_t m = v.size() / 2;
  s.median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  return s;
}

namespace {

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

std::string mean_sd(const SampleStats& s, int digits) {
  if (s.n == 0) return "–";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f", digits, s.mean, digits, s.sd);
  return buf;
}

std::string median(const SampleStats& s, int digits) {
  if (s.n == 0) return "–";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, s.median);
  return buf;
}

std::string radius_label(double r) { return "round " + fmt("%g", std::round(r * 1e6) / 1e6 + 0.0); }

struct Group {
  std::string name;
  std::vector<const EvalRecord*> lines;
};

std::vector<Group> make_groups(const std::vector<EvalRecord>& recs) {
  std::vector<Group> groups;
  Group all{"all", {}};
  std::map<std::string, Group> by_source;
  std::map<double, Group> by_round;
  Group subset{"axis-aligned, ≤ 3 extrusions", {}};
  for (const EvalRecord& r : recs) {
    all.lines.push_back(&r);
    Group& s = by_source[r.source];
    s.name = r.source.empty() ? "(unknown source)" : r.source;
    s.lines.push_back(&r);
    const double key = std::round(r.round * 1e6) / 1e6 + 0.0;
    Group& g = by_round[key];
    g.name = radius_label(key);
    g.lines.push_back(&r);
    if (r.subset) subset.lines.push_back(&r);
  }
  groups.push_back(std::move(all));
  if (by_source.size() > 1)
    for (auto& [k, g] : by_source) groups.push_back(std::move(g));
  if (by_round.size() > 1)
    for (auto& [k, g] : by_round) groups.push_back(std::move(g));
  if (!subset.lines.empty()) groups.push_back(std::move(subset));
  return groups;
}

SampleStats stats_of(const Group& g, const std::function<bool(const EvalRecord&, double*)>& get) {
  std::vector<double> v;
  for (const EvalRecord* r : g.lines) {
    double x = 0;
    if (get(*r, &x)) v.push_back(x);
  }
  return sample_stats(std::move(v));
}

}  // namespace

std::string summary_markdown(const std::vector<EvalRecord>& input, const SummaryOptions& opt) {
  const std::vector<EvalRecord> recs = dedup_sorted(input);
  const std::vector<Group> groups = make_groups(recs);
  const int d = opt.digits;
  std::string out = "### " + opt.title + "\n\n";
  out += "| set | inputs | input errors | valid | CAD IoU | CAD IoU median | voxel IoU | voxel IoU median | "
         "Chamfer | Chamfer median |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Group& g : groups) {
    size_t failed = 0, valid = 0;
    for (const EvalRecord* r : g.lines) {
      failed += r->input_failed();
      valid += r->valid;
    }
    const size_t attempted = g.lines.size() - failed;
    const SampleStats cad = stats_of(g, [](const EvalRecord& r, double* x) {
      if (!r.valid || !r.cad_iou) return false;
      *x = *r.cad_iou;
      return true;
    });
    const SampleStats vox = stats_of(g, [](const EvalRecord& r, double* x) {
      if (!r.voxel_iou) return false;
      *x = *r.voxel_iou;
      return true;
    });
    const SampleStats ch = stats_of(g, [](const EvalRecord& r, double* x) {
      if (!r.valid || !r.chamfer) return false;
      *x = *r.chamfer;
      return true;
    });
    char counts[128];
    std::snprintf(counts, sizeof counts, "| %zu | %zu | %s |", g.lines.size(), failed,
                  attempted ? (fmt("%.1f%%", 100.0 * double(valid) / double(attempted)) + " (" + std::to_string(valid) +
                               ")").c_str()
                            : "–");
    out += "| " + g.name + " " + counts + " " + mean_sd(cad, d) + " | " + median(cad, d) + " | " + mean_sd(vox, d) +
           " | " + median(vox, d) + " | " + mean_sd(ch, d + 1) + " | " + median(ch, d + 1) + " |\n";
  }

  // Why lines failed, by stage, most frequent first within each stage.
  std::map<std::string, size_t> failures;
  for (const EvalRecord& r : recs)
    if (!r.stage.empty()) ++failures[r.stage];
  if (!failures.empty()) {
    out += "\nFailures by stage:";
    bool first = true;
    for (const auto& [stage, n] : failures) {
      out += std::string(first ? " " : ", ") + stage + " " + std::to_string(n);
      first = false;
    }
    out += "\n";
  }

  // Timings: measured, so they differ between runs; kept apart from the quality table.
  static const std::vector<std::pair<std::string, std::string>> stages = {
      {"load", "load"}, {"network", "network"}, {"loops", "loops"}, {"retrieval", "retrieval"},
      {"fit", "fit"},   {"refine", "refine"},   {"cad", "CAD"},         {"score", "score"}};
  out += "\n#### " + std::string(kTimingHeading) + "\n\n";
  out += "| set | solids | seconds | seconds median |";
  for (const auto& s : stages) out += " " + s.second + " ms |";
  out += "\n|---|---:|---:|---:|";
  for (size_t i = 0; i < stages.size(); ++i) out += "---:|";
  out += "\n";
  for (const Group& g : groups) {
    auto reconstructed = [](const EvalRecord& r) { return !r.input_failed(); };
    const SampleStats sec = stats_of(g, [&](const EvalRecord& r, double* x) {
      if (!reconstructed(r)) return false;
      *x = r.seconds;
      return true;
    });
    out += "| " + g.name + " | " + std::to_string(sec.n) + " | " + mean_sd(sec, 2) + " | " + median(sec, 2) + " |";
    for (const auto& s : stages) {
      const SampleStats st = stats_of(g, [&](const EvalRecord& r, double* x) {
        auto it = r.timings_ms.find(s.first);
        if (!reconstructed(r) || it == r.timings_ms.end()) return false;
        *x = it->second;
        return true;
      });
      out += " " + (st.n ? fmt("%.0f", st.mean) : std::string("–")) + " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace prismcad
