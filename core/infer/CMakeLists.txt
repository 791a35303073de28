# core/infer: inference. pc_infer (needs pc_net, LibTorch): head selection (rank every head x
# orientation of the extrusion network), the template retrieval index (2D autoencoder embeddings), and
# the end-to-end pipeline (reconstruct: network -> loops -> retrieval -> fits -> planes -> CAD).
if(TARGET pc_net)
  add_library(pc_infer STATIC
    head_selection.cpp
    retrieval.cpp
    reconstruct.cpp
    pair_search.cpp
    profile_fitting.cpp
    intent.cpp
    assembly.cpp
    repair.cpp
    reconstruct_report.cpp
  )
  target_link_libraries(pc_infer PUBLIC pc_net pc_cad pc_recipe pc_voxel pc_common
    PRIVATE nlohmann_json::nlohmann_json)
endif()

# Geometry side of inference (no LibTorch): profile image -> loops, envelope arrays -> planes, sketch
# fitting by Nelder-Mead over template dimensions and pose with libslvs re-solves, sketch composition
# (quarter turns, holes merged into their outer sketch), free-form polygon sketches for loops no
# template fits (polygon_sketch.h), refinement of an assembled model against the
# input occupancy (refine_model.h) and against a fine input (fine_refine.h).
add_library(pc_infer_geom STATIC
  profile_loops.cpp
  planes.cpp
  fit_sketch.cpp
  compose_sketch.cpp
  refine_model.cpp
  fine_refine.cpp
  edge_moves.cpp
  loop_choice.cpp
  polygon_sketch.cpp
  corner_fillets.cpp
  through_holes.cpp
  hole_features.cpp
)
target_link_libraries(pc_infer_geom PUBLIC pc_sketch pc_model pc_recipe pc_voxel pc_common NLopt::nlopt)
if(TARGET pc_infer)
  target_link_libraries(pc_infer PUBLIC pc_infer_geom)
endif()
