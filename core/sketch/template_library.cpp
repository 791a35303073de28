#include "core/sketch/template_library.h"

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/sketch/sketch_json.h"

namespace prismcad {

const Sketch* TemplateLibrary::find(const std::string& name) const {
  for (const auto& t : templates)
    if (t.name == name) return &t;
  return nullptr;
}

int TemplateLibrary::variation_count(size_t i) const {
  return i < variation_counts.size() && variation_counts[i] >= 0 ? variation_counts[i] : default_variations;
}

std::string TemplateLibrary::names() const {
  std::string s;
  for (const auto& t : templates) s += (s.empty() ? "" : ", ") + t.name;
  return s;
}

Expected<TemplateLibrary> load_template_library(const std::string& directory) {
  const std::string path = directory + "/library.json";
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  nlohmann::json j = nlohmann::json::parse(*bytes, nullptr, false);
  if (j.is_discarded()) return Error(ErrorKind::Format, path + ": not valid JSON");
  TemplateLibrary lib;
  lib.directory = directory;
  try {
    if (j.value("format", std::string()) != "prismcad.template_library")
      return Error(ErrorKind::Format, path + ": format is not prismcad.template_library");
    lib.default_variations = j.value("default_variations", 30);
    for (const auto& e : j.at("templates")) {
      std::string file = directory + "/" + e.at("file").get<std::string>();
      auto s = read_sketch_file(file);
      if (!s) return s.error();
      if (s->name.empty()) return Error(ErrorKind::Format, file + ": template has no name");
      if (lib.find(s->name)) return Error(ErrorKind::Format, file + ": template name '" + s->name + "' used twice");
      lib.templates.push_back(std::move(*s));
      lib.variation_counts.push_back(e.value("variations", -1));
    }
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, path + ": " + e.what());
  }
  return lib;
}

}  // namespace prismcad
