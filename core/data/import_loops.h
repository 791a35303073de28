#pragma once
// SequenceProfile loops of imported sketches: chaining curves head to tail, signed areas with exact arc
// segments, and choosing the outer loop of a profile (see core/data/cad_sequence.h for the conventions).
//
// Source files list a loop's curves as a connected chain whose individual curves may run either way
// (DeepCAD) and do not always say which loop is the outer one (DeepCAD's is_outer is always true).
// chain_loop() orders and flips the curves so each one starts where the previous one ended (within a
// tolerance) and snaps the shared end points together exactly, so a CAD kernel sees closed wires.
// arrange_profile() then puts the outer loop first (the one of largest area), checks that the holes
// lie inside it, and orients the outer loop counter-clockwise and the holes clockwise.
// All coordinates are sketch-local 2D, in the source's length unit.

#include <optional>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/data/cad_sequence.h"

namespace prismcad {

/// Orders and flips `curves` into a closed head-to-tail loop; end points closer than `tolerance`
/// are treated as one and snapped together. A single circle is a loop by itself. Lines shorter than
/// `tolerance` are dropped. Errors (prefixed with `what`): no curves, a circle mixed with other
/// curves, a chain that breaks (no curve continues from an end point) or does not close, zero area.
Expected<SequenceLoop> chain_loop(std::vector<ProfileCurve> curves, double tolerance, const std::string& what);

/// Signed area of a closed head-to-tail loop (positive counter-clockwise), arcs exact.
double loop_signed_area(const SequenceLoop& loop);

/// Signed sweep of an arc (radians, positive counter-clockwise) from its three points.
double arc_sweep(const ProfileCurve& arc);

/// Reverses a loop's direction (curve order and each curve's ends); updates signed_area.
void reverse_loop(SequenceLoop& loop);

/// Puts the outer loop first (the loop of largest absolute area: the files' is_outer flags are not
/// needed, and DeepCAD's are meaningless), orients it counter-clockwise and the holes clockwise, and checks every hole lies
/// inside the outer loop (within `tolerance`). Errors name the profile: no loops, a hole outside.
Status arrange_profile(SequenceProfile& profile, double tolerance);

/// Points along a loop (each arc and circle sampled with `segments_per_turn` per full turn).
std::vector<Vec2d> loop_polygon(const SequenceLoop& loop, int segments_per_turn = 64);

}  // namespace prismcad
