# Parametric model tests (core/model): validation, JSON round trip and errors, repair helpers.
# The fixtures instantiate real templates, so they need the solver (pc_sketch).
prismcad_add_test(test_model SOURCES test_model.cpp
  LIBS pc_model pc_sketch nlohmann_json::nlohmann_json)
# Design intent rules on hand-made models; the holes are merged as a reconstruction merges them
# (core/infer/compose_sketch.h, pc_infer_geom).
prismcad_add_test(test_design_intent SOURCES test_design_intent.cpp
  LIBS pc_infer_geom pc_model pc_sketch)
# How often each design-intent rule fires on synthetic parts, and how often wrongly (not a test: run by
# hand, see docs/ARCHITECTURE.md "Design intent"): ninja -C build prismcad-measure-relations &&
# build/bin/prismcad-measure-relations 300 0.2 0.75 plant
add_executable(prismcad-measure-relations EXCLUDE_FROM_ALL measure_relations.cpp)
target_link_libraries(prismcad-measure-relations PRIVATE pc_data pc_infer_geom pc_model pc_sketch)
target_compile_definitions(prismcad-measure-relations PRIVATE PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
