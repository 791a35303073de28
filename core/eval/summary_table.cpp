// Markdown summary tables of evaluation records: see summary_table.h.
#include "core/eval/summary_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "core/eval/eval_rotation.h"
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
  Group turned{"turned (--rotate)", {}}, unturned{"not turned", {}};
  for (const EvalRecord& r : recs) {
    all.lines.push_back(&r);
    (r.rotate ? turned : unturned).lines.push_back(&r);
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
  if (!turned.lines.empty() && !unturned.lines.empty()) {
    groups.push_back(std::move(unturned));
    groups.push_back(std::move(turned));
  }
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


std::string x1000(const SampleStats& s, bool use_median) {
  if (s.n == 0) return "–";
  return fmt("%.3f", 1000.0 * (use_median ? s.median : s.mean));
}

bool solid_truth(const EvalRecord& r) {
  const std::string g = r.ground_truth.empty() ? ground_truth_of_source(r.source) : r.ground_truth;
  return g == "solid";
}

// The metrics the field reports (exact IoU, CD, IR) and the failures by cause: see summary_table.h.
std::string comparable_tables(const std::vector<Group>& groups, int d) {
  std::string out = "\n#### Exact IoU, CD and invalid ratio\n\n";
  out += "| set | inputs | valid solids | IR | IR without rounded away | exact IoU (valid) | exact IoU median | "
         "exact IoU (failures as 0) | CD median x10³ | CD mean x10³ | CD against | voxel CAD IoU |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n";
  for (const Group& g : groups) {
    size_t valid = 0, rounded = 0, solid_lines = 0;
    std::vector<double> exact_valid, exact_all;
    std::map<std::string, size_t> refs;
    for (const EvalRecord* r : g.lines) {
      valid += r->valid;
      rounded += !r->valid && failure_cause(*r) == "rounded_away";
      if (r->valid && r->cd && !r->cd_reference.empty()) ++refs[r->cd_reference];
      if (!solid_truth(*r)) continue;
      ++solid_lines;
      if (r->valid && r->exact_iou) {
        exact_valid.push_back(*r->exact_iou);
        exact_all.push_back(*r->exact_iou);
      } else if (!r->valid) {
        exact_all.push_back(0.0);
      }  // a valid solid whose Booleans failed has no exact IoU either way (counted below)
    }
    const size_t n = g.lines.size();
    const std::string ir = n ? fmt("%.1f%%", 100.0 * double(n - valid) / double(n)) : "–";
    const size_t n2 = n - rounded;
    const std::string ir2 = n2 ? fmt("%.1f%%", 100.0 * double(n2 - valid) / double(n2)) : "–";
    const SampleStats ev = sample_stats(exact_valid), ea = sample_stats(exact_all);
    const SampleStats cd = stats_of(g, [](const EvalRecord& r, double* x) {
      if (!r.valid || !r.cd) return false;
      *x = *r.cd;
      return true;
    });
    const SampleStats cad = stats_of(g, [](const EvalRecord& r, double* x) {
      if (!r.valid || !r.cad_iou) return false;
      *x = *r.cad_iou;
      return true;
    });
    std::string against;
    for (const auto& [ref, k] : refs) {
      const std::string name = ref == "marching_cubes" ? "marching cubes of the target" : ref == "solid" ? "solid" : ref;
      against += (against.empty() ? "" : ", ") + name + (refs.size() > 1 ? " " + std::to_string(k) : std::string());
    }
    if (against.empty()) against = "–";
    out += "| " + g.name + " | " + std::to_string(n) + " | " + std::to_string(valid) + " | " + ir + " | " + ir2 + " | ";
    if (solid_lines == 0)
      out += "no solid ground truth | no solid ground truth | no solid ground truth | ";
    else
      out += mean_sd(ev, d) + " | " + median(ev, d) + " | " + mean_sd(ea, d) + " | ";
    out += x1000(cd, true) + " | " + x1000(cd, false) + " | " + against + " | " + mean_sd(cad, d) + " |\n";
  }

  out += "\n#### Lines without a valid solid, by cause\n\n";
  out += "| set | no valid solid | load | vanishes at 64³ | rounded away | network | fit | CAD | timeout | internal | "
         "score failed | exact IoU failed |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Group& g : groups) {
    std::map<std::string, size_t> by;
    size_t invalid = 0, score = 0, exact_failed = 0;
    for (const EvalRecord* r : g.lines) {
      if (!r->valid) {
        ++invalid;
        ++by[failure_cause(*r)];
      }
      score += r->valid && r->stage == "score";
      exact_failed += r->valid && !r->exact_error.empty();
    }
    out += "| " + g.name + " | " + std::to_string(invalid) + " |";
    for (const char* c : {"load", "voxelization", "rounded_away", "network", "fit", "cad", "timeout", "internal"})
      out += " " + std::to_string(by[c]) + " |";
    out += " " + std::to_string(score) + " | " + std::to_string(exact_failed) + " |\n";
  }
  return out;
}

