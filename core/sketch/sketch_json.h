#pragma once
// JSON form of a Sketch (templates under assets/templates/sketches/, and solved instances).
//
// Schema (format "prismcad.sketch", version 1):
//   { "format": "prismcad.sketch", "version": 1,
//     "name": "l_shape", "family": "l_shape", "description": "...",
//     "free_dof": 2,                       // DOF left with every dimension applied (translation)
//     "anchor": "p0",                      // point held fixed when solving (optional, default point 0)
//     "points":  [["p0", x, y], ...],
//     "lines":   [["l0", "p0", "p1"], ["axis", "p4", "p5", "construction"], ...],
//     "arcs":    [["a0", "centre", "start", "end"], ...],      // CCW from start to end
//     "circles": [["c0", "centre", radius], ...],
//     "dimensions": [{"name": "width", "unit": 0, "value": 40, "min": 5, "max": 200, "step": 4,
//                     "description": "..."}, ...],            // unit 0 length, 1 angle (degrees)
//     "constraints": [{"type": 2, "on": ["l0"]},
//                     {"type": 13, "on": ["l0"], "dim": "width"},
//                     {"type": 16, "on": ["l0", "l1"], "value": 120}, ...],
//     "loops": [["l0", "a0", "l1", ...], ["c0"]] }             // first outer, then holes
// Enum fields ("type" = ConstraintKind, "unit" = DimensionUnit) are written as their explicit integer
// values; the reader also accepts the names ("horizontal", "length") so templates can be written by
// hand. Entities are referred to by name; unnamed entities get "p3", "l0", "a1", "c0".

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/common/expected.h"
#include "core/sketch/sketch.h"

namespace prismcad {

/// Sketch -> JSON (integers for enums, full double precision: read(write(s)) == s).
nlohmann::json sketch_to_json(const Sketch& s);
/// JSON -> Sketch, validated. `source` names the file or stage in error messages.
Expected<Sketch> sketch_from_json(const nlohmann::json& j, const std::string& source);

/// Text forms (pretty-printed with indent 1 when `pretty`).
std::string sketch_to_json_text(const Sketch& s, bool pretty = true);
Expected<Sketch> sketch_from_json_text(const std::string& text, const std::string& source);

/// Reads a template file; writes one atomically.
Expected<Sketch> read_sketch_file(const std::string& path);
Status write_sketch_file(const std::string& path, const Sketch& s);

/// Exact structural equality (names, coordinates, constraints, dimensions, loops).
bool sketches_equal(const Sketch& a, const Sketch& b);

}  // namespace prismcad
