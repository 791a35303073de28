#pragma once
// Sketch: a constrained parametric 2D sketch, the unit of the template library (paper section 3.3).
//
// Entities are points, line segments, arcs and circles, each addressed by a typed id (the index into
// its own vector, so a PointId can never be passed where a LineId is meant). Curves share point ids at
// their junctions, so connectivity needs no coincident constraints. Arcs run counter-clockwise from
// `start` to `end` about `center` (SolveSpace's convention). Constraints refer to entities; the
// dimensional ones (distance, diameter, radius, angle) take their value either from a named driving
// Dimension (a template parameter with unit and allowed range) or from a fixed value.
// Closed loops are ordered lists of curves; loops[0] is the outer loop, the others are holes.
//
// Frame and units: sketch coordinates are plain 2D lengths ("sketch units", templates use millimetre
// sized numbers); angles are in degrees in dimensions and constraint values.
// Enums that are written to files carry explicit values that are never reused.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"

namespace prismcad {

/// A typed index. Ids of different entity kinds are different types.
template <typename Tag>
struct SketchId {
  int32_t v = -1;
  SketchId() = default;
  explicit constexpr SketchId(int32_t i) : v(i) {}
  bool valid() const { return v >= 0; }
  bool operator==(const SketchId& o) const { return v == o.v; }
  bool operator!=(const SketchId& o) const { return v != o.v; }
  bool operator<(const SketchId& o) const { return v < o.v; }
};
using PointId = SketchId<struct PointTag>;
using LineId = SketchId<struct LineTag>;
using ArcId = SketchId<struct ArcTag>;
using CircleId = SketchId<struct CircleTag>;
using ConstraintId = SketchId<struct ConstraintTag>;
using DimensionId = SketchId<struct DimensionTag>;

/// Kind of entity an EntityRef points at. Written to files: values are fixed.
enum class EntityKind : int { Point = 0, Line = 1, Arc = 2, Circle = 3 };

/// Reference to any entity (constraint arguments, loop members).
struct EntityRef {
  EntityKind kind = EntityKind::Point;
  int32_t index = -1;
  EntityRef() = default;
  EntityRef(EntityKind k, int32_t i) : kind(k), index(i) {}
  EntityRef(PointId p) : kind(EntityKind::Point), index(p.v) {}    // NOLINT
  EntityRef(LineId l) : kind(EntityKind::Line), index(l.v) {}      // NOLINT
  EntityRef(ArcId a) : kind(EntityKind::Arc), index(a.v) {}        // NOLINT
  EntityRef(CircleId c) : kind(EntityKind::Circle), index(c.v) {}  // NOLINT
  bool operator==(const EntityRef& o) const { return kind == o.kind && index == o.index; }
  bool operator!=(const EntityRef& o) const { return !(*this == o); }
};

struct SketchPoint {
  std::string name;
  Vec2d p;
};
struct SketchLine {
  std::string name;
  PointId a, b;
  bool construction = false;  ///< construction geometry: constrains, never part of a loop
};
/// Counter-clockwise from start to end; |end - center| is kept equal to |start - center| by the solver.
struct SketchArc {
  std::string name;
  PointId center, start, end;
  bool construction = false;
};
struct SketchCircle {
  std::string name;
  PointId center;
  double radius = 1.0;
  bool construction = false;
};

/// Constraint kinds. Arguments (EntityRef list) per kind:
///  Coincident(point, point)            Horizontal(line) | (point, point)   Vertical likewise
///  Parallel(line, line)                Perpendicular(line, line)
///  Tangent(line, arc) | (arc, arc): the two curves share an endpoint, tangent there
///  EqualLength(line, line)             EqualRadius(arc|circle, arc|circle)
///  Symmetric(point, point, line): mirror images about the line
///  PointOnLine(point, line)            PointOnCircle(point, arc|circle)    Midpoint(point, line)
///  Distance(line) | (point, point) | (point, line): length, separation, perpendicular distance
///  Diameter(arc|circle)                Radius(arc|circle)
///  Angle(line, line): angle between the direction vectors a->b of the two lines, degrees
enum class ConstraintKind : int {
  Coincident = 1,
  Horizontal = 2,
  Vertical = 3,
  Parallel = 4,
  Perpendicular = 5,
  Tangent = 6,
  EqualLength = 7,
  EqualRadius = 8,
  Symmetric = 9,
  PointOnLine = 10,
  PointOnCircle = 11,
  Midpoint = 12,
  Distance = 13,
  Diameter = 14,
  Radius = 15,
  Angle = 16,
};
/// True for the kinds that carry a value (a dimension or a fixed value).
bool is_dimensional(ConstraintKind k);

enum class DimensionUnit : int { Length = 0, Angle = 1 };

/// A named driving dimension: a template parameter.
struct Dimension {
  std::string name;
  DimensionUnit unit = DimensionUnit::Length;
  double value = 0.0;  ///< sketch units, or degrees
  double min = 0.0;    ///< allowed range, inclusive
  double max = 0.0;
  double step = 0.0;   ///< increment used by the variation flood; 0: (max - min) / 20
  std::string description;
};

struct Constraint {
  ConstraintKind kind = ConstraintKind::Coincident;
  std::vector<EntityRef> refs;
  std::string dimension;  ///< name of the driving Dimension, empty for a fixed value
  double value = 0.0;     ///< fixed value when `dimension` is empty (dimensional kinds only)
};

struct SketchLoop {
  std::vector<EntityRef> curves;  ///< lines, arcs, or a single circle, in order around the loop
};

struct Sketch {
  std::string name;         ///< template name, e.g. "l_shape"
  std::string family;       ///< the paper's family or a mechanical one ("rectangle", "slot", ...)
  std::string description;  ///< design intent in words
  int free_dof = 2;         ///< degrees of freedom left with every dimension applied (translation: 2)
  PointId anchor;           ///< point held fixed by the solver to remove translation (default: point 0)

