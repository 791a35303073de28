// prismcad templates list | render | variations (see cmd_templates.h).
#include "app/cmd_templates.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

// PNG encoding. Static functions, so another file of the program may include stb_image_write too.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "app/cli_common.h"
#include "core/common/atomic_file.h"
#include "core/sketch/sketch_draw.h"
#include "core/sketch/solver.h"
#include "core/sketch/template_library.h"
#include "core/sketch/variations.h"
#include "core/sketch/variations_io.h"

namespace prismcad::app {
namespace {

std::string default_templates_dir() {
#ifdef PRISMCAD_ASSETS_DIR
  return std::string(PRISMCAD_ASSETS_DIR) + "/templates";
#else
  return "assets/templates";
#endif
}

struct TemplatesArgs {
  std::string dir = default_templates_dir();
  // render
  std::string name;
  std::vector<std::string> sets;
  std::string out;
  int size = 640;
  // variations
  int per_template = -1;
  std::vector<std::string> counts;
  std::string variations_out;
};

Expected<std::pair<std::string, double>> parse_assignment(const std::string& s, const char* what) {
  auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0)
    return Error(ErrorKind::InvalidValue, std::string(what) + " '" + s + "' is not of the form name=value");
  std::string name = s.substr(0, eq), value = s.substr(eq + 1);
  try {
    size_t used = 0;
    double v = std::stod(value, &used);
    if (used != value.size()) throw std::invalid_argument(value);
    return std::make_pair(name, v);
  } catch (const std::exception&) {
    return Error(ErrorKind::InvalidValue, std::string(what) + " '" + s + "': '" + value + "' is not a number");
  }
}

int run_list(const TemplatesArgs& a) {
  auto lib = load_template_library(a.dir);
  if (!lib) return report_error(lib.error());
  std::map<std::string, int> stored;
  if (auto vs = read_variations(a.dir + "/variations.json"))
    for (const auto& t : vs->templates) stored[t.name] = t.count;
  std::printf("%-32s %-20s %4s %10s  %s\n", "name", "family", "DOF", "variations", "parameters");
  for (size_t i = 0; i < lib->templates.size(); ++i) {
    const Sketch& t = lib->templates[i];
    Sketch s = t;
    SolveOptions opt;
    opt.anchor = false;
    auto rep = solve_sketch(s, opt);
    std::string dof = rep && rep->solved() ? std::to_string(rep->dof) : "fail";
    auto it = stored.find(t.name);
    std::string count = it != stored.end() ? std::to_string(it->second) : std::to_string(variation_count_for(*lib, i, {})) + "*";
    std::string params;
    for (const auto& d : t.dimensions) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "%s%s=%g[%g,%g]%s", params.empty() ? "" : " ", d.name.c_str(), d.value, d.min, d.max,
                    d.unit == DimensionUnit::Angle ? "deg" : "");
      params += buf;
    }
    std::printf("%-32s %-20s %4s %10s  %s\n", t.name.c_str(), t.family.c_str(), dof.c_str(), count.c_str(), params.c_str());
  }
  std::printf("%zu templates. DOF: left after solving without the anchor point (2 = translation only).\n"
              "Variations: from variations.json (* = not generated yet: the configured count).\n",
              lib->templates.size());
  return kExitOk;
}

