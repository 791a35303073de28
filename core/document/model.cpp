#include "core/document/model.h"

#include <cstdio>
#include <filesystem>

#include "core/input/load_input.h"
#include "core/mesh/marching_cubes.h"

namespace prismcad {

const std::vector<std::string>& supported_extensions() {
  static const std::vector<std::string> ext = {".npy", ".binvox", ".vti", ".stl", ".obj",
                                               ".ply", ".step", ".stp", ".json"};
  return ext;
}

namespace {

/// The marching cubes of the network's 64³ grid in the frame of `in.sdf`: of `sdf` itself when it has
/// at most 64 cells per axis (a voxelized mesh, a thin part's grid, a 64³ file), else of the canonical
/// resample, mapped back.
Expected<TriMesh> network_grid_surface(const LoadedInput& in) {
  const bool small = in.sdf.nx() <= 64 && in.sdf.ny() <= 64 && in.sdf.nz() <= 64;
  if (small || !in.canonical) return marching_cubes(in.sdf);
  auto mc = marching_cubes(in.canonical->sdf);
  if (!mc) return mc.error();
  for (Vec3d& p : mc->vertices) p = in.canonical->transform.to_world(p);
  return mc;
}

Expected<std::shared_ptr<const Model>> finish_model(LoadedInput in, uint64_t id, const Progress& progress,
                                                    std::shared_ptr<const LoadedInput> source, int fine_resolution) {
  progress.report(0.8, "surface");
  auto network = network_grid_surface(in);
  if (!network) return network.error().context(in.path);
  auto m = std::make_shared<Model>();
  m->id = id;
  m->path = in.path;
  m->format = in.format;
  m->kind = in.kind;
  m->fine_resolution = in.fine ? fine_resolution : 0;
  char label[96];
  if (!in.fine) {
    // No fine input: the view as before it, the grid's own surface.
    if (network->vertices.empty() && !in.sdf.empty()) {
      auto s = marching_cubes(in.sdf);
      if (!s) return s.error().context(in.path);
      network = std::move(s);
    }
    m->surface = *network;
    std::snprintf(label, sizeof label, "%dx%dx%d grid", in.sdf.nx(), in.sdf.ny(), in.sdf.nz());
  } else if (in.kind != InputKind::VoxelGrid && !in.mesh.triangles.empty()) {
    // The input's own triangles in the aligned frame (load_input turned its copy the same way).
    auto aligned = std::make_shared<TriMesh>(in.mesh);
    if (in.alignment.rotated) {
      const CanonicalTransform to_aligned = in.alignment.aligned_to_input().inverse();
      for (Vec3d& p : aligned->vertices) p = to_aligned.to_world(p);
    }
    m->surface = split_creases(*aligned, 30.0);
    m->aligned_mesh = std::move(aligned);
    std::snprintf(label, sizeof label, "%s, %zu triangles", in.kind == InputKind::Step ? "STEP tessellation" : "mesh",
                  m->aligned_mesh->triangles.size());
  } else {
    const bool own = in.sdf.nx() > 64 || in.sdf.ny() > 64 || in.sdf.nz() > 64;
    if (own) {
      auto s = marching_cubes(in.sdf);
      if (!s) return s.error().context(in.path);
      m->surface = std::move(*s);
    } else {
      m->surface = *network;
    }
    std::snprintf(label, sizeof label, "%dx%dx%d grid", in.sdf.nx(), in.sdf.ny(), in.sdf.nz());
  }
  m->surface_label = label;
  m->network_surface = std::move(*network);
  m->sdf = std::move(in.sdf);
  // Fit frames the part (its 64³ surface, as before the fine surface, so the camera does not move
  // between the two), or the whole grid when the surface is empty.
  m->bounds = mesh_bounds(m->network_surface);
  if (m->bounds.empty()) m->bounds = mesh_bounds(m->surface);
  if (m->bounds.empty()) {
    const Grid3f& g = m->sdf;
    m->bounds.add(g.origin());
    m->bounds.add(g.origin() + Vec3d{g.nx() * g.spacing().x, g.ny() * g.spacing().y, g.nz() * g.spacing().z});
  }
  m->warnings = std::move(in.warnings);
  m->canonical = std::move(in.canonical);
  m->fine = std::move(in.fine);
  m->alignment = in.alignment;
  m->source = std::move(source);
  progress.report(1.0, "done");
  return std::shared_ptr<const Model>(std::move(m));
}

}  // namespace

Expected<std::shared_ptr<const Model>> load_model(const std::string& path, uint64_t id, const Progress& progress,
                                                  const InputOptions& input) {
  progress.report(0.0, "reading " + std::filesystem::path(path).filename().string());
  auto in = load_input(path, input);
  if (!in) return in.error();
  if (progress.cancelled()) return Error(ErrorKind::Cancelled, path + ": opening cancelled");
  std::shared_ptr<const LoadedInput> source;
  if (in->kind != InputKind::VoxelGrid) {
    // The surface in its own pose for later frame edits (the grid is not kept twice).
    auto src = std::make_shared<LoadedInput>();
    src->path = in->path;
    src->kind = in->kind;
    src->format = in->format;
    src->mesh = in->mesh;
    src->solid = in->solid;
    src->solid_volume = in->solid_volume;
    source = std::move(src);
  }
  return finish_model(std::move(*in), id, progress, std::move(source), input.fine_resolution);
}

Expected<std::shared_ptr<const Model>> realign_model(const Model& model, const InputOptions& input, uint64_t id,
                                                     const Progress& progress) {
  if (!model.source)
    return Error(ErrorKind::InvalidValue, model.path + ": the frame of a voxel grid cannot be changed here (it keeps the file's frame; "
                                                       "prismcad reconstruct --align turns grids)");
  progress.report(0.0, "aligning " + std::filesystem::path(model.path).filename().string());
  LoadedInput in;
  in.path = model.source->path;
  in.kind = model.source->kind;
  in.format = model.source->format;
  in.mesh = model.source->mesh;
  in.solid = model.source->solid;
  in.solid_volume = model.source->solid_volume;
  if (auto st = voxelize_surface(in, input); !st) return st.error();
  if (progress.cancelled()) return Error(ErrorKind::Cancelled, model.path + ": alignment cancelled");
  return finish_model(std::move(in), id, progress, model.source, input.fine_resolution);
}

Expected<std::shared_ptr<const Model>> refine_model(const Model& model, int fine, uint64_t id, const Progress& progress) {
  if (fine < 0 || fine % 64 != 0 || fine > 1024)
    return Error(ErrorKind::InvalidValue, "fine resolution " + std::to_string(fine) +
                                              ": expected 0 (off) or a multiple of 64 in [64, 1024]");
  InputOptions io;
  io.fine_resolution = fine;
  if (!model.source) {
    // A voxel grid keeps its file's frame: read again with the new fine input.
    progress.report(0.0, "reading " + std::filesystem::path(model.path).filename().string());
    auto in = load_input(model.path, io);
    if (!in) return in.error().context("fine resolution " + std::to_string(fine));
    if (progress.cancelled()) return Error(ErrorKind::Cancelled, model.path + ": cancelled");
    return finish_model(std::move(*in), id, progress, nullptr, fine);
  }
  // The same frame: the rotation the model is in, given (no second search).
  io.align = model.alignment.rotated ? AlignMode::Given : AlignMode::None;
  io.rotation = model.alignment.rotation;
  auto out = realign_model(model, io, id, progress);
  if (!out) return out;
  // The frame is the same (the rotation given, about the same box centre); the record of how it was
  // found is the model's.
  auto m = std::make_shared<Model>(**out);
  const InputAlignment& was = model.alignment;
  m->alignment.mode = was.mode;
  m->alignment.angle_degrees = was.angle_degrees;
  m->alignment.agreeing_share = was.agreeing_share;
  m->alignment.method = was.method;
  m->alignment.found_axes = was.found_axes;
  m->alignment.smoothed = was.smoothed;
  return std::shared_ptr<const Model>(std::move(m));
}

}  // namespace prismcad
