# core/input: loads any supported model file (voxel grid, mesh, STEP) as a signed distance grid.
add_library(pc_input STATIC
  load_input.cpp
)
target_link_libraries(pc_input PUBLIC pc_voxel pc_mesh pc_cad pc_align pc_common)
