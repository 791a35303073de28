// The libslvs adapter: the only file that includes slvs.h.
//
// Translation: one 3D workplane (the xy plane, group 1, never solved); every sketch point is a
// POINT_IN_2D on it with two parameters (group 2, solved; the anchor point's parameters go in group 1
// so it stays put); lines, arcs and circles are entities on the workplane sharing those points; each
// Constraint becomes one Slvs_Constraint whose handle is its index + 1, so failed handles map back.
//
// Locking: libslvs solves through process-wide static tables (SolveSpace's SK and SYS objects in
// lib.cpp), so two threads calling Slvs_Solve at once corrupt each other. A single function-local static
// mutex below guards every call; it is the one piece of process-wide state in prismcad, and it exists
// only because the library has it too.

#include <cstring>  // slvs.h uses memset without including it
#include <slvs.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/sketch/constraint_eval.h"
#include "core/sketch/solver.h"

namespace prismcad {

namespace {
std::mutex& slvs_mutex() {
  static std::mutex m;
  return m;
}

constexpr Slvs_hGroup kFixed = 1;
constexpr Slvs_hGroup kSolved = 2;
constexpr Slvs_hEntity kWorkplane = 3;
constexpr Slvs_hEntity kNormal = 2;

double signed_line_distance(Vec2d p, Vec2d a, Vec2d b) { return cross(b - a, p - a) / norm(b - a); }
}  // namespace

struct SketchSolver::Impl {
  SolveOptions opt;
  std::vector<Slvs_Param> params;
  std::vector<Slvs_Entity> entities;
  std::vector<Slvs_Constraint> constraints;
  std::vector<Slvs_hConstraint> failed;
  std::vector<size_t> point_param;   // index into params of u (v follows) for each point
  std::vector<size_t> circle_param;  // index into params of each circle's radius
  std::vector<Slvs_hEntity> point_h, line_h, arc_h, circle_h;
  // For each constraint: how valA is computed from the sketch at solve time.
  enum class ValueRule { None, Plain, Diameter, SignedLineDistance, AngleChord };
  std::vector<ValueRule> rules;
  std::vector<int> owner;  // for each Slvs constraint: index of the sketch constraint it comes from
  // Line-arc tangency written with workplane-only constraints (see below): per hidden point, the index
  // of its u parameter and the points it mirrors: far end `a` of the line about the spoke t -> centre.
  struct Mirror {
    size_t param;
    PointId a, t, centre;
  };
  std::vector<Mirror> mirrors;
  // Angle between two lines sharing a vertex v, written with workplane-only constraints: hidden points
  // h0, h1 on the two lines at distance rho from v; |h0 - h1| = 2 rho sin(phi / 2), phi the angle between
  // the rays from v (the dimension, or 180 degrees minus it when one line points into v).
  struct AngleRays {
    size_t param0, param1;  // u parameter of h0 and of h1
    PointId v, far0, far1;
    double rho;
    bool supplementary;
  };
  std::vector<AngleRays> angles;
  std::vector<int> angle_of;  // for each Slvs constraint with rule AngleChord: index into `angles`
  size_t n_points = 0, n_lines = 0, n_arcs = 0, n_circles = 0, n_constraints = 0;
};

SketchSolver::SketchSolver(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SketchSolver::SketchSolver(SketchSolver&&) noexcept = default;
SketchSolver& SketchSolver::operator=(SketchSolver&&) noexcept = default;
SketchSolver::~SketchSolver() = default;

Expected<SketchSolver> SketchSolver::create(const Sketch& s, const SolveOptions& opt) {
  if (auto st = s.validate(); !st) return st.error();
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.opt = opt;
  Slvs_hParam next_param = 1;
  Slvs_hEntity next_entity = 10;
  auto add_param = [&](Slvs_hGroup g, double v) {
    m.params.push_back(Slvs_MakeParam(next_param++, g, v));
    return m.params.back().h;
  };
  // Workplane: origin (0,0,0), normal = identity quaternion (xy plane).
  Slvs_hParam ox = add_param(kFixed, 0), oy = add_param(kFixed, 0), oz = add_param(kFixed, 0);
  m.entities.push_back(Slvs_MakePoint3d(1, kFixed, ox, oy, oz));
  Slvs_hParam qw = add_param(kFixed, 1), qx = add_param(kFixed, 0), qy = add_param(kFixed, 0), qz = add_param(kFixed, 0);
  m.entities.push_back(Slvs_MakeNormal3d(kNormal, kFixed, qw, qx, qy, qz));
  m.entities.push_back(Slvs_MakeWorkplane(kWorkplane, kFixed, 1, kNormal));

  PointId anchor = s.anchor.valid() ? s.anchor : PointId(0);
  for (size_t i = 0; i < s.points.size(); ++i) {
    Slvs_hGroup g = opt.anchor && int32_t(i) == anchor.v ? kFixed : kSolved;
    m.point_param.push_back(m.params.size());
    Slvs_hParam u = add_param(g, s.points[i].p.x), v = add_param(g, s.points[i].p.y);
    m.entities.push_back(Slvs_MakePoint2d(next_entity, kSolved, kWorkplane, u, v));
    m.point_h.push_back(next_entity++);
  }
  for (const auto& l : s.lines) {
    m.entities.push_back(Slvs_MakeLineSegment(next_entity, kSolved, kWorkplane, m.point_h[size_t(l.a.v)], m.point_h[size_t(l.b.v)]));
    m.line_h.push_back(next_entity++);
  }
  for (const auto& a : s.arcs) {
    m.entities.push_back(Slvs_MakeArcOfCircle(next_entity, kSolved, kWorkplane, kNormal, m.point_h[size_t(a.center.v)],
                                              m.point_h[size_t(a.start.v)], m.point_h[size_t(a.end.v)]));
    m.arc_h.push_back(next_entity++);
  }
  for (const auto& c : s.circles) {
    m.circle_param.push_back(m.params.size());
    Slvs_hParam r = add_param(kSolved, c.radius);
    m.entities.push_back(Slvs_MakeDistance(next_entity, kSolved, kWorkplane, r));
    Slvs_hEntity dist = next_entity++;
    m.entities.push_back(Slvs_MakeCircle(next_entity, kSolved, kWorkplane, m.point_h[size_t(c.center.v)], kNormal, dist));
    m.circle_h.push_back(next_entity++);
  }
  auto ent = [&](EntityRef r) -> Slvs_hEntity {
    switch (r.kind) {
      case EntityKind::Point: return m.point_h[size_t(r.index)];
      case EntityKind::Line: return m.line_h[size_t(r.index)];
      case EntityKind::Arc: return m.arc_h[size_t(r.index)];
      case EntityKind::Circle: return m.circle_h[size_t(r.index)];
    }
    return 0;
  };
  auto ends = [&](EntityRef r) -> std::pair<PointId, PointId> {
    if (r.kind == EntityKind::Line) return {s.line(LineId(r.index)).a, s.line(LineId(r.index)).b};
    return {s.arc(ArcId(r.index)).start, s.arc(ArcId(r.index)).end};
  };
  for (size_t ci = 0; ci < s.constraints.size(); ++ci) {
    const Constraint& c = s.constraints[ci];
    const auto& r = c.refs;
    Slvs_Constraint sc = Slvs_MakeConstraint(0, kSolved, 0, kWorkplane, 0.0, 0, 0, 0, 0);
    Impl::ValueRule rule = Impl::ValueRule::None;
    switch (c.kind) {
      case ConstraintKind::Coincident:
        sc.type = SLVS_C_POINTS_COINCIDENT, sc.ptA = ent(r[0]), sc.ptB = ent(r[1]);
        break;
      case ConstraintKind::Horizontal:
      case ConstraintKind::Vertical:
        sc.type = c.kind == ConstraintKind::Horizontal ? SLVS_C_HORIZONTAL : SLVS_C_VERTICAL;
        if (r.size() == 1) sc.entityA = ent(r[0]);
        else sc.ptA = ent(r[0]), sc.ptB = ent(r[1]);
        break;
      case ConstraintKind::Parallel: sc.type = SLVS_C_PARALLEL, sc.entityA = ent(r[0]), sc.entityB = ent(r[1]); break;
      case ConstraintKind::Perpendicular: sc.type = SLVS_C_PERPENDICULAR, sc.entityA = ent(r[0]), sc.entityB = ent(r[1]); break;
      case ConstraintKind::Tangent: {
        auto [a0, a1] = ends(r[0]);
        auto [b0, b1] = ends(r[1]);
        bool a_end, b_end;
        if (a0 == b0) a_end = false, b_end = false;
        else if (a0 == b1) a_end = false, b_end = true;
        else if (a1 == b0) a_end = true, b_end = false;
        else if (a1 == b1) a_end = true, b_end = true;
        else return Error(ErrorKind::Format, "sketch '" + s.name + "': tangent constraint " + std::to_string(ci) +
                                                 " between curves that share no endpoint");
        if (r[0].kind == EntityKind::Arc && r[1].kind == EntityKind::Arc) {
          sc.type = SLVS_C_CURVE_CURVE_TANGENT, sc.entityA = ent(r[0]), sc.entityB = ent(r[1]);
          sc.other = a_end ? 1 : 0;
          sc.other2 = b_end ? 1 : 0;
        } else {
          // Line-arc tangency at the shared point t: the radius t -> centre is perpendicular to the line.
          // libslvs's ARC_LINE_TANGENT states this with 3D point expressions through the workplane's
          // quaternion, which libslvs rebuilds and differentiates symbolically at every solve (tens of
          // milliseconds for a rounded rectangle). The same condition with workplane-only constraints:
          // m, the mirror image of the line's far end a about the radius line, lies on the line (one
          // equation net: m adds 2 unknowns, SYMMETRIC_LINE 2 equations, PT_ON_LINE 1).
          bool arc_first = r[0].kind == EntityKind::Arc;
          EntityRef line = arc_first ? r[1] : r[0], arc = arc_first ? r[0] : r[1];
          const SketchLine& ln = s.line(LineId(line.index));
          const bool t_is_b = arc_first ? b_end : a_end;
          PointId t = t_is_b ? ln.b : ln.a, a = t_is_b ? ln.a : ln.b;
          PointId centre = s.arc(ArcId(arc.index)).center;
          Impl::Mirror mir{m.params.size(), a, t, centre};
          Slvs_hParam mu = add_param(kSolved, 0.0), mv = add_param(kSolved, 0.0);
          m.mirrors.push_back(mir);
          Slvs_hEntity mh = next_entity++;
          m.entities.push_back(Slvs_MakePoint2d(mh, kSolved, kWorkplane, mu, mv));
          Slvs_hEntity spoke = next_entity++;
          m.entities.push_back(Slvs_MakeLineSegment(spoke, kSolved, kWorkplane, m.point_h[size_t(t.v)], m.point_h[size_t(centre.v)]));
          Slvs_Constraint sym = Slvs_MakeConstraint(0, kSolved, SLVS_C_SYMMETRIC_LINE, kWorkplane, 0.0,
                                                    m.point_h[size_t(a.v)], mh, spoke, 0);
          m.constraints.push_back(sym);
          m.rules.push_back(Impl::ValueRule::None);
          m.owner.push_back(int(ci));
          sc.type = SLVS_C_PT_ON_LINE, sc.ptA = mh, sc.entityA = ent(line);
        }
        break;
      }
      case ConstraintKind::EqualLength: sc.type = SLVS_C_EQUAL_LENGTH_LINES, sc.entityA = ent(r[0]), sc.entityB = ent(r[1]); break;
      case ConstraintKind::EqualRadius: sc.type = SLVS_C_EQUAL_RADIUS, sc.entityA = ent(r[0]), sc.entityB = ent(r[1]); break;
      case ConstraintKind::Symmetric:
        sc.type = SLVS_C_SYMMETRIC_LINE, sc.ptA = ent(r[0]), sc.ptB = ent(r[1]), sc.entityA = ent(r[2]);
        break;
      case ConstraintKind::PointOnLine: sc.type = SLVS_C_PT_ON_LINE, sc.ptA = ent(r[0]), sc.entityA = ent(r[1]); break;
      case ConstraintKind::PointOnCircle: sc.type = SLVS_C_PT_ON_CIRCLE, sc.ptA = ent(r[0]), sc.entityA = ent(r[1]); break;
      case ConstraintKind::Midpoint: sc.type = SLVS_C_AT_MIDPOINT, sc.ptA = ent(r[0]), sc.entityA = ent(r[1]); break;
      case ConstraintKind::Distance:
        if (r.size() == 1) {
          const auto& l = s.line(LineId(r[0].index));
          sc.type = SLVS_C_PT_PT_DISTANCE, sc.ptA = m.point_h[size_t(l.a.v)], sc.ptB = m.point_h[size_t(l.b.v)];
          rule = Impl::ValueRule::Plain;
        } else if (r[1].kind == EntityKind::Point) {
          sc.type = SLVS_C_PT_PT_DISTANCE, sc.ptA = ent(r[0]), sc.ptB = ent(r[1]);
          rule = Impl::ValueRule::Plain;
        } else {
          sc.type = SLVS_C_PT_LINE_DISTANCE, sc.ptA = ent(r[0]), sc.entityA = ent(r[1]);
          rule = Impl::ValueRule::SignedLineDistance;
        }
        break;
      case ConstraintKind::Diameter: sc.type = SLVS_C_DIAMETER, sc.entityA = ent(r[0]), rule = Impl::ValueRule::Plain; break;
      case ConstraintKind::Radius: sc.type = SLVS_C_DIAMETER, sc.entityA = ent(r[0]), rule = Impl::ValueRule::Diameter; break;
      case ConstraintKind::Angle: {
        const SketchLine& l0 = s.line(LineId(r[0].index));
        const SketchLine& l1 = s.line(LineId(r[1].index));
        PointId v;
        if (l0.a == l1.a || l0.a == l1.b) v = l0.a;
        else if (l0.b == l1.a || l0.b == l1.b) v = l0.b;
        if (!v.valid()) {  // no shared vertex: libslvs's own (slower) angle constraint
          sc.type = SLVS_C_ANGLE, sc.entityA = ent(r[0]), sc.entityB = ent(r[1]), rule = Impl::ValueRule::Plain;
          break;
        }
        PointId far0 = l0.a == v ? l0.b : l0.a, far1 = l1.a == v ? l1.b : l1.a;
        // Directions a -> b of both lines against the rays from v: one reversed ray turns the angle
        // between directions into its supplement.
        bool supplementary = (l0.a == v) != (l1.a == v);
        double rho = 0.5 * std::min(norm(s.pos(far0) - s.pos(v)), norm(s.pos(far1) - s.pos(v)));
        if (!(rho > 0)) rho = 1.0;
        Impl::AngleRays ar{m.params.size(), m.params.size() + 2, v, far0, far1, rho, supplementary};
        add_param(kSolved, 0.0), add_param(kSolved, 0.0);
        Slvs_hParam u1 = add_param(kSolved, 0.0), v1 = add_param(kSolved, 0.0);
        Slvs_hEntity h0 = next_entity++, h1 = next_entity++;
        m.entities.push_back(Slvs_MakePoint2d(h0, kSolved, kWorkplane, m.params[ar.param0].h, m.params[ar.param0 + 1].h));
        m.entities.push_back(Slvs_MakePoint2d(h1, kSolved, kWorkplane, u1, v1));
        auto hidden = [&](int type, double val, Slvs_hEntity pa, Slvs_hEntity pb, Slvs_hEntity ea) {
          m.constraints.push_back(Slvs_MakeConstraint(0, kSolved, type, kWorkplane, val, pa, pb, ea, 0));
          m.rules.push_back(Impl::ValueRule::None);
          m.owner.push_back(int(ci));
        };
        hidden(SLVS_C_PT_ON_LINE, 0.0, h0, 0, ent(r[0]));
        hidden(SLVS_C_PT_ON_LINE, 0.0, h1, 0, ent(r[1]));
        hidden(SLVS_C_PT_PT_DISTANCE, rho, m.point_h[size_t(v.v)], h0, 0);
        hidden(SLVS_C_PT_PT_DISTANCE, rho, m.point_h[size_t(v.v)], h1, 0);
        m.angles.push_back(ar);
        sc.type = SLVS_C_PT_PT_DISTANCE, sc.ptA = h0, sc.ptB = h1, rule = Impl::ValueRule::AngleChord;
        break;
      }
    }
    m.constraints.push_back(sc);
    m.rules.push_back(rule);
    m.owner.push_back(int(ci));
    m.angle_of.resize(m.constraints.size(), -1);
    if (rule == Impl::ValueRule::AngleChord) m.angle_of.back() = int(m.angles.size()) - 1;
  }
  for (size_t i = 0; i < m.constraints.size(); ++i) m.constraints[i].h = Slvs_hConstraint(i + 1);
  m.failed.resize(m.constraints.size() + 1);
  m.n_points = s.points.size();
  m.n_lines = s.lines.size();
  m.n_arcs = s.arcs.size();
  m.n_circles = s.circles.size();
  m.n_constraints = s.constraints.size();
  return SketchSolver(std::move(impl));
}

SolveReport SketchSolver::solve(Sketch& s) {
  Impl& m = *impl_;
  SolveReport rep;
  if (s.points.size() != m.n_points || s.lines.size() != m.n_lines || s.arcs.size() != m.n_arcs ||
      s.circles.size() != m.n_circles || s.constraints.size() != m.n_constraints) {
    rep.status = SolveStatus::Inconsistent;
    rep.max_residual = 1e300;
    return rep;
  }
  for (size_t i = 0; i < m.n_points; ++i) {
    m.params[m.point_param[i]].val = s.points[i].p.x;
    m.params[m.point_param[i] + 1].val = s.points[i].p.y;
  }
  for (size_t i = 0; i < m.n_circles; ++i) m.params[m.circle_param[i]].val = s.circles[i].radius;
  for (size_t k = 0; k < m.constraints.size(); ++k) {
    const Constraint& c = s.constraints[size_t(m.owner[k])];
    double v = s.constraint_value(c);
    switch (m.rules[k]) {
      case Impl::ValueRule::None: break;
      case Impl::ValueRule::Plain: m.constraints[k].valA = v; break;
      case Impl::ValueRule::Diameter: m.constraints[k].valA = 2.0 * v; break;
      case Impl::ValueRule::SignedLineDistance: {
        // libslvs measures the distance to a line with a sign (negative of cross(b - a, p - a) / |b - a|);
        // keep the side the point is on now.
        const auto& l = s.line(LineId(c.refs[1].index));
        double d = signed_line_distance(s.pos(PointId(c.refs[0].index)), s.pos(l.a), s.pos(l.b));
        m.constraints[k].valA = d >= 0 ? -v : v;
        break;
      }
      case Impl::ValueRule::AngleChord: {
        const Impl::AngleRays& ar = m.angles[size_t(m.angle_of[k])];
        double phi = (ar.supplementary ? 180.0 - v : v) * M_PI / 180.0;
        m.constraints[k].valA = 2.0 * ar.rho * std::sin(0.5 * phi);
        break;
      }
    }
  }
  for (const auto& ar : m.angles) {
    Vec2d v = s.pos(ar.v);
    Vec2d h0 = v + normalized(s.pos(ar.far0) - v) * ar.rho, h1 = v + normalized(s.pos(ar.far1) - v) * ar.rho;
    m.params[ar.param0].val = h0.x, m.params[ar.param0 + 1].val = h0.y;
    m.params[ar.param1].val = h1.x, m.params[ar.param1 + 1].val = h1.y;
  }
  for (const auto& mir : m.mirrors) {
    // Start the hidden point at the mirror image of a about the line t -> centre.
    Vec2d a = s.pos(mir.a), t = s.pos(mir.t), c = s.pos(mir.centre);
    Vec2d u = normalized(c - t);
    Vec2d foot = t + u * dot(a - t, u);
    Vec2d mirror = foot * 2.0 - a;
    m.params[mir.param].val = mirror.x;
    m.params[mir.param + 1].val = mirror.y;
  }
  std::vector<Slvs_Param> params = m.params;  // solved copy; m.params keeps the layout
  Slvs_System sys;
  std::memset(&sys, 0, sizeof(sys));
  sys.param = params.data();
  sys.params = int(params.size());
  sys.entity = m.entities.data();
  sys.entities = int(m.entities.size());
  sys.constraint = m.constraints.data();
  sys.constraints = int(m.constraints.size());
  sys.failed = m.failed.data();
  sys.faileds = int(m.failed.size());
  sys.calculateFaileds = m.opt.find_failed ? 1 : 0;
  {
    std::lock_guard<std::mutex> lock(slvs_mutex());
    Slvs_Solve(&sys, kSolved);
  }
  rep.dof = sys.dof;
  switch (sys.result) {
    case SLVS_RESULT_OKAY: rep.status = SolveStatus::Ok; break;
    case SLVS_RESULT_INCONSISTENT: rep.status = SolveStatus::Inconsistent; break;
    case SLVS_RESULT_DIDNT_CONVERGE: rep.status = SolveStatus::DidNotConverge; break;
    default: rep.status = SolveStatus::TooManyUnknowns; break;
  }
  for (int i = 0; i < sys.faileds && rep.status != SolveStatus::Ok; ++i) {
    size_t k = size_t(m.failed[size_t(i)]) - 1;
    if (k >= m.owner.size()) continue;
    ConstraintId id(m.owner[k]);
    if (std::find(rep.failed.begin(), rep.failed.end(), id) == rep.failed.end()) rep.failed.push_back(id);
  }

  Sketch trial = s;
  for (size_t i = 0; i < m.n_points; ++i)
    trial.points[i].p = {params[m.point_param[i]].val, params[m.point_param[i] + 1].val};
  for (size_t i = 0; i < m.n_circles; ++i) trial.circles[i].radius = params[m.circle_param[i]].val;
  rep.max_residual = max_relative_residual(trial);
  bool finite = true;
  for (const auto& p : params) finite = finite && std::isfinite(p.val);
  if (!finite) rep.max_residual = 1e300;
  if (rep.status == SolveStatus::Ok && rep.max_residual > m.opt.residual_tolerance) rep.status = SolveStatus::DidNotConverge;
  if (rep.status == SolveStatus::Inconsistent && rep.max_residual <= m.opt.residual_tolerance) rep.status = SolveStatus::Redundant;
  if (rep.status == SolveStatus::Ok || rep.status == SolveStatus::Redundant) {
    s.points = std::move(trial.points);
    s.circles = std::move(trial.circles);
  }
  return rep;
}

}  // namespace prismcad
