#pragma once
// Parametric variations of a template (paper appendix A.2): starting from the template's own parameter
// values, the flood visits parameter vectors on a grid of increments (each dimension's `step`) in order
// of distance from the start, with a priority queue as in Dijkstra's algorithm. Each visited vector is
// solved warm-started from the neighbour it was reached from. A vector whose solve fails, whose profile
// self-intersects, has loops touching, changes the loop's junction pattern (a corner flipping, a tangent
// joint turning into a corner: the template's design intent), or duplicates an accepted variation after
// normalising position and scale, is rejected and does not propagate. The flood stops when `count`
// variations are accepted or the queue is empty.

#include <map>
#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/common/progress.h"
#include "core/sketch/intersect.h"
#include "core/sketch/template_library.h"
#include "core/sketch/variations_io.h"

namespace prismcad {

struct VariationOptions {
  int default_count = -1;               ///< >= 0: replaces the library's default count (30)
  std::map<std::string, int> counts;    ///< per template name: overrides everything else
  int max_visits = 100000;              ///< per template: stop after this many solves
  double duplicate_tolerance = 1e-4;    ///< normalised (longest side 1) max coordinate difference
  double min_curve_length = 5e-3;       ///< reject curves shorter than this (relative to bbox diagonal)
  ProfileCheckOptions check;            ///< self-intersection / touching tolerances
};

/// Junction pattern of a profile: per loop, per junction, 'L' / 'R' (turn), 'T' (tangent), 'C' (cusp),
/// and '+' / '-' for each arc's sense. Variations keep their template's pattern.
std::string junction_signature(const Profile& p);

/// Normalised descriptor of a profile (bounding box moved to the origin, longest side scaled to 1):
/// the coordinates of every curve, in order. Two profiles of one template are duplicates when their
/// descriptors differ by less than a tolerance everywhere.
std::vector<double> normalized_descriptor(const Profile& p);

/// Checks that a solved instance of `tmpl` is a valid profile with the template's design intent: loops
/// build and close, no self-intersection or touching loops, the same junction pattern as the template at
/// its defaults. Error (Geometry) names the template and the failed check.
Status check_design_intent(const Sketch& tmpl, const Sketch& solved, const ProfileCheckOptions& opt = {});

/// Up to `count` variations of `tmpl` (index 0 is the template itself when it is valid).
/// Error when the template itself cannot be solved.
Expected<std::vector<SketchVariation>> generate_variations(const Sketch& tmpl, int count,
                                                           const VariationOptions& opt = {},
                                                           const Progress* progress = nullptr);

/// Variations of every template of the library, with each template's count.
Expected<VariationSet> generate_library_variations(const TemplateLibrary& lib, const VariationOptions& opt = {},
                                                   const Progress* progress = nullptr);

/// The count the options give template i of the library.
int variation_count_for(const TemplateLibrary& lib, size_t i, const VariationOptions& opt);

}  // namespace prismcad
