#include "app/sample_path.h"

#include <filesystem>

namespace prismcad::app {

std::string bundled_sample_path() {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path candidates[] = {
      exe.parent_path() / "../../assets/samples/bracket.npy",
      fs::path(PRISMCAD_ASSETS_DIR) / "samples/bracket.npy",
  };
  for (const auto& c : candidates)
    if (fs::exists(c, ec)) return fs::weakly_canonical(c, ec).string();
  return (fs::path(PRISMCAD_ASSETS_DIR) / "samples/bracket.npy").string();
}

}  // namespace prismcad::app
