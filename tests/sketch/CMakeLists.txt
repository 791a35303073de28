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
if(NOT PRISMCAD_TRAIN_ONLY)
  # The `templates` subcommand on a bare CLI11 app (app/main.cpp registers the same function).
  add_executable(prismcad-templates-cli templates_cli_main.cpp ${PRISMCAD_SOURCE_DIR}/app/cmd_templates.cpp)
  target_link_libraries(prismcad-templates-cli PRIVATE pc_sketch CLI11::CLI11)
  target_include_directories(prismcad-templates-cli SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  target_compile_definitions(prismcad-templates-cli PRIVATE PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
  prismcad_add_test(test_templates_cli SOURCES test_templates_cli.cpp LIBS pc_sketch)
  target_compile_definitions(test_templates_cli PRIVATE PRISMCAD_TEMPLATES_CLI="$<TARGET_FILE:prismcad-templates-cli>")
  add_dependencies(test_templates_cli prismcad-templates-cli)
endif()
