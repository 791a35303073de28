#pragma once
// The template library: the constrained parametric sketches of assets/templates/, read from data.
//
// assets/templates/library.json lists the templates in a fixed order, each with the number of
// variations the flood generates by default:
//   { "format": "prismcad.template_library", "version": 1, "default_variations": 30,
//     "templates": [ {"file": "sketches/circle.json", "variations": 1},
//                    {"file": "sketches/rectangle.json", "variations": 1000},
//                    {"file": "sketches/l_shape.json"}, ... ] }     // no "variations": the default
// Each file is a sketch in the format of sketch_json.h. Reading needs no solver.

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/sketch/sketch.h"

namespace prismcad {

struct TemplateLibrary {
  std::string directory;           ///< folder holding library.json
  std::vector<Sketch> templates;   ///< in library order
  std::vector<int> variation_counts;  ///< per template; -1: use the default
  int default_variations = 30;

  /// Template called `name`, or nullptr.
  const Sketch* find(const std::string& name) const;
  /// Variation count of template i (its own, or the default).
  int variation_count(size_t i) const;
  /// Comma separated names, for error messages.
  std::string names() const;
};

/// Reads `directory`/library.json and every template it lists. Error names the file.
Expected<TemplateLibrary> load_template_library(const std::string& directory);

}  // namespace prismcad
