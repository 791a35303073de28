#pragma once
// A free-form sketch for a loop no template fits: the loop's outline as a closed chain of straight
// edges and arcs, drawn as a designer would draw it by hand in a sketcher. The outline is the zero level
// set of the loop's signed distance image (marching squares, sub-pixel), simplified by Douglas-Peucker
// to at most max_vertices corners; each edge is a least-squares line through the middle of its traced
// points and each corner where its two edges meet; runs of three or more edges that lie on one circle
// (within arc_tolerance_px) become one arc, its ends moved along the traced points to where the sides
// beside it fit best (arcs on one circle then merge; an arc a line fits as well is an edge); a smooth
// outline and an outline of arcs only (a lens) get arcs too. A straight edge within axis_degrees of u or
// v becomes Horizontal or Vertical. The sketch is exactly constrained with translation left free
// (anchor: the first corner; in an outline of arcs only, the start of the arc after its sharpest corner,
// oriented by a horizontal construction line): every side but the last has a size (a straight edge its
// length sideN, an arc its radius radiusN and chord chordN) and a direction (Horizontal / Vertical,
// Tangent to the arc before it, or an angle angleN to the last straight edge; the first edge, when it is
// slanted, to a horizontal construction line; an arc that does not start tangent has the angle of the
// line to its centre); the last side closes the loop (an arc keeps its radius; when a closing edge is
// horizontal or vertical itself, that constraint replaces the size of the side before it). The FreeCAD
// script carries the dimensions as editable Sketcher constraints.
//
// Units: the sketch's coordinates are those of `frame` (for a ProfileLoop, the profile plane's (u, v)
// in voxel units); the image is in pixels of that frame.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/expected.h"
#include "core/model/parametric_model.h"
#include "core/sketch/rasterize.h"
#include "core/sketch/sketch.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct PolygonSketchOptions {
  double tolerance_px = 0.75;  ///< Douglas-Peucker tolerance, image pixels (grows until max_vertices)
  /// Corners at most. With 24, the outline of a strap with notches along its edges lost them, and the
  /// search took the strap as a box with the outline's complement cut from it in pieces of 24 each.
  int max_vertices = 40;
  double axis_degrees = 4.0;   ///< edges within this angle of u or v become Horizontal / Vertical
  double min_edge_px = 1.5;    ///< corners closer than this (pixels) are merged
  bool arcs = true;            ///< runs of 3+ edges on one circle become arcs (prismcad --no-polygon-arcs: off)
  double arc_tolerance_px = 0.6;  ///< ... when the outline lies within this of the circle (or 2 % of its radius)
  /// polygon_arcs_onto_faces: a single straight side between two sides that touch a face's circle
  /// (straight sides tangent to it, arcs whose circles touch it: a round corner the tracing cut as a
  /// chamfer) becomes their fillet at the face's radius.
  bool chamfer_arcs = true;
  /// An arc whose radius is within this share of an earlier arc's gets EqualRadius to it in place of
  /// its own radius dimension (0: every arc its own; polygon_arcs_onto_faces uses at least 1e-4: its
  /// arcs lie on the input's faces, whose radii the tessellation gives to about 1e-5).
  double equal_arc_radius = 0;
};

/// The template name of polygon sketches (ModelSketch::template_name, Sketch::name and family).
inline const char* polygon_template_name() { return polygon_family(); }

/// The outline of the largest inside region of `sdf` (negative inside, samples at pixel centres, the
/// image's outside counting as outside) as a closed counter-clockwise polyline in frame coordinates.
/// Empty when nothing is inside.
std::vector<Vec2d> outline_polyline(const Grid2f& sdf, const RasterFrame& frame);

/// The polygon sketch of the outline of `sdf` (header), solved, with its dimensions' values in
/// `values` (the sketch's dimension order); when the sketch with arcs does not solve or its outline
/// crosses or touches itself, the one with straight edges only. Error (InvalidValue) when the outline has
/// fewer than 3 corners, (Solver) when the sketch does not solve, (Geometry) when the outline of straight
/// edges crosses itself (no face can be built on it).
Expected<Sketch> polygon_sketch(const Grid2f& sdf, const RasterFrame& frame, const PolygonSketchOptions& opt,
                                std::vector<std::pair<std::string, double>>* values);

/// A straight edge of a polygon sketch's outline to move onto a line of constant u (coord 0) or v
/// (coord 1) at `target`, placed coordinates (the ModelSketch's (u, v)).
struct PolygonEdgeMove {
  size_t curve = 0;  ///< index into the outline's curves (loop 0)
  int coord = 0;
  double target = 0;
};