int run_render(const TemplatesArgs& a) {
  auto lib = load_template_library(a.dir);
  if (!lib) return report_error(lib.error());
  const Sketch* t = lib->find(a.name);
  if (!t) return report_error(Error(ErrorKind::InvalidValue, "unknown template '" + a.name + "' (templates: " + lib->names() + ")"));
  std::vector<std::pair<std::string, double>> values;
  for (const auto& s : a.sets) {
    auto v = parse_assignment(s, "--set");
    if (!v) return report_error(v.error());
    values.push_back(*v);
  }
  auto s = instantiate_template(*t, values);
  if (!s) return report_error(s.error());
  if (auto st = check_design_intent(*t, *s); !st) return report_error(st.error());
  DrawOptions opt;
  opt.size = a.size;
  opt.margin = std::max(20, a.size / 8);
  RgbImage img = draw_sketch(*s, opt);
  std::string png;
  auto sink = [](void* ctx, void* data, int n) { static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size_t(n)); };
  if (!stbi_write_png_to_func(sink, &png, img.width, img.height, 3, img.rgb.data(), img.width * 3))
    return report_error(Error(ErrorKind::Io, "cannot encode PNG for " + a.out));
  if (auto st = write_file_atomic(a.out, png); !st) return report_error(st.error());
  std::printf("%s: %s\n", a.out.c_str(), t->name.c_str());
  for (const auto& d : s->dimensions) std::printf("  %s = %g\n", d.name.c_str(), d.value);
  return kExitOk;
}

int run_variations(const TemplatesArgs& a) {
  auto lib = load_template_library(a.dir);
  if (!lib) return report_error(lib.error());
  VariationOptions opt;
  opt.default_count = a.per_template;
  for (const auto& c : a.counts) {
    auto v = parse_assignment(c, "--count");
    if (!v) return report_error(v.error());
    if (!lib->find(v->first)) return report_error(Error(ErrorKind::InvalidValue, "--count: unknown template '" + v->first + "'"));
    if (v->second < 0) return report_error(Error(ErrorKind::InvalidValue, "--count " + c + ": the count must be >= 0"));
    opt.counts[v->first] = int(v->second);
  }
  auto t0 = std::chrono::steady_clock::now();
  auto set = generate_library_variations(*lib, opt);
  if (!set) return report_error(set.error());
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string out = a.variations_out.empty() ? a.dir + "/variations.json" : a.variations_out;
  if (auto st = write_variations(out, *set); !st) return report_error(st.error());
  for (size_t i = 0; i < set->templates.size(); ++i)
    std::printf("%-32s %5d / %d\n", set->templates[i].name.c_str(), set->templates[i].count, variation_count_for(*lib, i, opt));
  std::printf("total %zu variations of %zu templates in %.2f s -> %s\n", set->variations.size(), set->templates.size(), secs, out.c_str());
  return kExitOk;
}

}  // namespace

void register_templates_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<TemplatesArgs>();
  CLI::App* cmd = app.add_subcommand("templates", "The constrained sketch template library: list, render, variations");
  cmd->require_subcommand(1);
  cmd->add_option("--dir", args->dir, "Template library folder (holding library.json)")->capture_default_str();

  CLI::App* list = cmd->add_subcommand("list", "Name, family, DOF, variation count and parameters of every template");
  list->callback([args, &exit_code] { exit_code = run_list(*args); });

  CLI::App* render = cmd->add_subcommand("render", "Solve a template and draw it with constraints and dimensions (PNG)");
  render->add_option("name", args->name, "Template name")->required();
  render->add_option("--set", args->sets, "Parameter value, name=value (repeatable)");
  render->add_option("-o,--output", args->out, "Output PNG")->required();
  render->add_option("--size", args->size, "Image size, pixels")->capture_default_str()->check(CLI::Range(64, 4096));
  render->callback([args, &exit_code] { exit_code = run_render(*args); });

  CLI::App* vars = cmd->add_subcommand("variations", "Generate the parametric variations asset");
  vars->add_option("--per-template", args->per_template,
                   "Variations per template without a count of its own in library.json (default 30; "
                   "rectangle 1000 and circle 1 keep theirs)");
  vars->add_option("--count", args->counts, "Count for one template, name=N (repeatable; overrides everything)");
  vars->add_option("-o,--output", args->variations_out, "Output file (default DIR/variations.json)");
  vars->callback([args, &exit_code] { exit_code = run_variations(*args); });
}

}  // namespace prismcad::app
