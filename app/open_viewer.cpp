#include "app/open_viewer.h"

#include <cstdio>
#include <filesystem>

#include "app/cli_common.h"
#include "app/viewer.h"
#include "core/input/load_input.h"
#include "core/mesh/marching_cubes.h"

namespace prismcad::app {

std::string bundled_sample_path() {
  // Installed next to the binary's source tree: build/bin/prismcad -> assets/samples/.
  std::error_code ec;
  auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::filesystem::path candidates[] = {
      exe.parent_path() / "../../assets/samples/bracket.npy",
      std::filesystem::path(PRISMCAD_ASSETS_DIR) / "samples/bracket.npy",
  };
  for (const auto& c : candidates)
    if (std::filesystem::exists(c, ec)) return std::filesystem::weakly_canonical(c).string();
  return (std::filesystem::path(PRISMCAD_ASSETS_DIR) / "samples/bracket.npy").string();
}

int open_viewer(const std::string& file, int max_frames) {
  std::string path = file.empty() ? bundled_sample_path() : file;
  auto in = load_input(path);
  if (!in) return report_error(in.error());
  auto mesh = marching_cubes(in->sdf);
  if (!mesh) return report_error(mesh.error().context(path));
  ViewerOptions opt;
  opt.title = "prismcad - " + std::filesystem::path(path).filename().string();
  opt.max_frames = max_frames;
  if (auto st = run_viewer(*mesh, opt); !st) return report_error(st.error());
  return kExitOk;
}

}  // namespace prismcad::app
