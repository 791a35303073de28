#pragma once
// Extrusion planes from decoded envelope arrays (paper section 4.4): each plane is a zero crossing of
// its envelope array, located to sub-voxel precision by linear interpolation between slice centres.
//
// Frames and units (core/recipe/recipe.h): an envelope array has n entries (n = 64); entry k is the
// logit of slice k, which covers [k, k+1] along the extrusion axis in voxel units, so its value sits at
// coordinate k + 0.5. The extrusion's start array (sign * arrays[start.array]) is positive below the
// start plane and negative above it; the end array is negative below the end plane and positive above.
//
// Candidates: a start candidate is every coordinate where the start array goes from >= threshold to
// < threshold walking upwards (linear interpolation between the two slice centres), plus 0 when slice 0
// is already inside; an end candidate is every coordinate where the end array goes from < threshold to
// >= threshold, plus n when the last slice is still inside. With several candidates the pair with
// start < end that makes the extrusion longest is chosen (paper).
//
// Shared planes: planes are resolved per decoded array, not per extrusion, so a shared plane
// ("S1 = E0") is computed once and both extrusions use the same value. Extrusions are resolved in
// recipe order; when one of an extrusion's arrays was already resolved by an earlier extrusion it is
// kept and the other end is chosen to make this extrusion longest.

#include <utility>
#include <vector>

#include "core/common/expected.h"
#include "core/recipe/recipe.h"

namespace prismcad {

struct PlaneOptions {
  float threshold = 0.0f;  ///< logit of the plane (0: the decision boundary)
};

/// Crossing coordinates (voxel units, ascending) of an array used as a start array (sign applied).
std::vector<double> start_plane_candidates(const std::vector<float>& start_array, const PlaneOptions& opt = {});
/// Crossing coordinates (ascending) of an array used as an end array (sign applied).
std::vector<double> end_plane_candidates(const std::vector<float>& end_array, const PlaneOptions& opt = {});

struct RecipePlanes {
  std::vector<double> array_planes;                    ///< per decoded array (recipe.arrays order)
  std::vector<std::pair<double, double>> extrusions;   ///< per extrusion (start, end), voxel units
};

/// Planes of every extrusion of `recipe` from its decoded arrays (recipe.num_arrays() arrays, each of
/// the same length n). Error (InvalidValue) for wrong sizes, or naming the extrusion when its arrays
/// give no start < end pair.
Expected<RecipePlanes> extrusion_planes(const Recipe& recipe, const std::vector<std::vector<float>>& arrays,
                                        const PlaneOptions& opt = {});

}  // namespace prismcad
