#pragma once
// Hole features: round holes of the input that the recipe cannot carry, added to the model as cuts of
// their own (ParametricModel: the extrusions after the recipe's rows).
//
// A recipe's extrusions run along at most its own axes, and a hole drilled into a side wall, a
// counterbore, or a hole a voxel across that the profiles dropped as a speck is in none of their
// profiles: the model fills it. A designer draws such a hole as a feature of its own, a circle pocketed
// to a depth. With a fine input:
//  * the candidates are the input's exact concave cylinders along an axis (FineOccupancy::cylinders,
//    from a mesh or STEP tessellation) that go all the way round (min_turn), and, where no cylinder
//    stands on it, each round through hole of the fine input (through_holes.h), through the whole part;
//  * a candidate is a missing hole when the model fills at least filled_share of the fine cells of
//    its disc (the cells whose centres lie well inside the circle, over its extent) and the input
//    leaves at least empty_share of them empty;
//  * an end of the hole that opens onto empty input (the part's face, a counterbore's floor seen from
//    the narrower hole) is carried on, a voxel at a time, while the model fills filled_share of the
//    disc there (a rounded grid's measured cylinder stops where the round of its rim begins), then
//    open_end voxels past it,
//    so the cut leaves no skin; an end with material beyond (a blind hole's floor) stays where the
//    cylinder ends;
//  * a missing hole that runs from one plane of a recipe extrusion along its axis to the other, through
//    a sketch of it that adds material there (a hole a voxel across the profiles dropped as a speck), is
//    merged into that sketch as a hole loop (compose_sketch.h): the sketch's holes at once, kept when
//    the fine IoU rises and no two loops come to touch;
//  * the other missing holes along one axis with one extent are one cut extrusion, a "circle" sketch
//    (one diameter dimension) per hole;
//  * a cut is kept when the fine IoU with the input rises.

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/model/parametric_model.h"
#include "core/voxel/fine_occupancy.h"

namespace prismcad {

struct HoleFeatureOptions {
  bool enabled = true;
  double min_turn = 0.95;         ///< share of a full turn the input's cylinder covers about its axis
  double min_radius_cells = 1.0;  ///< fine cells: a narrower cylinder has too few cells to check
  double filled_share = 0.5;      ///< the model fills at least this share of the hole's disc cells
  double empty_share = 0.9;       ///< the input leaves at least this share of them empty
  double open_end = 1.0;          ///< voxels: an end that opens onto empty input is carried this far
  /// A hole that runs from one plane of a recipe extrusion along its axis to the other (each within
  /// plane_tolerance voxels), through a sketch of it that adds material there, is merged into that
  /// sketch as a hole loop instead (the designer's plate with its holes).
  bool into_sketches = true;
  double plane_tolerance = 0.25;
};

struct HoleFeatureReport {
  int holes = 0;     ///< circles added
  int merged = 0;    ///< of them, merged into a sketch of the recipe (into_sketches)
  int features = 0;  ///< cut extrusions added
  double iou_before = 0, iou_after = 0;  ///< fine IoU with the input
  std::vector<std::string> changes;      ///< one line per cut added
};

/// Adds to `m` (a model of its recipe's extrusions only, or with hole features already) the missing
/// holes of `fine` as cut extrusions (see the header). Error (InvalidValue) as FineModelVoxelizer::
/// create; an empty fine input adds nothing.
Expected<HoleFeatureReport> add_hole_features(ParametricModel& m, const FineOccupancy& fine, const HoleFeatureOptions& opt = {});

/// A "circle" sketch of the template library's form (one Diameter dimension, "diameter") placed at
/// `centre` with `radius` (voxel units of the profile plane).
Expected<ModelSketch> circle_sketch(Vec2d centre, double radius);

}  // namespace prismcad
