#include "core/sketch/solver.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace prismcad {

const char* solve_status_name(SolveStatus s) {
  switch (s) {
    case SolveStatus::Ok: return "ok";
    case SolveStatus::Inconsistent: return "inconsistent";
    case SolveStatus::DidNotConverge: return "did not converge";
    case SolveStatus::TooManyUnknowns: return "too many unknowns";
    case SolveStatus::Redundant: return "redundant";
  }
  return "unknown";
}

std::string SolveReport::describe(const Sketch& s) const {
  std::ostringstream os;
  os << solve_status_name(status) << ", " << dof << " DOF";
  if (!failed.empty()) {
    os << "; failing constraints:";
    for (ConstraintId id : failed) {
      os << " " << id.v;
      if (id.v >= 0 && size_t(id.v) < s.constraints.size()) {
        const Constraint& c = s.constraints[size_t(id.v)];
        os << " (" << constraint_kind_name(c.kind);
        for (const auto& r : c.refs) os << " " << s.entity_name(r);
        if (!c.dimension.empty()) os << " = " << c.dimension;
        os << ")";
      }
    }
  }
  return os.str();
}

Expected<SolveReport> solve_sketch(Sketch& s, const SolveOptions& opt) {
  auto solver = SketchSolver::create(s, opt);
  if (!solver) return solver.error();
  return solver->solve(s);
}

Expected<Sketch> instantiate_template(const Sketch& tmpl, const std::vector<std::pair<std::string, double>>& values,
                                      const SolveOptions& opt) {
  Sketch target = tmpl;
  for (const auto& [name, v] : values)
    if (auto st = target.set_dimension(name, v); !st) return st.error();
  // Continuation: move the dimensions towards their targets in steps no larger than one flood step,
  // solving after each, so the solution stays on the template's branch (arcs keep their side, corners
  // their turn).
  int steps = 1;
  for (size_t i = 0; i < tmpl.dimensions.size(); ++i) {
    const Dimension& d = tmpl.dimensions[i];
    double step = d.step > 0 ? d.step : (d.max - d.min) / 20.0;
    if (step > 0) steps = std::max(steps, int(std::ceil(std::fabs(target.dimensions[i].value - d.value) / step)));
  }
  steps = std::min(steps, 64);
  Sketch s = tmpl;
  auto solver = SketchSolver::create(s, opt);
  if (!solver) return solver.error();
  for (int k = 1; k <= steps; ++k) {
    double t = double(k) / steps;
    for (size_t i = 0; i < s.dimensions.size(); ++i)
      s.dimensions[i].value = tmpl.dimensions[i].value + t * (target.dimensions[i].value - tmpl.dimensions[i].value);
    SolveReport rep = solver->solve(s);
    if (!rep.solved())
      return Error(ErrorKind::Solver, "template '" + tmpl.name + "' cannot be solved with these values: " + rep.describe(s));
  }
  return s;
}

}  // namespace prismcad
