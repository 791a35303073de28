#include "core/document/model.h"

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

Expected<std::shared_ptr<const Model>> finish_model(LoadedInput in, uint64_t id, const Progress& progress,
                                                    std::shared_ptr<const LoadedInput> source) {
  progress.report(0.8, "surface");
  auto surface = marching_cubes(in.sdf);
  if (!surface) return surface.error().context(in.path);
  auto m = std::make_shared<Model>();
  m->id = id;
  m->path = in.path;
  m->format = in.format;
  m->kind = in.kind;
  m->sdf = std::move(in.sdf);
  m->surface = std::move(*surface);
  // Fit frames the part (its surface), or the whole grid when the surface is empty.
  m->bounds = mesh_bounds(m->surface);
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
  return finish_model(std::move(*in), id, progress, std::move(source));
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
  return finish_model(std::move(in), id, progress, model.source);
}

}  // namespace prismcad
