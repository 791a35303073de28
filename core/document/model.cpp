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

Expected<std::shared_ptr<const Model>> load_model(const std::string& path, uint64_t id, const Progress& progress) {
  progress.report(0.0, "reading " + std::filesystem::path(path).filename().string());
  auto in = load_input(path);
  if (!in) return in.error();
  if (progress.cancelled()) return Error(ErrorKind::Cancelled, path + ": opening cancelled");
  progress.report(0.8, "surface");
  auto surface = marching_cubes(in->sdf);
  if (!surface) return surface.error().context(path);
  auto m = std::make_shared<Model>();
  m->id = id;
  m->path = path;
  m->format = in->format;
  m->sdf = std::move(in->sdf);
  m->surface = std::move(*surface);
  // Fit frames the part (its surface), or the whole grid when the surface is empty.
  m->bounds = mesh_bounds(m->surface);
  if (m->bounds.empty()) {
    const Grid3f& g = m->sdf;
    m->bounds.add(g.origin());
    m->bounds.add(g.origin() + Vec3d{g.nx() * g.spacing().x, g.ny() * g.spacing().y, g.nz() * g.spacing().z});
  }
  m->warnings = std::move(in->warnings);
  m->canonical = std::move(in->canonical);
  m->fine = std::move(in->fine);
  progress.report(1.0, "done");
  return std::shared_ptr<const Model>(std::move(m));
}

}  // namespace prismcad
