#include "core/input/load_input.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/align/principal_frame.h"
#include "core/cad/step_read.h"
#include "core/common/atomic_file.h"
#include "core/mesh/fine_voxelize.h"
#include "core/mesh/marching_cubes.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/voxelize.h"
#include "core/mesh/vti_io.h"
#include "core/voxel/binvox_io.h"
#include "core/voxel/grid_validate.h"
#include "core/voxel/normalize.h"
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

constexpr double kPi = 3.14159265358979323846;

/// Taubin smoothing (lambda 0.5, mu -0.53, `rounds` pairs of steps) over the vertices' edge
/// neighbours: averages vertex noise out of the normals while keeping the part's size. Only the frame
/// is found on it; the mesh voxelized is the input's.
TriMesh smoothed(const TriMesh& mesh, int rounds) {
  const size_t n = mesh.vertices.size();
  std::vector<std::vector<int>> nb(n);
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      if (a < 0 || b < 0 || size_t(a) >= n || size_t(b) >= n) continue;
      nb[size_t(a)].push_back(b);
      nb[size_t(b)].push_back(a);
    }
  for (auto& v : nb) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  TriMesh out = mesh;
  std::vector<Vec3d> next(n);
  for (int r = 0; r < 2 * rounds; ++r) {
    const double f = (r % 2 == 0) ? 0.5 : -0.53;
    for (size_t i = 0; i < n; ++i) {
      if (nb[i].empty()) {
        next[i] = out.vertices[i];
        continue;
      }
      Vec3d mean{0, 0, 0};
      for (int j : nb[i]) mean = mean + out.vertices[size_t(j)];
      mean = mean / double(nb[i].size());
      next[i] = out.vertices[i] + (mean - out.vertices[i]) * f;
    }
    out.vertices.swap(next);
  }
  return out;
}

/// The alignment stage: finds (Auto) or takes (Given) the rotation, and turns the mesh when there is
/// one. `mesh` is replaced by the aligned copy only when it is rotated.
Status align_input(const TriMesh& mesh, const InputOptions& options, LoadedInput& out, TriMesh& aligned) {
  InputAlignment& al = out.alignment;
  al.mode = options.align;
  if (options.align == AlignMode::None) return {};
  if (options.bounds && out.kind != InputKind::VoxelGrid) {
    out.warnings.push_back(std::string("--align ") + align_mode_name(options.align) +
                           " ignored: the mesh is voxelized into explicit bounds, in its own pose");
    return {};
  }
  const auto t0 = std::chrono::steady_clock::now();
  PrincipalFrame frame;
  if (options.align == AlignMode::Auto) {
    auto f = principal_frame(mesh);
    if (!f) return f.error().context(out.path + ": alignment");
    frame = *f;
    // A scan's vertex noise on small triangles scatters the normals so far that few agree with any
    // frame (a CAD tessellation's share is 0.8-0.95): the frame is then found on a smoothed copy,
    // whose normals gather again. The rotation still applies to the input's own mesh.
    if (frame.agreeing_share < options.smooth_below_share && options.smooth_rounds > 0) {
      auto g = principal_frame(smoothed(mesh, options.smooth_rounds));
      if (g && g->agreeing_share > frame.agreeing_share) {
        const Vec3d centre = frame.centre;
        frame = *g;
        frame.centre = centre;  // the input's box centre (smoothing moves the box a little)
        al.smoothed = true;
      }
    }
    al.agreeing_share = frame.agreeing_share;
    al.method = frame_method_name(frame.method);
    al.found_axes = frame.found_axes;
  } else {
    frame.rotation = options.rotation;
    frame.centre = mesh_bounds(mesh).center();
    frame.angle_degrees = rotation_angle(options.rotation) * 180.0 / kPi;
  }
  al.centre = frame.centre;
  al.angle_degrees = frame.angle_degrees;
  const bool turn = options.align == AlignMode::Given ? !(frame.rotation == Mat3d::identity())
                                                      : frame.angle_degrees >= options.min_align_degrees;
  if (turn) {
    al.rotated = true;
    al.rotation = frame.rotation;
    aligned = align_mesh(mesh, frame);
  }
  al.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return {};
}

/// A fine input goes with the network's canonical frame only: 64³, no explicit bounds.
bool fine_wanted(const InputOptions& o) { return o.fine_resolution > 0 && !o.bounds && o.resolution == 64; }

