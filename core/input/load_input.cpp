#include "core/input/load_input.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/cad/step_read.h"
#include "core/common/atomic_file.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/voxelize.h"
#include "core/mesh/vti_io.h"
#include "core/voxel/binvox_io.h"
#include "core/voxel/grid_validate.h"
#include "core/voxel/npy_io.h"

namespace prismcad {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool looks_like_step(const std::string& head) {
  // ISO 10303-21 files open with "ISO-10303-21;" (after optional whitespace).
  size_t i = head.find_first_not_of(" \t\r\n");
  return i != std::string::npos && head.compare(i, 13, "ISO-10303-21;") == 0;
}

/// The whole file (binary STL is recognised by its size, so a prefix is not enough).
Expected<std::string> read_all(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Error(ErrorKind::Io, path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) return Error(ErrorKind::Io, path + ": is a directory, not a file");
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  if (bytes->empty()) return Error(ErrorKind::Format, path + ": the file is empty");
  return bytes;
}

/// Voxelizes a mesh into the requested frame: explicit bounds or the canonical frame in world units.
Status voxelize_into(const TriMesh& mesh, const InputOptions& options, LoadedInput& out) {
  Expected<VoxelizeResult> vox = Error("unset");
  if (options.bounds) {
    vox = voxelize_in_bounds(mesh, *options.bounds, options.resolution);
  } else {
    auto frame = canonical_frame(mesh_bounds(mesh), options.resolution, options.margin);
    if (!frame) return frame.error().context(out.path);
    vox = voxelize(mesh, frame->world);
  }
  if (!vox) return vox.error().context(out.path);
  out.sdf = std::move(vox->sdf);
  for (auto& w : vox->warnings) out.warnings.push_back(std::move(w));
  if (vox->inside_voxels == 0)
    return Error(ErrorKind::InvalidValue, out.path + ": voxelizing gave a grid with nothing inside (an open or inside-out mesh?)");
  return {};
}

Expected<InputFormat> detect_from_bytes(const std::string& bytes, const std::string& path) {
  const std::string head = bytes.substr(0, 512);
  VoxelFormat vf = detect_voxel_format(head);
  if (vf != VoxelFormat::Unknown) return InputFormat{InputKind::VoxelGrid, voxel_format_name(vf)};
  if (looks_like_step(head)) return InputFormat{InputKind::Step, "step"};
  MeshFormat mf = detect_mesh_format(bytes, path);
  if (mf != MeshFormat::Unknown) return InputFormat{InputKind::Mesh, mesh_format_name(mf)};
  std::string ext = lower_extension(path);
  return Error(ErrorKind::Format, path + ": not a supported model file (expected .npy, .binvox, .vti, STL, OBJ, PLY or STEP content" +
                                      (ext.empty() ? std::string(")") : "; the extension " + ext + " did not match the content)"));
}

}  // namespace

Expected<InputFormat> detect_input_format(const std::string& path) {
  auto bytes = read_all(path);
  if (!bytes) return bytes.error();
  return detect_from_bytes(*bytes, path);
}

Expected<LoadedInput> load_input(const std::string& path, const InputOptions& options) {
  auto bytes = read_all(path);
  if (!bytes) return bytes.error();
  auto fmt = detect_from_bytes(*bytes, path);
  if (!fmt) return fmt.error();
  LoadedInput out;
  out.path = path;
  out.kind = fmt->kind;
  out.format = fmt->name;
  if (out.format == "npy" || out.format == "binvox") {
    auto g = read_voxel_grid(path, options.voxel);
    if (!g) return g.error();
    out.sdf = std::move(g->sdf);
    out.from_occupancy = g->from_occupancy;
    return out;
  }
  if (out.format == "vti") {
    VtiReadOptions vo;
    vo.max_voxels = options.voxel.max_voxels;
    vo.validate = options.voxel.validate;
    vo.validate_options = options.voxel.validate_options;
    auto g = read_vti(path, vo);
    if (!g) return g.error();
    out.sdf = std::move(g->sdf);
    out.from_occupancy = g->from_occupancy;
    return out;
  }
  if (out.kind == InputKind::Step) {
    StepReadOptions so;
    so.relative_deflection = options.step_relative_deflection;
    auto s = read_step(path, so);
    if (!s) return s.error();
    out.mesh = std::move(s->mesh);
    out.solid_volume = s->volume;
    out.solid = s->solid;
    for (auto& w : s->warnings) out.warnings.push_back(std::move(w));
  } else {
    auto m = parse_mesh(*bytes, path, options.mesh);  // the bytes already read: no second read
    if (!m) return m.error();
    out.mesh = std::move(*m);
  }
  if (auto st = voxelize_into(out.mesh, options, out); !st) return st.error();
  return out;
}

Status write_grid(const std::string& path, const Grid3f& sdf) {
  std::string ext = lower_extension(path);
  if (ext == ".npy") {
    NpyWriteOptions o;
    o.write_sidecar = !(sdf.origin() == Vec3d{0, 0, 0} && sdf.spacing() == Vec3d{1, 1, 1});
    return write_npy(path, sdf, o);
  }
  if (ext == ".binvox") return write_binvox(path, sdf);
  if (ext == ".vti") return write_vti(path, sdf);
  return Error(ErrorKind::Unsupported, path + ": cannot write grids with extension '" + ext + "' (use .npy, .binvox or .vti)");
}

}  // namespace prismcad
