#pragma once
// Sharp corners of a sketch rounded where the input is round: a fillet arc put into the corner between
// two curves (straight edges or arcs), as a designer's sketch fillet.
//
// A template with sharp corners (a rectangle, an L) fitted to a profile whose corners are rounded by
// about a voxel fits it to within the pixels, so the fit cannot tell; the input's exact cylinders can
// (FineOccupancy::cylinders, from a mesh or STEP tessellation). A corner between two straight edges
// takes a face's circle when the circle touches both edges' lines from the inside of the turn (its
// distance to each within the tolerance), bends the corner's way (convex or concave), covers the
// corner's turn, and its tangent points lie on the two edges. Beside an arc (a lobe meeting an edge, a
// D's flat meeting its arc) the fillet is the circle of the face's radius that touches both curves'
// lines or circles (an arc's from outside or inside), inside the turn: it takes the face when its
// centre lies within the tolerance of the face's, it covers the angle the face covers, and its tangent
// points lie on the two curves.
//
// In the sketch (the template's constraints all kept, the degrees of freedom unchanged):
//  * the corner point stays as a construction point on both curves (PointOnLine on an edge's line,
//    PointOnCircle on an arc's circle), so every dimension and constraint that referred to it (a width,
//    a hole's offset from the anchor, an arc's chord) still means what it meant;
//  * the two curves end at new points, the fillet arc's ends, tangent to them (Tangent twice);
//  * a dimension that measured an edge's length, an edge's midpoint or its equality with another edge
//    goes to a construction line between the edge's old corners, so "width" is still the width;
//  * the first fillet of a radius gets a Radius dimension ("fillet_radius"; a second radius
//    "fillet_radius2", ...), every fillet within equal_tolerance of it an EqualRadius to it: one
//    dimension drives the corners a designer would round alike.

#include <vector>

#include "core/common/expected.h"
#include "core/infer/polygon_sketch.h"
#include "core/model/parametric_model.h"

namespace prismcad {

/// A sharp corner of a sketch to round: `curve` is the index, in loop `loop` of the sketch, of the
/// curve (straight edge or arc) that ends at the corner (the loop's next curve, a straight edge or an
/// arc, starts there); `radius` is the fillet's, placed units (voxels).
struct CornerFillet {
  size_t loop = 0;
  size_t curve = 0;
  double radius = 0;
};

/// The sharp corners of `s` that one of `faces` (placed coordinates; bend +1 where the sketch's region
/// lies inside the circle) rounds, each with the nearest such face's radius: see the header.
/// `tolerance` (placed units; at least a tenth of the radius) bounds each edge line's distance from
/// touching the circle (beside an arc: the face's centre's distance from the fillet's);
/// `turn_tolerance` the share by which the face's angle may differ from the angle the fillet covers.
std::vector<CornerFillet> corner_fillets_of(const ModelSketch& s, const std::vector<PolygonFace>& faces, double tolerance,
                                            double turn_tolerance = 0.15);

/// `s` with a fillet arc in each corner of `fillets` (see the header), solved. Radii within
/// `equal_tolerance` (a share of the radius) of a radius dimensioned before share its dimension. Error
/// (InvalidValue) when no corner could be rounded (a curve too short for its fillet, a corner that is
/// not between two edges or arcs), (Solver) when the sketch no longer solves or its degrees of freedom change,
/// (Geometry) when a loop would cross itself. `made` receives the number of fillets.
Expected<ModelSketch> fillet_corners(const ModelSketch& s, const std::vector<CornerFillet>& fillets, double equal_tolerance = 0.02,
                                     int* made = nullptr);

}  // namespace prismcad