  std::vector<SketchPoint> points;
  std::vector<SketchLine> lines;
  std::vector<SketchArc> arcs;
  std::vector<SketchCircle> circles;
  std::vector<Constraint> constraints;
  std::vector<Dimension> dimensions;
  std::vector<SketchLoop> loops;  ///< loops[0] outer, then holes

  PointId add_point(Vec2d p, std::string name = {});
  LineId add_line(PointId a, PointId b, std::string name = {});
  ArcId add_arc(PointId center, PointId start, PointId end, std::string name = {});
  CircleId add_circle(PointId center, double radius, std::string name = {});

  Vec2d& pos(PointId p) { return points[size_t(p.v)].p; }
  const Vec2d& pos(PointId p) const { return points[size_t(p.v)].p; }
  const SketchLine& line(LineId l) const { return lines[size_t(l.v)]; }
  const SketchArc& arc(ArcId a) const { return arcs[size_t(a.v)]; }
  const SketchCircle& circle(CircleId c) const { return circles[size_t(c.v)]; }

  /// Index of the dimension called `name`, or an invalid id.
  DimensionId find_dimension(const std::string& name) const;
  /// Entity named `name` (any kind), or an EntityRef with index -1.
  EntityRef find_entity(const std::string& name) const;
  /// Name of an entity (its stored name, or a generated "p3", "l0", "a1", "c0").
  std::string entity_name(EntityRef r) const;

  /// The value a dimensional constraint must reach (its dimension's value or its fixed value).
  double constraint_value(const Constraint& c) const;

  /// Sets dimension `name` to `value`. Error (InvalidValue) when the name is unknown or the value is
  /// outside [min, max]; the message names the template, the dimension and the range.
  Status set_dimension(const std::string& name, double value);

  /// Checks every reference (ids in range, argument kinds right for each constraint, loops made of
  /// curves, dimension names known). Error names the template and the offending item.
  Status validate() const;
};

/// The family (and name) of free-form polygon sketches (core/infer/polygon_sketch.h): a loop's traced
/// corners rather than a template of the library.
inline const char* polygon_family() { return "polygon"; }

/// Name of a constraint kind ("horizontal"), and the reverse lookup (error for an unknown name).
const char* constraint_kind_name(ConstraintKind k);
Expected<ConstraintKind> constraint_kind_from_name(const std::string& name);
Expected<ConstraintKind> constraint_kind_from_int(int v);

}  // namespace prismcad
