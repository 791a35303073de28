# core/infer: inference. For now head selection (rank every head x orientation of the extrusion
# network); loop extraction, retrieval, fitting and planes will join it. Needs pc_net (LibTorch).
if(TARGET pc_net)
  add_library(pc_infer STATIC
    head_selection.cpp
  )
  target_link_libraries(pc_infer PUBLIC pc_net pc_recipe pc_voxel pc_common)
endif()
