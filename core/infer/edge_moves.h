#pragma once
// Straight sketch edges moved onto given lines and arcs onto given circles, the sketch's constraints
// kept: the exact-face steps of the fine refinement (fine_refine.h) put edges on the input's faces and
// arcs on its cylinders, and the cuts' extension (extend_cuts_to_faces, below) puts a cut's edges on
// the body's faces it stops short of.

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/model/parametric_model.h"

namespace prismcad {

/// A straight edge of a sketch's placed profile (voxel units, the ModelSketch's (u, v)) along u or v,
/// to move onto the line of constant u (coord 0) or v (coord 1) at `target`; `at` is where it is.
struct SketchEdgeMove {
  size_t loop = 0, curve = 0;
  int coord = 0;
  double at = 0, target = 0;
};

/// An arc or circle of a sketch's placed profile to move onto the circle of `centre` and `radius` (voxel
/// units, the ModelSketch's (u, v)): an exact cylindrical face of the input.
struct SketchArcMove {
  size_t loop = 0, curve = 0;
  Vec2d centre;
  double radius = 0;
};

/// `s` with the edges of `moves` on their lines. A polygon sketch moves its outline's edges directly
/// (polygon_sketch.h move_polygon_edges; edges of holes stay). Any other sketch is refitted (libslvs keeps
/// its constraints) to bring the edges onto their lines while every other line stays on its line and
/// every arc and circle where it is; the refit counts only when the moved edges end within a tenth of
/// `cell` (voxel units) of their lines and nothing else moved more than that. Error when it does not,
/// or when no edge moved. The result's fitted_iou is the sketch's; `moved` receives the edges moved and
/// `evaluations` (when given) is raised by the refit's sketch solves, also when the refit is refused.
Expected<ModelSketch> move_sketch_edges(const ModelSketch& s, const std::vector<SketchEdgeMove>& moves, double cell, int* moved,
                                        int* evaluations = nullptr);

/// `s` (not a polygon) with the arcs and circles of `arcs` on their circles: its dimensions that shape
/// the arcs' loops (and its translation, when every loop has an arc to move) solved for by Gauss-Newton
/// through libslvs, the constraints kept, while every other arc and circle stays where it is and every
/// line on its line, but for the lines that meet an arc to move, which follow it (a rounded rectangle's
/// sides are tangent to its corners). Counts when the arcs end within a tenth of `cell` of their
/// circles (they are solved for to a ten-thousandth) and nothing else moved more than that; Error
/// otherwise, and for a sketch of more than 64 dimensions (each costs a solve to test). `evaluations`
/// (when given) is raised by the sketch solves.
Expected<ModelSketch> move_sketch_arcs(const ModelSketch& s, const std::vector<SketchArcMove>& arcs, double cell, int* moved,
                                       int* evaluations = nullptr);

/// True for a straight edge of a placed loop longer than `min_len` along u (`coord` 1: it lies at
/// constant v = `at`) or v (`coord` 0, at constant u), with the sign of its right-hand normal along that
/// coordinate (the outward side of a counter-clockwise outer loop, of the material for a clockwise hole).
bool axis_edge(const Curve2& cv, double min_len, int& coord, int& sign, double& at);

/// The straight edges of cut sketches' outlines that stop short of a face of the body before them:
/// an edge along u or v whose outward side (away from the region cut) has, within `tol` (voxel units,
/// > 0) beyond it, a face of an earlier new or joined extrusion facing the same way (an end plane, or
/// a straight edge of its profile along the same line) goes onto that face (move_sketch_edges, `cell`
/// its tolerance), so that the cut leaves no fin there: a cut traced to the cell boundary nearest the
/// part's face left a wall a tenth of a voxel thick along it. Returns what moved, one line per sketch.
std::vector<std::string> extend_cuts_to_faces(ParametricModel& m, double tol, double cell);

}  // namespace prismcad
