# STEP input tests (core/cad/step_read). The test writes a face-only STEP file with OCCT itself.
prismcad_add_test(test_step_read SOURCES test_step_read.cpp
  LIBS pc_cad pc_mesh TKernel TKMath TKBRep TKTopAlgo TKXSBase TKSTEP)

# CAD solids from parametric models (build, validity, frames, STEP/STL round trips, repair) and the
# FreeCAD script export. The fixtures instantiate real templates (pc_sketch, the solver).
prismcad_add_test(test_cad_build SOURCES test_cad_build.cpp
  LIBS pc_cad pc_model pc_sketch pc_mesh)
prismcad_add_test(test_freecad_export SOURCES test_freecad_export.cpp
  LIBS pc_cad pc_model pc_sketch)
# The syntax check needs python3; the rebuild check runs FreeCAD's headless interpreter when installed
# (Debian: apt-get install freecad-python3; not part of scripts/install-deps) and is skipped otherwise.
find_program(PRISMCAD_PYTHON3 NAMES python3)
find_program(PRISMCAD_FREECADCMD NAMES freecadcmd FreeCADCmd)
if(NOT PRISMCAD_PYTHON3)
  set(PRISMCAD_PYTHON3 "")
endif()
if(NOT PRISMCAD_FREECADCMD)
  set(PRISMCAD_FREECADCMD "")
endif()
target_compile_definitions(test_freecad_export PRIVATE
  PRISMCAD_PYTHON3="${PRISMCAD_PYTHON3}" PRISMCAD_FREECADCMD="${PRISMCAD_FREECADCMD}")

# `prismcad build` through a driver that registers only that subcommand (app/cmd_build.cpp).
add_executable(prismcad-build-cli build_cli_main.cpp ${PRISMCAD_SOURCE_DIR}/app/cmd_build.cpp)
target_link_libraries(prismcad-build-cli PRIVATE pc_cad pc_model CLI11::CLI11)
prismcad_add_test(test_build_cli SOURCES test_build_cli.cpp LIBS pc_cad pc_model pc_sketch)
target_compile_definitions(test_build_cli PRIVATE PRISMCAD_BUILD_CLI="$<TARGET_FILE:prismcad-build-cli>")
add_dependencies(test_build_cli prismcad-build-cli)

prismcad_add_bench(bench_cad SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_cad.cpp
  LIBS pc_cad pc_model pc_sketch)

# Exact IoU of solids by OCCT Booleans (core/cad/solid_metrics.h) against analytic answers; the test
# makes its boxes and cylinders with OCCT primitives.
prismcad_add_test(test_solid_metrics SOURCES test_solid_metrics.cpp
  LIBS pc_cad pc_model pc_sketch TKernel TKMath TKBRep TKPrim TKTopAlgo)
