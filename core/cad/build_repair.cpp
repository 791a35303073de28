// Build with repair. See build_repair.h.

#include "core/cad/build_repair.h"

namespace prismcad {

std::string RepairedBuild::describe() const {
  std::string s;
  for (const std::string& a : attempts) s += a + "\n";
  for (const RepairAction& a : report.actions) s += "  " + a.what + "\n";
  return s;
}

namespace {

void absorb(RepairReport& into, const RepairReport& r) {
  into.actions.insert(into.actions.end(), r.actions.begin(), r.actions.end());
  into.tries += r.tries;
  into.clean = r.clean;
  into.remaining = r.remaining;
}

}  // namespace

Expected<RepairedBuild> build_solid_repaired(const ParametricModel& m, const RepairBuildOptions& opt) {
  RepairedBuild out;
  out.model = m;
  LoopRepairOptions loops = opt.loops;
  bool snapped = false;
  for (int attempt = 1; attempt <= std::max(1, opt.max_attempts); ++attempt) {
    const std::string tag = "attempt " + std::to_string(attempt);
    if (attempt > 1) {
      // Loop repair first; once it changes nothing more, snapping.
      RepairReport r = repair_model_loops(out.model, loops);
      loops.clearance *= opt.clearance_growth;
      if (r.actions.empty() && !snapped) {
        RepairReport p = snap_planes(out.model, opt.snap);
        RepairReport c = snap_concentric_circles(out.model, opt.snap);
        absorb(r, p);
        absorb(r, c);
        snapped = true;
      }
      if (r.actions.empty()) {
        out.attempts.push_back(tag + ": no further repair applies");
        break;
      }
      out.attempts.push_back(tag + ": " + std::to_string(r.actions.size()) + " changes");
      absorb(out.report, r);
    }
    Expected<CadSolid> s = build_solid(out.model, opt.build);
    if (!s) {
      out.attempts.push_back(tag + ": build failed: " + s.error().message);
      continue;
    }
    if (!s->validity().valid) {
      out.attempts.push_back(tag + ": invalid solid: " + s->validity().failed_check);
      continue;
    }
    out.attempts.push_back(tag + ": valid solid, volume " + std::to_string(s->volume()));
    out.solid = *s;
    return out;
  }
  std::string msg = "no valid solid after " + std::to_string(out.attempts.size()) + " steps:\n" + out.describe();
  while (!msg.empty() && msg.back() == '\n') msg.pop_back();
  return Error(ErrorKind::Geometry, msg);
}

}  // namespace prismcad
