#include "app/asset_paths.h"

#include <filesystem>

namespace prismcad::app {

std::string asset_path(const std::string& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path candidates[] = {
      exe.parent_path() / "../../assets" / relative,
      fs::path(PRISMCAD_ASSETS_DIR) / relative,
  };
  for (const auto& c : candidates)
    if (fs::exists(c, ec)) return fs::weakly_canonical(c, ec).string();
  return (fs::path(PRISMCAD_ASSETS_DIR) / relative).string();
}

}  // namespace prismcad::app
