#pragma once
// The variations asset (assets/templates/variations.json): solved parametric variations of every
// template, stored as plain geometry so that code needing only shapes (training-data generation,
// rasterising, the retrieval index) reads it without the constraint solver.
//
// Schema (format "prismcad.sketch_variations", version 1):
//   { "format": "prismcad.sketch_variations", "version": 1,
//     "templates": [ {"name": "rectangle", "family": "rectangle", "parameters": ["width", "height"],
//                     "units": [0, 0], "count": 1000}, ... ],       // units: 0 length, 1 angle (deg)
//     "variations": [ {"t": "rectangle", "i": 0, "p": [40, 20],      // template, index, parameter values
//                      "loops": [ [curve, curve, ...], ... ]}, ... ] }  // loops[0] outer CCW, holes CW
//   curve: [1, x0, y0, x1, y1]                  line from (x0, y0) to (x1, y1)
//          [2, cx, cy, r, angle0, sweep]         arc, radians, sweep signed (positive CCW)
//          [3, cx, cy, r]                        full circle (CCW in an outer loop, CW in a hole)
// Geometry is in the template's sketch units, as solved (not normalised); values are rounded to
// 1e-6. Variation "i" counts from 0 within its template, in flood order (0 = the template's defaults).

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/sketch/geometry.h"
#include "core/sketch/sketch.h"

namespace prismcad {

struct VariationTemplateInfo {
  std::string name, family;
  std::vector<std::string> parameters;
  std::vector<DimensionUnit> units;
  int count = 0;  ///< variations stored for this template
};

struct SketchVariation {
  std::string template_name;
  int index = 0;
  std::vector<double> parameters;  ///< values in the order of VariationTemplateInfo::parameters
  Profile profile;
};

struct VariationSet {
  std::vector<VariationTemplateInfo> templates;
  std::vector<SketchVariation> variations;
};

/// Writes the asset atomically, one variation per line.
Status write_variations(const std::string& path, const VariationSet& set);
/// Serialised text (what write_variations writes).
std::string variations_to_text(const VariationSet& set);
/// Reads the asset. Error (Io/Format) names the file and the entry.
Expected<VariationSet> read_variations(const std::string& path);
Expected<VariationSet> variations_from_text(const std::string& text, const std::string& source);

}  // namespace prismcad
