# core/infer: inference. For now head selection (rank every head x orientation of the extrusion
# network); loop extraction, retrieval, fitting and planes will join it. Needs pc_net (LibTorch).
if(TARGET pc_net)
  add_library(pc_infer STATIC
    head_selection.cpp
  )
  target_link_libraries(pc_infer PUBLIC pc_net pc_recipe pc_voxel pc_common)
endif()

# Geometry side of inference (no LibTorch): profile image -> loops, envelope arrays -> planes, sketch
# fitting by Nelder-Mead over template dimensions and pose with libslvs re-solves.
add_library(pc_infer_geom STATIC
  profile_loops.cpp
  planes.cpp
  fit_sketch.cpp
)
target_link_libraries(pc_infer_geom PUBLIC pc_sketch pc_model pc_recipe pc_voxel pc_common NLopt::nlopt)
if(TARGET pc_infer)
  target_link_libraries(pc_infer PUBLIC pc_infer_geom)
endif()
