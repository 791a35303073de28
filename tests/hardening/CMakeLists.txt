# Hardening tests of issue 9: fuzzer findings read back (regress_issue9), resource bounds of every
# reader, exports killed mid-write. Inputs live in tests/data/regress_issue9/.
prismcad_add_test(test_regress_issue9 SOURCES test_regress_issue9.cpp
  LIBS pc_cad pc_model pc_sketch_geom pc_mesh pc_voxel pc_recipe nlohmann_json::nlohmann_json)
target_sources(test_regress_issue9 PRIVATE ${PRISMCAD_SOURCE_DIR}/core/document/command.cpp
                                           ${PRISMCAD_SOURCE_DIR}/core/document/command_json.cpp)
prismcad_add_test(test_regress_issue9_import SOURCES test_regress_issue9_import.cpp LIBS pc_data)
prismcad_add_test(test_resource_bounds SOURCES test_resource_bounds.cpp LIBS pc_input pc_mesh pc_voxel)

# The child that writes exports until killed, and the test that kills it.
add_executable(prismcad-export-kill-child export_kill_child.cpp)
target_link_libraries(prismcad-export-kill-child PRIVATE pc_cad pc_model pc_sketch)
target_compile_definitions(prismcad-export-kill-child PRIVATE PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
prismcad_add_test(test_export_kill SOURCES test_export_kill.cpp LIBS pc_cad pc_mesh pc_common)
target_compile_definitions(test_export_kill PRIVATE PRISMCAD_KILL_CHILD="$<TARGET_FILE:prismcad-export-kill-child>")
add_dependencies(test_export_kill prismcad-export-kill-child)
