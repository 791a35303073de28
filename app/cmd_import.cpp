// prismcad import deepcad|fusion IN.json -o OUT.npy [...]: see cmd_import.h.
#include "app/cmd_import.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/cli_common.h"
#include "core/cad/sequence_build.h"
#include "core/data/import_cad_json.h"
#include "core/input/load_input.h"
#include "core/voxel/npy_io.h"

namespace prismcad::app {
namespace {

struct ImportArgs {
  std::string format, input, output, target, step;
  double round = 0;
  int res = 64;
  double margin = 2.0;
  bool strict = false;
};

// Removes the files already written when a later step fails, so a failed run leaves none.
struct WrittenFiles {
  std::vector<std::string> paths;
  bool keep = false;
  ~WrittenFiles() {
    if (keep) return;
    for (const auto& p : paths) {
      std::error_code ec;
      std::filesystem::remove(p, ec);
      std::filesystem::remove(npy_sidecar_path(p), ec);
    }
  }
};

int run_import(const ImportArgs& a) {
  auto fmt = cad_json_format_from_name(a.format);
  if (!fmt) return report_error(fmt.error());
  if (a.output == a.target || (!a.step.empty() && (a.step == a.output || a.step == a.target)))
    return report_error(Error(ErrorKind::InvalidValue, "the output paths must differ (-o, --target, --step)"));
  CadImportOptions iopt;
  iopt.skip_empty_features = !a.strict;
  auto seq = read_cad_json(a.input, *fmt, iopt);
  if (!seq) return report_error(seq.error());
  auto solid = build_sequence(*seq);
  if (!solid) return report_error(solid.error());
  for (const auto& w : solid->warnings) std::fprintf(stderr, "prismcad: warning: %s: %s\n", a.input.c_str(), w.c_str());
  if (!solid->valid)
    return report_error(Error(ErrorKind::Geometry, a.input + ": the built solid is not valid: " + solid->failed_check));
  ImportGridOptions gopt;
  gopt.resolution = a.res;
  gopt.margin = a.margin;
  gopt.round_radius_voxels = a.round;
  auto grids = voxelize_sequence_solid(*solid, gopt);
  if (!grids) return report_error(grids.error().context(a.input));

  WrittenFiles written;
  if (Status st = write_grid(a.output, grids->input_sdf); !st) return report_error(st.error());
  written.paths.push_back(a.output);
  if (!a.target.empty()) {
    if (Status st = write_npy(a.target, grids->target); !st) return report_error(st.error());
    written.paths.push_back(a.target);
  }
  if (!a.step.empty()) {
    if (Status st = write_sequence_step(*solid, a.step); !st) return report_error(st.error());
    written.paths.push_back(a.step);
  }
  written.keep = true;

  const Box3d& b = solid->bounds;
  std::printf("imported %s (%s): %d extrude features, %d solid(s), %d faces, valid\n", a.input.c_str(),
              cad_json_format_name(*fmt), solid->features_built, solid->solid_count, solid->face_count);
  std::printf("volume %.6g mm^3, area %.6g mm^2, bounds [%g, %g, %g] - [%g, %g, %g] mm\n", solid->volume, solid->area,
              b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z);
  const SequenceReference& r = seq->reference;
  const double s = seq->mm_per_unit;
  if (r.volume) std::printf("file's volume %.6g mm^3 (%.6g %s^3)\n", *r.volume * s * s * s, *r.volume, seq->length_unit.c_str());
  if (r.bounding_box)
    std::printf("file's bounds [%g, %g, %g] - [%g, %g, %g] mm\n", r.bounding_box->lo.x * s, r.bounding_box->lo.y * s,
                r.bounding_box->lo.z * s, r.bounding_box->hi.x * s, r.bounding_box->hi.y * s, r.bounding_box->hi.z * s);
  const CanonicalTransform& t = grids->transform;
  std::printf("wrote %s: %d^3 canonical SDF%s; x_mm = [%g, %g, %g] + %g * x_canonical\n", a.output.c_str(), a.res,
              a.round > 0 ? (", rounded by " + std::to_string(a.round) + " voxels").c_str() : "", t.offset.x, t.offset.y,
              t.offset.z, t.scale);
  if (!a.target.empty())
    std::printf("wrote %s: target occupancy, %.0f voxels inside (solid %.1f voxels^3)\n", a.target.c_str(),
                grids->target_inside_voxels, grids->solid_volume_voxels);
  if (!a.step.empty()) std::printf("wrote %s\n", a.step.c_str());
  return kExitOk;
}

}  // namespace

void register_import_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ImportArgs>();
  auto* cmd = app.add_subcommand("import", "Import a DeepCAD or Fusion 360 Gallery JSON model as canonical SDF grids");
  cmd->add_option("format", args->format, "deepcad or fusion")->required()->check(CLI::IsMember({"deepcad", "fusion", "fusion360"}));
  cmd->add_option("input", args->input, "The JSON file")->required();
  cmd->add_option("-o,--output", args->output, "Input SDF grid (.npy, .binvox or .vti), canonical frame")->required();
  cmd->add_option("--target", args->target, "Unrounded target occupancy (.npy, uint8)");
  cmd->add_option("--step", args->step, "The built solid as STEP (mm)");
  cmd->add_option("--round", args->round, "Round the input SDF by R voxels (0: none)")->check(CLI::Range(0.0, 32.0));
  cmd->add_option("--res", args->res, "Voxels per axis")->check(CLI::Range(8, 512));
  cmd->add_option("--margin", args->margin, "Empty voxels around the part per side")->check(CLI::Range(0.0, 100.0));
  cmd->add_flag("--strict", args->strict, "Fail on features the importer would skip (extrudes without profiles)");
  cmd->callback([args, &exit_code] { exit_code = run_import(*args); });
}

}  // namespace prismcad::app