/// Voxel grids with InputOptions::align_grids: the frame is found (Auto) on the grid's marching-cubes
/// surface, and the grid is resampled into the aligned frame (trilinear, sample_extrapolated), with
/// the same spacing, over the aligned surface's bounding box plus `margin` voxels per side. The
/// grid's origin and spacing are then coordinates of the aligned frame, as for an aligned mesh.
Status align_grid(const InputOptions& options, LoadedInput& out) {
  if (!options.align_grids || options.align == AlignMode::None) return {};
  out.alignment.mode = options.align;
  if (!out.sdf.isotropic())
    return Error(ErrorKind::InvalidValue, out.path + ": --align on a voxel grid needs equal spacing on x, y and z");
  auto surface = marching_cubes(out.sdf);
  if (!surface) return surface.error().context(out.path + ": alignment surface");
  if (surface->triangles.empty())
    return Error(ErrorKind::InvalidValue, out.path + ": alignment: the grid has no surface (nothing inside, or everything)");
  TriMesh aligned;
  if (auto st = align_input(*surface, options, out, aligned); !st) return st.error();
  if (!out.alignment.rotated) return {};
  const auto t0 = std::chrono::steady_clock::now();
  const double h = out.sdf.spacing().x;
  Box3d box = mesh_bounds(aligned);
  const Vec3d pad{h * options.margin, h * options.margin, h * options.margin};
  box.lo = box.lo - pad;
  box.hi = box.hi + pad;
  std::array<int, 3> dims{};
  const Vec3d size = box.hi - box.lo;
  for (int a = 0; a < 3; ++a) dims[size_t(a)] = std::max(2, int(std::ceil((a == 0 ? size.x : a == 1 ? size.y : size.z) / h)));
  const size_t voxels = size_t(dims[0]) * size_t(dims[1]) * size_t(dims[2]);
  if (voxels > options.voxel.max_voxels)
    return Error(ErrorKind::InvalidValue, out.path + ": alignment: the aligned grid would have " + std::to_string(voxels) +
                                              " voxels, over the limit of " + std::to_string(options.voxel.max_voxels));
  const Mat3d back = out.alignment.rotation.transposed();
  const Vec3d c = out.alignment.centre;
  Grid3f g(dims[0], dims[1], dims[2]);
  g.set_origin(box.lo);
  g.set_spacing(h);
  for (int i = 0; i < dims[0]; ++i)
    for (int j = 0; j < dims[1]; ++j)
      for (int k = 0; k < dims[2]; ++k) g(i, j, k) = float(sample_extrapolated(out.sdf, c + back * (g.voxel_center(i, j, k) - c)));
  out.sdf = std::move(g);
  out.alignment.ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return {};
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
  // With a fine input the part may still be thin rather than empty: fine_input decides.
  const bool fine = fine_wanted(options);
  if (vox->inside_voxels == 0 && !fine && !options.keep_empty)
    return Error(ErrorKind::InvalidValue, out.path + ": voxelizing gave a grid with nothing inside (an open or inside-out mesh?)");
  return {};
}

/// The canonical grid, the fine input and, for a thin part, its 64³ grid (see load_input.h). `mesh`:
/// the surface in the frame of out.sdf (aligned), or null for voxel files.
Status fine_input(const TriMesh* mesh, const InputOptions& options, LoadedInput& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = options.fine_resolution;
  bool any_inside = false;
  for (float v : out.sdf.values()) any_inside = any_inside || v < 0;
  const NormalizeOptions no;  // canonical_grid()'s: the network's 64³ frame
  CanonicalGrid canon;
  if (any_inside) {
    auto c = to_canonical(out.sdf, no);
    if (!c) return mesh ? c.error().context(out.path) : Status{};  // a grid: canonical_grid says why later
    canon = std::move(*c);
  } else if (mesh) {
    // Nothing inside at 64³: the frame of the voxelized grid (the mesh's bounding box), its distances.
    auto frame = canonical_frame(mesh_bounds(*mesh), 64, options.margin);
    if (!frame) return frame.error().context(out.path);
    canon.transform = frame->transform;
    canon.source_bounds = mesh_bounds(*mesh);
    canon.sdf = out.sdf;
    const float inv = float(1.0 / canon.transform.scale);
    for (float& v : canon.sdf.values()) v *= inv;
    canon.sdf.set_origin({0, 0, 0});
    canon.sdf.set_spacing(1.0);
  } else {
    return {};  // an empty grid: to_canonical's error, later
  }
  std::shared_ptr<FineOccupancy> fine;
  if (mesh) {
    auto f = fine_occupancy_from_mesh(*mesh, canon.transform, n);
    if (!f) return f.error().context(out.path);
    for (auto& w : f->warnings) out.warnings.push_back(std::move(w));
    fine = std::make_shared<FineOccupancy>(std::move(f->fine));
  } else {
    const bool fine_grid = out.sdf.nx() > 64 || out.sdf.ny() > 64 || out.sdf.nz() > 64;
    auto f = fine_grid ? fine_from_grid(out.sdf, canon.transform, n) : fine_from_sdf(canon.sdf, n);
    if (!f) return f.error().context(out.path);
    fine = std::make_shared<FineOccupancy>(std::move(*f));
  }
  if (fine->count() == 0) {
    if (mesh) return Error(ErrorKind::InvalidValue, out.path + ": voxelizing gave a grid with nothing inside (an open or inside-out mesh?)");
    return {};
  }
  out.thin = assess_thin(canon.sdf, *fine, options.thin);
  // A 64³ grid from a coarser file has nothing finer to say: only meshes and fine grids are thin.
  const bool finer = mesh || out.sdf.nx() > 64 || out.sdf.ny() > 64 || out.sdf.nz() > 64;
  if (out.thin.thin && finer) {
    auto g = thin_part_grid(canon.sdf, *fine, options.thin);
    if (!g) return g.error().context(out.path);
    canon.sdf = std::move(*g);
    fine->made_grid = true;
    // `sdf` becomes the same grid in world units (the canonical frame's voxels, origin and spacing).
    out.sdf = canon.sdf;
    for (float& v : out.sdf.values()) v = float(v * canon.transform.scale);
    out.sdf.set_origin(canon.transform.offset);
    out.sdf.set_spacing(canon.transform.scale);
    out.from_occupancy = false;
    out.warnings.push_back("thin part (" + out.thin.reason + "): the network's 64³ grid is made from the " + std::to_string(n) +
                           "³ fine input (" + thin_grid_name(options.thin.grid) + ")");
  } else {
    out.thin.thin = false;
  }
  out.canonical = std::move(canon);
  out.fine = std::move(fine);
  out.fine_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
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
    if (auto st = align_grid(options, out); !st) return st.error();
    if (fine_wanted(options))
      if (auto st = fine_input(nullptr, options, out); !st) return st.error();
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
    if (auto st = align_grid(options, out); !st) return st.error();
    if (fine_wanted(options))
      if (auto st = fine_input(nullptr, options, out); !st) return st.error();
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
  if (auto st = voxelize_surface(out, options); !st) return st.error();
  return out;
}