/// A polygon sketch (family polygon_family()) with the outline edges of `moves` put onto their lines
/// (straight edges between two straight edges; the others stay): each moved edge's corners slide along
/// the edges beside them, then every dimension of the outline is
/// measured again from the corners and the sketch re-solved, so it stays exactly constrained. An edge
/// at the anchor corner of a sketch with holes stays (the holes are dimensioned from the anchor).
/// Error (InvalidValue) for a sketch that is not a polygon, (Solver) when it no longer solves,
/// (Geometry) when the moved outline would cross or touch itself.
/// `moved` receives the number of edges moved.
Expected<ModelSketch> move_polygon_edges(const ModelSketch& s, const std::vector<PolygonEdgeMove>& moves, int* moved = nullptr);

/// An arc of a polygon sketch's outline to move onto the circle of `centre` and `radius`, placed
/// coordinates (an exact cylindrical face of the input).
struct PolygonArcMove {
  size_t curve = 0;  ///< index into the outline's curves (loop 0)
  Vec2d centre;
  double radius = 0;
};

/// A polygon sketch with the outline arcs of `moves` on their circles, where the circle is the
/// fillet of the straight edges beside the arc: it touches the lines of both within `tolerance`
/// (placed units; at least a tenth of its radius). The arc becomes the circle of that radius tangent
/// to both lines (between parallel edges, a slot's end: the circle between them, its centre on their
/// mid-line at the face's), its corners the tangent points, which slide along the edges; nothing else
/// moves. Every dimension is measured again and the sketch re-solved (move_polygon_edges). Arcs beside
/// another arc, or whose circle does not touch their edges, stay. Error (InvalidValue) for a sketch
/// that is not a polygon or when no arc moved, (Solver) when it no longer solves, (Geometry) when the
/// outline would cross itself. `moved` receives the number of arcs moved.
Expected<ModelSketch> move_polygon_arcs(const ModelSketch& s, const std::vector<PolygonArcMove>& moves, double tolerance,
                                        int* moved = nullptr);

/// The centre of the circle of radius `r` that touches the line through `a` along the unit direction
/// `d` on its `side_a` side (+1: left of `d`, -1: right) and the line through `b` along `e` on its
/// `side_b` side: where the two lines moved r that way meet. The lines must not be parallel (the
/// callers bound cross(d, e) away from 0 as their cases need).
Vec2d circle_touching_lines(Vec2d a, Vec2d d, int side_a, Vec2d b, Vec2d e, int side_b, double r);

/// The line or circle a side of a sketch's outline lies on: a line through `a` along the unit direction
/// `d`, or the circle of centre `c` and radius `r`.
struct SideCarrier {
  bool circle = false;
  Vec2d a, d;
  Vec2d c;
  double r = 0;
};

/// The centre of the circle of radius `r` that touches both carriers (a line on the side `near` lies
/// on; a circle from outside or from inside, whichever puts the centre nearer `near`'s distance from
/// it), the one nearest `near`; nullopt where no such circle exists (parallel lines, loci that do not
/// meet). A fillet's centre between two sides of an outline, from where the input's face puts it.
std::optional<Vec2d> circle_touching(const SideCarrier& a, const SideCarrier& b, double r, Vec2d near);

/// A cylindrical face of the input seen along a polygon sketch's extrusion: its circle (placed
/// coordinates), the angle it covers (radians) and which way the outline bends round it (+1: counter-
/// clockwise, the material inside the circle, as on a plate's round corner; -1: clockwise).
struct PolygonFace {
  Vec2d centre;
  double radius = 0;
  double turn = 0;
  int bend = 1;
};

/// A polygon sketch rebuilt with the runs of its outline that trace a face as arcs of the
/// face's circle: three or more consecutive corners within twice `tolerance` (placed units; at least
/// 1 % of the radius) of the circle, the sides between them bending round its centre the face's way and
/// turning at most the angle the face covers, become one arc (two, with opt.chamfer_arcs, where the
/// straight side between them is a chamfer between two sides that touch the circle, straight sides or
/// arcs, the input's or the runs' of every face: the arc is then their fillet at the face's radius,
/// centred where it touches both, circle_touching); where it meets the side
/// beside it the corner is where their lines or circles cross within 4 · `tolerance` (at least 1) of the corner that
/// was there, or, where the two touch and that corner lies on both, the touching point (within half
/// the smaller radius). The outline is then built again as polygon_sketch builds it (`opt`:
/// Horizontal, Vertical, Tangent where they hold), its dimensions named afresh; its holes (merged as
/// "holeN_", compose_sketch.h) come along where they were, tied to the new outline's anchor. Error
/// (InvalidValue) for a sketch that is not a polygon, has no such run, or has a hole tied to the
/// outline otherwise than through its anchor; (Geometry) when an arc does not
/// meet its neighbour near the corner or the outline would cross itself; (Solver) when it does not
/// solve. `made` receives the arcs made.
Expected<ModelSketch> polygon_arcs_onto_faces(const ModelSketch& s, const std::vector<PolygonFace>& faces, double tolerance,
                                              const PolygonSketchOptions& opt, int* made = nullptr);

}  // namespace prismcad
