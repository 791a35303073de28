prismcad_add_test(test_sketch_geom
  SOURCES test_geometry.cpp test_rasterize.cpp test_sketch_json.cpp
  LIBS pc_sketch_geom)
if(NOT PRISMCAD_TRAIN_ONLY)
  prismcad_add_test(test_sketch_solver
    SOURCES test_solver.cpp test_templates.cpp test_variations.cpp
    LIBS pc_sketch)
  prismcad_add_bench(bench_sketch
    SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_sketch.cpp
    LIBS pc_sketch)
endif()
