// prismcad info FILE: what a model file holds.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

#include "app/cli_common.h"
#include "core/input/load_input.h"
#include "core/voxel/occupancy.h"

namespace prismcad::app {
namespace {

struct InfoArgs {
  std::string file;
  int res = 64;
};

int run_info(const InfoArgs& a) {
  InputOptions opt;
  opt.resolution = a.res;
  opt.voxel.validate = false;  // info describes a file even when it would be rejected as a model
  auto in = load_input(a.file, opt);
  if (!in) return report_error(in.error());
  const Grid3f& g = in->sdf;
  std::printf("file:            %s\n", a.file.c_str());
  std::printf("format:          %s%s\n", in->format.c_str(), in->from_occupancy ? " (occupancy, converted to signed distance)" : "");
  if (in->kind != InputKind::VoxelGrid) {
    // Topology as the voxelizer sees it: coincident vertices merged (OBJ and PLY exporters often
    // repeat a corner per face or per normal; STL is welded on reading).
    // Repeated triangles (a surface written twice) are left out, as the voxelizer leaves them out.
    TriMesh welded = in->mesh;
    const size_t merged = weld_vertices(welded, 0.0);
    const std::vector<size_t> repeats = duplicate_triangles(welded);
    remove_triangles(welded, repeats);
    const EdgeReport rep = edge_report(welded);
    Box3d mb = mesh_bounds(in->mesh);
    std::string topo = rep.closed() ? std::string("closed") : rep.summary();
    if (!rep.closed() && rep.watertight()) topo = "watertight (each edge used an even number of times): " + topo;
    std::string verts = std::to_string(in->mesh.vertex_count()) + " vertices";
    if (merged > 0) verts += ", " + std::to_string(welded.vertex_count()) + " distinct positions";
    if (!repeats.empty()) verts += ", " + std::to_string(repeats.size()) + " repeated triangles left out";
    std::printf("triangles:       %zu (%s), %s\n", in->mesh.triangle_count(), verts.c_str(), topo.c_str());
    std::printf("mesh bounds:     [%g, %g, %g] .. [%g, %g, %g]\n", mb.lo.x, mb.lo.y, mb.lo.z, mb.hi.x, mb.hi.y, mb.hi.z);
    const char* caveat = rep.misoriented_edges > 0 ? " (not meaningful: some triangles are flipped)"
                         : rep.boundary_edges > 0  ? " (approximate: the mesh is not closed)"
                                                   : "";
    std::printf("mesh volume:     %g%s\n", signed_volume(welded), caveat);
    if (in->solid_volume) std::printf("solid volume:    %g\n", *in->solid_volume);
    std::printf("voxelized as:    %dx%dx%d signed distance grid\n", g.nx(), g.ny(), g.nz());
  }
  std::printf("dims:            %d x %d x %d\n", g.nx(), g.ny(), g.nz());
  std::printf("voxel size:      %g x %g x %g\n", g.spacing().x, g.spacing().y, g.spacing().z);
  std::printf("origin:          [%g, %g, %g]\n", g.origin().x, g.origin().y, g.origin().z);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  size_t nonfinite = 0;
  for (float v : g.values()) {
    if (!std::isfinite(v)) { ++nonfinite; continue; }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  std::printf("value range:     [%g, %g]%s\n", lo, hi, nonfinite ? " (and non-finite values)" : "");
  if (nonfinite) std::printf("non-finite:      %zu values (NaN or Inf)\n", nonfinite);
  std::printf("inside fraction: %.6f\n", inside_fraction(g));
  size_t inside = 0;
  for (float v : g.values()) inside += v < 0;
  std::printf("inside volume:   %g (%zu voxels)\n", double(inside) * g.spacing().x * g.spacing().y * g.spacing().z, inside);
  // World box of the inside voxels (their full extent, not their centres).
  VoxelBox vb = inside_voxel_bounds(g);
  Box3d ib;
  if (!vb.empty) {
    ib.add(g.origin() + Vec3d{vb.lo[0] * g.spacing().x, vb.lo[1] * g.spacing().y, vb.lo[2] * g.spacing().z});
    ib.add(g.origin() + Vec3d{vb.hi[0] * g.spacing().x, vb.hi[1] * g.spacing().y, vb.hi[2] * g.spacing().z});
  }
  // Voxel corners are origin + n * spacing: print a corner within rounding of zero as 0, not 1e-15.
  const double extent = std::max({g.nx() * g.spacing().x, g.ny() * g.spacing().y, g.nz() * g.spacing().z});
  auto tidy = [&](double v) { return std::abs(v) < 1e-12 * extent ? 0.0 : v; };
  if (ib.empty())
    std::printf("inside bounds:   (nothing inside)\n");
  else
    std::printf("inside bounds:   [%g, %g, %g] .. [%g, %g, %g]\n", tidy(ib.lo.x), tidy(ib.lo.y), tidy(ib.lo.z), tidy(ib.hi.x),
                tidy(ib.hi.y), tidy(ib.hi.z));
  for (const auto& w : in->warnings) std::printf("warning:         %s\n", w.c_str());
  return kExitOk;
}

}  // namespace

void register_info_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<InfoArgs>();
  auto* cmd = app.add_subcommand("info", "Print format, dims, voxel size, inside fraction, bounds and value range");
  cmd->add_option("file", args->file, "Voxel grid, mesh or STEP file")->required();
  cmd->add_option("--res", args->res, "Voxels per axis when the file is a mesh or STEP solid")->check(CLI::Range(4, 512));
  cmd->callback([args, &exit_code] { exit_code = run_info(*args); });
}

}  // namespace prismcad::app