Status voxelize_surface(LoadedInput& out, const InputOptions& options) {
  out.alignment = InputAlignment{};
  TriMesh aligned;
  if (auto st = align_input(out.mesh, options, out, aligned); !st) return st;
  const TriMesh& voxelized = out.alignment.rotated ? aligned : out.mesh;
  if (auto st = voxelize_into(voxelized, options, out); !st) return st;
  if (fine_wanted(options))
    if (auto st = fine_input(&voxelized, options, out); !st) return st;
  return {};
}

const char* align_mode_name(AlignMode m) {
  switch (m) {
    case AlignMode::None: return "none";
    case AlignMode::Auto: return "auto";
    case AlignMode::Given: return "given";
  }
  return "?";
}

Expected<AlignMode> parse_align(const std::string& text, Mat3d* rotation) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "auto") return AlignMode::Auto;
  if (t == "none") return AlignMode::None;
  auto bad = [&](const std::string& why) {
    return Error(ErrorKind::InvalidValue, "--align '" + text + "': " + why +
                                              " (expected auto, none, 9 numbers of a rotation matrix row-major, "
                                              "or axis-angle ax,ay,az,degrees)");
  };
  std::replace(t.begin(), t.end(), ',', ' ');
  std::istringstream is(t);
  std::vector<double> v;
  std::string tok;
  while (is >> tok) {
    try {
      size_t used = 0;
      const double x = std::stod(tok, &used);
      if (used != tok.size() || !std::isfinite(x)) return bad("'" + tok + "' is not a finite number");
      v.push_back(x);
    } catch (const std::exception&) {
      return bad("'" + tok + "' is not a number");
    }
  }
  Mat3d r;
  if (v.size() == 4) {
    const Vec3d axis{v[0], v[1], v[2]};
    if (!(norm(axis) > 0)) return bad("the axis is zero");
    r = Mat3d::rotation(axis, v[3] * kPi / 180.0);
  } else if (v.size() == 9) {
    for (size_t k = 0; k < 9; ++k) r.m[k] = v[k];
    const Mat3d rtr = r.transposed() * r;
    double worst = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) worst = std::max(worst, std::abs(rtr(a, b) - (a == b ? 1.0 : 0.0)));
    if (worst > 1e-6) return bad("the matrix is not orthonormal within 1e-6");
    if (!(r.determinant() > 0)) return bad("the matrix is a mirror (determinant -1)");
    // Re-orthonormalize (Gram-Schmidt on the rows) so that rounding in the text does not skew the part.
    const Vec3d r0 = normalized(r.row(0));
    const Vec3d r1 = normalized(r.row(1) - r0 * dot(r.row(1), r0));
    r = Mat3d::from_rows(r0, r1, cross(r0, r1));
  } else {
    return bad(std::to_string(v.size()) + " numbers");
  }
  if (rotation) *rotation = r;
  return AlignMode::Given;
}

CanonicalTransform InputAlignment::aligned_to_input() const {
  if (!rotated) return {};
  CanonicalTransform t;
  t.rotation = rotation.transposed();
  t.offset = centre - t.rotation * centre;
  return t;
}

Expected<CanonicalGrid> canonical_grid(const LoadedInput& input) {
  if (input.canonical) return *input.canonical;
  auto c = to_canonical(input.sdf);
  if (!c) return c.error().context(input.path);
  return c;
}

CanonicalTransform input_transform(const LoadedInput& input, const CanonicalTransform& canonical_to_grid) {
  return input.alignment.aligned_to_input().compose(canonical_to_grid);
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
