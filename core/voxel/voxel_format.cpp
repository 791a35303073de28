#include "core/voxel/voxel_format.h"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/voxel/binvox_io.h"
#include "core/voxel/npy_io.h"

namespace prismcad {

const char* voxel_format_name(VoxelFormat f) {
  switch (f) {
    case VoxelFormat::Npy: return "npy";
    case VoxelFormat::Binvox: return "binvox";
    case VoxelFormat::Vti: return "vti";
    default: return "unknown";
  }
}

VoxelFormat detect_voxel_format(const std::string& b) {
  if (b.compare(0, 6, "\x93NUMPY") == 0) return VoxelFormat::Npy;
  if (b.compare(0, 7, "#binvox") == 0) return VoxelFormat::Binvox;
  size_t p = 0;
  if (b.compare(0, 3, "\xEF\xBB\xBF") == 0) p = 3;
  while (p < b.size() && std::isspace(static_cast<unsigned char>(b[p]))) ++p;
  if (b.compare(p, 5, "<?xml") == 0 || b.compare(p, 8, "<VTKFile") == 0) return VoxelFormat::Vti;
  return VoxelFormat::Unknown;
}

Expected<VoxelFormat> detect_voxel_format_of_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Error(ErrorKind::Io, path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error(ErrorKind::Io, path + ": cannot open: " + std::strerror(errno));
  std::string head(64, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  const VoxelFormat f = detect_voxel_format(head);
  if (f != VoxelFormat::Unknown) return f;
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  std::string what;
  if (head.empty()) what = "the file is empty";
  else if (ext == ".npy") what = "named .npy but not a NumPy file (wrong magic: it must start with \\x93NUMPY)";
  else if (ext == ".binvox") what = "named .binvox but not a binvox file (wrong magic: it must start with \"#binvox\")";
  else if (ext == ".vti") what = "named .vti but not VTK XML (it must start with \"<?xml\" or \"<VTKFile\")";
  else what = "unknown voxel format (expected .npy, .binvox or .vti content)";
  return Error(ErrorKind::Format, path + ": " + what);
}

Expected<VoxelGridFile> read_voxel_grid(const std::string& path, const VoxelReadOptions& opts) {
  Expected<VoxelFormat> fmt = detect_voxel_format_of_file(path);
  if (!fmt) return fmt.error();
  VoxelGridFile out;
  out.format = *fmt;
  if (*fmt == VoxelFormat::Npy) {
    NpyReadOptions o;
    o.max_voxels = opts.max_voxels;
    o.read_sidecar = opts.read_sidecar;
    o.validate = opts.validate;
    o.validate_options = opts.validate_options;
    Expected<NpyGrid3> g = read_npy_grid3(path, o);
    if (!g) return g.error();
    out.sdf = std::move(g->sdf);
    out.from_occupancy = g->from_occupancy;
    return out;
  }
  if (*fmt == VoxelFormat::Binvox) {
    BinvoxReadOptions o;
    o.max_voxels = opts.max_voxels;
    o.validate = opts.validate;
    o.validate_options = opts.validate_options;
    Expected<Grid3f> g = read_binvox(path, o);
    if (!g) return g.error();
    out.sdf = std::move(*g);
    out.from_occupancy = true;
    return out;
  }
  return Error(ErrorKind::Unsupported, path + ": .vti (VTK image data) is read by the input loader (core/input, "
                                              "with VTK), not by read_voxel_grid");
}

}  // namespace prismcad
