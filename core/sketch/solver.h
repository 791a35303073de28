#pragma once
// Constraint solving of a Sketch with SolveSpace's libslvs (the adapter is solver_slvs.cpp, the only
// file that includes slvs.h).
//
// The sketch's current point positions and circle radii are the starting guess, so changing one
// dimension and solving again starts from the previous solution (warm start): a dragged slider moves
// the sketch smoothly instead of jumping between solution branches. SketchSolver keeps the translated
// system so that repeated solves of one sketch skip the translation.
//
// libslvs keeps global state (its entity/parameter tables), so every call into it is serialised by one
// process-wide lock inside solver_slvs.cpp.
//
// Cost: libslvs rebuilds and differentiates its equations symbolically at every call, so a solve costs
// 20 us (rectangle) to a few ms (four tangent fillets); see tests/bench/bench_sketch.cpp. The adapter
// writes line-arc tangency and angles between lines sharing a vertex with workplane-only constraints,
// which libslvs handles several times (angles: ~40x) faster than its 3D forms.

#include <memory>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/sketch/sketch.h"

namespace prismcad {

/// Outcome of a solve. Values are fixed (they may be logged or stored).
enum class SolveStatus : int {
  Ok = 0,
  Inconsistent = 1,     ///< the constraints contradict each other
  DidNotConverge = 2,   ///< Newton iterations failed (often: a dimension out of reach)
  TooManyUnknowns = 3,  ///< libslvs's size limit
  Redundant = 4,        ///< solved, but some constraints are redundant (libslvs reports INCONSISTENT)
};
const char* solve_status_name(SolveStatus s);

struct SolveOptions {
  bool anchor = true;        ///< hold the sketch's anchor point fixed (removes the 2 translation DOF)
  bool find_failed = true;   ///< on failure, ask libslvs which constraints are at fault (n times slower)
  double residual_tolerance = 1e-7;  ///< max relative residual accepted as solved (constraint_eval.h)
};

struct SolveReport {
  SolveStatus status = SolveStatus::Ok;
  int dof = 0;                        ///< degrees of freedom left (libslvs's count)
  std::vector<ConstraintId> failed;   ///< constraints libslvs blames (find_failed), else empty
  double max_residual = 0.0;          ///< max relative residual after the solve
  bool solved() const { return status == SolveStatus::Ok; }
  /// One line: "ok, 0 DOF" or "inconsistent: constraints 3 (tangent a0 l1), 5 (...)".
  std::string describe(const Sketch& s) const;
};

/// A sketch translated for libslvs once, solved many times. One instance is not to be shared between
/// threads (solve() updates its parameter table); separate instances may solve concurrently. The topology (entities, constraints) of the
/// sketch passed to solve() must be the one it was created from; positions and dimension values may
/// differ (they are read at every solve).
class SketchSolver {
 public:
  /// Error (Format) when the sketch does not validate, or uses a combination libslvs cannot express
  /// (a tangent between curves that share no endpoint).
  static Expected<SketchSolver> create(const Sketch& s, const SolveOptions& opt = {});
  SketchSolver(SketchSolver&&) noexcept;
  SketchSolver& operator=(SketchSolver&&) noexcept;
  ~SketchSolver();

  /// Solves from the current geometry of `s`. On success (Ok or Redundant with zero residual) the
  /// solution is written into `s`; on failure `s` is left unchanged.
  SolveReport solve(Sketch& s);

 private:
  struct Impl;
  explicit SketchSolver(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// One-shot solve of `s` in place (see SketchSolver::solve).
Expected<SolveReport> solve_sketch(Sketch& s, const SolveOptions& opt = {});

/// Copy of template `tmpl` with the given dimension values applied (each checked against its range),
/// solved. Error (InvalidValue) for an unknown name or a value out of range; Error (Solver) when the
/// sketch cannot be solved, naming the template and the failing constraints.
Expected<Sketch> instantiate_template(const Sketch& tmpl, const std::vector<std::pair<std::string, double>>& values,
                                      const SolveOptions& opt = {});

}  // namespace prismcad
