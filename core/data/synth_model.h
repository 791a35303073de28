#pragma once
// A synthetic part as exact geometry: for each extrusion of a recipe (core/recipe/recipe.h), its
// profile loops and its start and end planes. Designing a part (design_model) follows what real parts
// look like: extrusion 0 is a large base profile (plates are common), later extrusions are bosses on its
// top face, pockets and through holes inside its footprint, taller parts on a common base, walls and
// brackets joined along x or y, slots and side holes cut along x or y, trims by intersection; every
// shared plane of the recipe is the same number.
//
// Frame: the recipe frame in canonical voxel units (the 64³ grid covers [0, 64]³). The profile of an
// extrusion along axis a lives in the plane (u, v) = profile_axes(a): along z, (x, y); along x, (y, z);
// along y, (z, x). Planes are coordinates along a. normalize_model() then centres the part and scales
// its longest side to 60 voxels (the canonical frame of the inputs: margin 2), and snaps planes to
// integers (the envelope targets are per-slice binaries, so integer planes are represented exactly and
// the input SDF's faces lie exactly where the target's slices change).

#include <string>
#include <utility>
#include <vector>

#include "core/common/expected.h"
#include "core/data/synth_loops.h"
#include "core/recipe/recipe.h"
#include "core/sketch/geometry.h"

namespace prismcad {

struct SynthLoop {
  Loop2 loop;                 ///< profile-plane coordinates, CCW
  bool hole = false;          ///< a hole of the first outer loop (stored CCW; made CW in the Profile)
  std::string family, template_name;
};

struct SynthExtrusion {
  std::vector<SynthLoop> loops;  ///< outer loops and holes, 1..3
  double start = 0, end = 0;     ///< planes along the extrusion axis, voxel units
};

struct SynthModel {
  int recipe = 0;
  std::vector<SynthExtrusion> extrusions;  ///< one per extrusion of the recipe
};

/// Profile of an extrusion: outer loops CCW (the first one first), holes CW. Even-odd filling gives
/// the region.
Profile extrusion_profile(const SynthExtrusion& e);

struct DesignOptions {
  double clearance = 2.5;          ///< min distance between loops of one profile, voxels (>= 2 required)
  double base_hole_chance = 0.5;   ///< recipe A: chance of holes in the base (other recipes: 0.3)
  double second_hole_chance = 0.35;///< given one hole, chance of a second
  double symmetric_holes = 0.4;    ///< given two holes, chance they mirror each other (bolt patterns)
  double second_outer_chance = 0.2;///< bosses / pockets: chance of a second disjoint component
  double plate_chance = 0.45;      ///< base: plate (3..10 voxels thick before normalisation)
  double tall_chance = 0.2;        ///< base: tall (30..60); otherwise a block (10..30)
  double through_chance = 0.4;     ///< cuts from a face: chance of going through
  bool mirror = true;              ///< mirror loops (with 90° turns) at random
  int placement_tries = 30;        ///< attempts to place a hole or a second component
};

/// Designs a part for `recipe` (index 0..17). Pure function of the generator state.
/// Error (InvalidValue) when the design could not be completed (the caller retries).
Expected<SynthModel> design_model(int recipe, const LoopLibrary& lib, SynthRng& rng, const DesignOptions& opt = {});

struct SynthNormalizeOptions {
  double lo = 2, hi = 62;     ///< the part's longest side spans [lo, hi]; other axes centred
  double plane_step = 1.0;    ///< planes snapped to multiples of this (0: not snapped)
};

/// Bounding box (x, y, z) of the solid the model describes, from its extrusions' exact bounds: the
/// union of the new / join extrusions, clipped by the intersections (cuts are ignored: they only
/// remove). Returns {lo, hi}.
std::pair<Vec3d, Vec3d> model_bounds(const SynthModel& m);

/// Centres and scales the model into the canonical frame, snaps planes and re-applies the recipe's
/// shared planes (each extrusion's start/end taken from the extrusion that owns the shared array),
/// clamps planes to [0, 64].
void normalize_model(SynthModel& m, const SynthNormalizeOptions& opt = {});

/// Makes shared planes identical: every extrusion's start and end are set from the plane that the
/// recipe's decoded array stands for (e.g. S1 = E0 copies extrusion 0's end into extrusion 1's start).
void apply_shared_planes(SynthModel& m);

}  // namespace prismcad
