# pc_mesh: TriMesh, mesh io (STL/OBJ/PLY), marching cubes and .vti io (VTK), mesh -> SDF voxelization.
add_library(pc_mesh STATIC
  tri_mesh.cpp
  mesh_io.cpp
  stl_io.cpp
  obj_io.cpp
  ply_io.cpp
  marching_cubes.cpp
  vti_io.cpp
  triangle_bvh.cpp
  voxelize.cpp
  scanline_crossings.cpp
  axis_cylinders.cpp
  fine_voxelize.cpp
)
target_link_libraries(pc_mesh PUBLIC pc_common pc_voxel PRIVATE
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::IOCore VTK::IOXML)
