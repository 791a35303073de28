if(TARGET pc_infer)
  prismcad_add_test(test_infer SOURCES test_head_selection.cpp test_retrieval.cpp LIBS pc_infer)
  # End to end with the shipped weights and index (core/infer/reconstruct.h).
  prismcad_add_test(test_reconstruct SOURCES test_reconstruct.cpp LIBS pc_infer pc_input pc_mesh nlohmann_json::nlohmann_json)
  # The shipped extrusion network on the first parts of the held-out test stream.
  prismcad_add_test(test_shipped_network SOURCES test_shipped_network.cpp LIBS pc_infer pc_data)
endif()
if(TARGET pc_infer_geom)
  prismcad_add_test(test_infer_geom SOURCES test_profile_loops.cpp test_planes.cpp test_fit_sketch.cpp test_compose_sketch.cpp
                    test_refine_model.cpp test_loop_choice.cpp
                    LIBS pc_infer_geom)
endif()
if(TARGET pc_infer_geom)
  prismcad_add_bench(bench_fit SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_fit.cpp LIBS pc_infer_geom)
endif()
