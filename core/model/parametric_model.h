#pragma once
// ParametricModel: the editable result of a reconstruction (paper section 4.4): a recipe, the
// orientation the part was read in, the map back to the input's units, and per extrusion its planes,
// its Boolean and its constrained sketches. The inference stage produces it, core/cad builds solids
// from it, the document and the GUI edit it. Plain C++ (no OCCT, no torch).
//
// Frames (docs/ARCHITECTURE.md section 1, "Frames"):
//  * recipe frame: voxel units, [0, 64]^3, extrusion 0 along z. Extrusion i runs along `axis` from the
//    plane w = start to w = end (voxel units along that axis, start < end).
//  * profile plane of an extrusion: coordinates (u, v) in voxel units of the recipe frame; u and v are
//    the grid axes profile_axes(axis) (along z: u = x, v = y; along x: u = y, v = z; along y: u = z,
//    v = x), so (u, v, w) is right handed and a counter-clockwise loop in (u, v) faces +axis.
//  * sketch units: the template's own coordinates. A sketch is placed by
//        (u, v) = translation + scale * (x_sketch, y_sketch)          (scale > 0, no rotation).
//  * input canonical frame: the 64^3 grid the input was normalised to. `orientation` is the
//    Orientation (core/recipe/orientation.h) that maps the input's canonical frame to the recipe frame:
//    recipe axis r reads input axis src[r], reversed when flip[r], i.e. for a point
//        p_input[src[r]] = flip[r] ? n - p_recipe[r] : p_recipe[r]      (n = grid_size, 64).
//    Only proper rotations (determinant +1, as all 12 orientations) are allowed: a mirror would turn
//    the solid inside out.
//  * world (input) frame: x_world = transform.offset + transform.rotation * (transform.scale * p_input)
//    (CanonicalTransform). The rotation is the identity unless the input was aligned into its
//    principal frame before voxelizing (core/input/load_input.h); then it turns the model back into
//    the input's pose. Model JSON writes it ("transform": {"rotation": [9 numbers, row-major]}) only
//    when it is not the identity, so files without it read as before.
//    For a bare .npy input the transform is the identity, so the solid lies in [0, 64]^3 voxel units.

#include <string>
#include <utility>
#include <vector>

#include "core/common/expected.h"
#include "core/common/vec.h"
#include "core/recipe/orientation.h"
#include "core/recipe/recipe.h"
#include "core/sketch/geometry.h"
#include "core/sketch/sketch.h"
#include "core/voxel/canonical_transform.h"

namespace prismcad {

/// One sketch of an extrusion's profile: one connected component, an outer loop with its holes.
struct ModelSketch {
  std::string template_name;  ///< name of the template in assets/templates (e.g. "plate_with_hole")
  /// Driving dimension values (template parameter name, value in sketch units or degrees), in the
  /// template's dimension order. Mirrors sketch.dimensions; kept as the fitted parameter vector.
  std::vector<std::pair<std::string, double>> parameters;
  Sketch sketch;        ///< the constrained sketch, solved, with its constraints and dimensions
  Profile profile;      ///< its solved loops in sketch units (outer CCW, holes CW)
  Vec2d translation{0, 0};  ///< placement: (u, v) = translation + scale * p_sketch, voxel units
  double scale = 1.0;       ///< voxel units per sketch unit (> 0)
  double fitted_iou = -1.0; ///< IoU of the fit against the profile image; -1 when not fitted

  /// The profile in the extrusion's (u, v) plane, voxel units.
  Profile placed_profile() const;
};

struct ModelExtrusion {
  Axis axis = Axis::Z;     ///< recipe-frame axis
  BoolOp op = BoolOp::New;
  double start = 0.0;      ///< start plane, voxel units along axis (recipe frame)
  double end = 0.0;        ///< end plane (> start)
  std::vector<ModelSketch> sketches;  ///< the profile's components; their regions are united
};

struct ParametricModel {
  int recipe = 0;                 ///< recipe index 0..17 (the decoder head), see recipe_at()
  Orientation orientation;        ///< input canonical frame -> recipe frame (see above)
  double grid_size = 64.0;        ///< n of the canonical grid (voxel units), used by flips
  CanonicalTransform transform;   ///< input canonical frame -> world (input file units)
  /// The recipe's extrusions, in recipe order, then its hole features (core/infer/hole_features.h):
  /// cuts along any axis that no recipe plane binds, applied after the recipe's Booleans.
  std::vector<ModelExtrusion> extrusions;

  const Recipe& recipe_row() const { return recipe_at(recipe); }
  /// The number of the recipe's own extrusions (recipe in range); the rest are hole features.
  size_t recipe_extrusions() const { return size_t(recipe_at(recipe).num_extrusions()); }
  /// False for a recipe out of range (validate_model refuses that model).
  bool has_hole_features() const { return recipe >= 0 && recipe < recipe_count() && extrusions.size() > recipe_extrusions(); }
};

/// Options of validate_model.
struct ModelValidateOptions {
  double shared_plane_tolerance = 1e-6;  ///< voxel units: planes the recipe shares must agree this well
  bool check_profiles = true;            ///< each sketch's profile has a loop, finite curves
};

/// Checks a model against its recipe: recipe index in range, one extrusion per recipe row with the
/// row's axis and op (then any number of hole features, each a cut), finite start < end, shared planes equal (within tolerance), a proper orientation,
/// positive transform scale, sketches with positive scale and at least one loop. The error names
/// `source`, the extrusion and sketch index and the field.
Status validate_model(const ParametricModel& m, const std::string& source = "parametric model",
                      const ModelValidateOptions& opt = {});

/// The part of validate_model the voxelizers need: at least the recipe's extrusions, and each one
/// after them a cut (a hole feature). Error (InvalidValue) names `source`.
Status hole_features_follow_recipe(const ParametricModel& m, const std::string& source);

/// Recipe-frame point -> world point (orientation, then transform).
Vec3d model_recipe_to_world(const ParametricModel& m, const Vec3d& p_recipe);
/// Recipe-frame point of an extrusion's profile plane: (u, v) at height w along `axis`.
Vec3d profile_point(Axis axis, Vec2d uv, double w);

/// Exact structural equality (every field, every double bit-equal): read(write(m)) == m.
bool models_equal(const ParametricModel& a, const ParametricModel& b);

/// A model sketch from a solved sketch: copies the dimensions into `parameters` and evaluates the
/// profile (sketch_profile). Error when the loops do not evaluate.
Expected<ModelSketch> make_model_sketch(const Sketch& solved, Vec2d translation, double scale,
                                        double fitted_iou = -1.0);

}  // namespace prismcad
