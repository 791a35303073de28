# pc_cad: OpenCASCADE adapters (the only OCCT includes in core). For now: STEP input (step_read).
add_library(pc_cad STATIC
  step_read.cpp
)
target_link_libraries(pc_cad PUBLIC pc_mesh pc_common PRIVATE
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKTopAlgo TKMesh TKXSBase TKSTEP TKSTEPBase)