// "k / n (p %)", or "–" for n = 0.
std::string share(long k, long n) {
  if (n <= 0) return "–";
  return std::to_string(k) + " / " + std::to_string(n) + " (" + fmt("%.1f%%", 100.0 * double(k) / double(n)) + ")";
}

// The design-intent score per group (intent_score.h): see summary_table.h.
std::string intent_table(const std::vector<Group>& groups) {
  bool any = false;
  for (const Group& g : groups)
    for (const EvalRecord* r : g.lines) any = any || r->intent.has_value();
  if (!any) return {};
  std::string out = "\n#### Design intent\n\n";
  out += "| set | parts scored | circles found | circles, parts with ≤ 8 | cylindrical faces found | extrusion count right | "
         "multi-extrusion parts multi | through-hole count right | equal pairs kept | "
         "circles missed (≤ 8): off / other shape / no loop / no solid |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Group& g : groups) {
    long parts = 0, c = 0, cn = 0, sc = 0, scn = 0, cy = 0, cyn = 0, ex = 0, multi = 0, multi_n = 0, holes = 0, holes_n = 0,
         eq = 0, eqn = 0, m_off = 0, m_shape = 0, m_none = 0, m_fail = 0;
    for (const EvalRecord* r : g.lines) {
      if (!r->intent) continue;
      const IntentScore& s = *r->intent;
      ++parts;
      c += s.circles;
      cn += s.gt_circles;
      if (s.gt_circles <= 8) {
        sc += s.circles;
        scn += s.gt_circles;
        m_off += s.missed_off;
        m_shape += s.missed_shape;
        m_none += s.missed_none;
        m_fail += s.gt_circles - s.circles - s.missed_off - s.missed_shape - s.missed_none;
      }
      cy += s.cylinders;
      cyn += s.gt_cylinders;
      ex += s.extrusions && *s.extrusions == s.gt_extrusions;
      if (s.gt_extrusions > 1) {
        ++multi_n;
        multi += s.extrusions && *s.extrusions > 1;
      }
      if (s.gt_holes) {
        ++holes_n;
        holes += s.holes && *s.holes == *s.gt_holes;
      }
      eq += s.equal_pairs;
      eqn += s.gt_equal_pairs;
    }
    if (parts == 0) continue;
    out += "| " + g.name + " | " + std::to_string(parts) + " | " + share(c, cn) + " | " + share(sc, scn) + " | " + share(cy, cyn) +
           " | " + share(ex, parts) + " | " + share(multi, multi_n) + " | " + share(holes, holes_n) + " | " + share(eq, eqn) + " | " +
           std::to_string(m_off) + " / " + std::to_string(m_shape) + " / " + std::to_string(m_none) + " / " + std::to_string(m_fail) +
           " |\n";
  }
  out += "\nShares over the parts whose ground truth has curves; lines without a valid solid count as misses.\n";
  return out;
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

  out += comparable_tables(groups, d);
  out += intent_table(groups);
  out += rotation_summary_markdown(recs, d);  // empty unless some lines were turned (--rotate)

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
