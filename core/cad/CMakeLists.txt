# pc_cad: OpenCASCADE adapters (the only OCCT includes in core): STEP input (step_read), the shared
# shape triangulation (occt_mesh), and the pieces below.
add_library(pc_cad STATIC
  step_read.cpp
  occt_mesh.cpp
)
target_link_libraries(pc_cad PUBLIC pc_mesh pc_common PRIVATE
  TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKTopAlgo TKMesh TKXSBase TKSTEP TKSTEPBase)

# CAD solids from a parametric model (cad_solid), repair loop (build_repair), STEP/STL export
# (cad_export) and the FreeCAD script export (freecad_export, plain C++).
target_sources(pc_cad PRIVATE
  cad_solid.cpp
  cad_export.cpp
  build_repair.cpp
  freecad_export.cpp
)
target_link_libraries(pc_cad PUBLIC pc_model PRIVATE
  TKPrim TKBO TKShHealing TKGeomAlgo)

# Fillets of the convex edges a rounded input shows round (fillets, `--fillets`).
target_sources(pc_cad PRIVATE
  fillets.cpp
)
target_link_libraries(pc_cad PRIVATE TKFillet TKGeomAlgo)

# Imported DeepCAD / Fusion 360 Gallery sequences (core/data/cad_sequence.h, header only) built into
# solids, written as STEP and voxelized into the canonical frame (sequence_build).
target_sources(pc_cad PRIVATE
  sequence_build.cpp
)

# Exact IoU of two solids (Booleans and GProp volumes) for evaluation (solid_metrics).
target_sources(pc_cad PRIVATE
  solid_metrics.cpp
)
target_link_libraries(pc_cad PRIVATE TKPrim TKBO TKShHealing TKGeomAlgo TKSTEP TKSTEPBase TKXSBase)
