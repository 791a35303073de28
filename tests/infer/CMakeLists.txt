if(TARGET pc_infer)
  prismcad_add_test(test_infer SOURCES test_head_selection.cpp test_retrieval.cpp test_arc_choice.cpp LIBS pc_infer)
  prismcad_add_test(test_pair_search SOURCES test_pair_search.cpp LIBS pc_infer pc_input)
  # The bundled samples come back as designed (assets/samples/README.md), pairs ranked by synthesis.
  prismcad_add_test(test_sample_designs SOURCES test_sample_designs.cpp LIBS pc_infer pc_input)
  # End to end with the shipped weights and index (core/infer/reconstruct.h).
  prismcad_add_test(test_reconstruct SOURCES test_reconstruct.cpp LIBS pc_infer pc_input pc_mesh nlohmann_json::nlohmann_json)
  # Parts in any pose: rotated (19-45°) and scan-like copies of OCCT-built parts through load_input's
  # alignment and the reconstruction, scored by exact IoU in the input's pose; FreeCAD rebuilds one.
  find_program(PRISMCAD_FREECADCMD NAMES freecadcmd FreeCADCmd)
  prismcad_add_test(test_reconstruct_pose SOURCES test_reconstruct_pose.cpp
    LIBS pc_infer pc_input pc_cad pc_model pc_mesh nlohmann_json::nlohmann_json TKernel TKMath TKBRep TKPrim TKTopAlgo TKBO TKXSBase TKSTEP)
  target_compile_definitions(test_reconstruct_pose PRIVATE PRISMCAD_FREECADCMD="${PRISMCAD_FREECADCMD}")
  # A DeepCAD part with tilted sketch planes reconstructs in its own pose as well as axis aligned.
  prismcad_add_test(test_reconstruct_tilted_deepcad SOURCES test_reconstruct_tilted_deepcad.cpp
    LIBS pc_infer pc_input pc_cad pc_data nlohmann_json::nlohmann_json)
  # Fine profiles (ReconstructOptions::fine_profiles): plates with round and square holes as STL.
  prismcad_add_test(test_fine_profiles SOURCES test_fine_profiles.cpp
    LIBS pc_infer pc_input pc_cad pc_mesh TKernel TKMath TKBRep TKPrim TKTopAlgo TKBO TKXSBase TKSTEP)
  # The shipped extrusion network on the first parts of the held-out test stream.
  prismcad_add_test(test_shipped_network SOURCES test_shipped_network.cpp LIBS pc_infer pc_data)
endif()
if(TARGET pc_infer_geom)
  prismcad_add_test(test_infer_geom SOURCES test_profile_loops.cpp test_planes.cpp test_fit_sketch.cpp test_compose_sketch.cpp
                    test_refine_model.cpp test_fine_refine.cpp test_loop_choice.cpp test_polygon_sketch.cpp test_through_holes.cpp
                    test_hole_features.cpp test_corner_fillets.cpp
                    LIBS pc_infer_geom)
endif()
if(TARGET pc_infer_geom)
  prismcad_add_bench(bench_fit SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_fit.cpp LIBS pc_infer_geom)
endif()
