#pragma once
// JSON form of a ParametricModel (format "prismcad.parametric_model", version 1). The schema is in
// core/model/README.md. Doubles are written with the shortest round-trip representation, so
// model_from_json(model_to_json(m)) is bit-exact (models_equal). Enums are written as their explicit
// integer values (Axis, BoolOp, CurveKind, and the sketch's own enums); the reader also accepts names.

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/common/expected.h"
#include "core/model/parametric_model.h"

namespace prismcad {

nlohmann::json model_to_json(const ParametricModel& m);
/// Parses and validates (validate_model). `source` (a file name) starts every error message, which
/// also names the field: "m.json: extrusions[1].sketches[0].placement.scale: expected a number".
Expected<ParametricModel> model_from_json(const nlohmann::json& j, const std::string& source);

std::string model_to_json_text(const ParametricModel& m, bool pretty = true);
Expected<ParametricModel> model_from_json_text(const std::string& text, const std::string& source);

/// Reads a model file; writes one atomically (temporary file, then rename).
Expected<ParametricModel> read_model_file(const std::string& path);
Status write_model_file(const std::string& path, const ParametricModel& m);

}  // namespace prismcad
