#pragma once
// Build with repair: when build_solid fails (a Boolean error, a face that cannot be made) or gives an
// invalid solid, the paper's first failure mode is usually the cause (loops that touch or intersect).
// This retries within a budget: (1) the model as given; (2) loop repair (model_repair.h: drop
// degenerate loops, shrink touching holes, drop holes that cannot be cleared), with the clearance
// grown by `clearance_growth` at each further attempt; (3) plane and concentric-circle snapping. The
// report lists every attempt and every change. Trying the next fitted candidate of a loop, or the
// next-ranked head, is the inference pipeline's part (it owns the candidates).

#include <string>
#include <vector>

#include "core/cad/cad_solid.h"
#include "core/model/model_repair.h"

namespace prismcad {

struct RepairBuildOptions {
  CadBuildOptions build;
  LoopRepairOptions loops;
  SnapOptions snap;
  int max_attempts = 4;           ///< builds in all, the first (unrepaired) included
  double clearance_growth = 4.0;  ///< loop clearance multiplier per further loop-repair attempt
};

struct RepairedBuild {
  CadSolid solid;                     ///< the valid solid
  ParametricModel model;              ///< the model it was built from (repaired copy)
  RepairReport report;                ///< every change made to the model
  std::vector<std::string> attempts;  ///< one line per build: "attempt 1: booleans: ... failed"
  bool repaired() const { return !report.actions.empty(); }
  std::string describe() const;       ///< attempts and actions, one per line
};

/// Builds `m`, repairing as above. Error (Geometry) when no attempt gives a valid solid; its message
/// lists the attempts and the changes tried.
Expected<RepairedBuild> build_solid_repaired(const ParametricModel& m, const RepairBuildOptions& opt = {});

}  // namespace prismcad
