# STEP input tests (core/cad/step_read). The test writes a face-only STEP file with OCCT itself.
prismcad_add_test(test_step_read SOURCES test_step_read.cpp
  LIBS pc_cad pc_mesh TKernel TKMath TKBRep TKTopAlgo TKXSBase TKSTEP)

# CAD solids from parametric models (build, validity, frames, STEP/STL round trips, repair) and the
# FreeCAD script export. The fixtures instantiate real templates (pc_sketch, the solver).
prismcad_add_test(test_cad_build SOURCES test_cad_build.cpp
  LIBS pc_cad pc_model pc_sketch pc_mesh)
prismcad_add_test(test_freecad_export SOURCES test_freecad_export.cpp
  LIBS pc_cad pc_infer_geom pc_model pc_sketch)
# The syntax check needs python3; the rebuild checks run FreeCAD's headless interpreter, which is
# required (Debian 12: freecad-python3, FreeCAD 0.20.2, installed by scripts/install-deps): without it
# the configure fails here instead of the FreeCAD tests passing unrun.
find_program(PRISMCAD_PYTHON3 NAMES python3)
find_program(PRISMCAD_FREECADCMD NAMES freecadcmd FreeCADCmd)
if(NOT PRISMCAD_PYTHON3)
  set(PRISMCAD_PYTHON3 "")
endif()
if(NOT PRISMCAD_FREECADCMD)
  message(FATAL_ERROR "freecadcmd (FreeCAD's headless interpreter) not found: the FreeCAD tests "
    "(tests/cad/test_freecad_export.cpp, freecad_roundtrip) need it. Install it with scripts/install-deps "
    "(Debian 12 package freecad-python3), then configure again.")
endif()
target_compile_definitions(test_freecad_export PRIVATE
  PRISMCAD_PYTHON3="${PRISMCAD_PYTHON3}" PRISMCAD_FREECADCMD="${PRISMCAD_FREECADCMD}")

# The FreeCAD round trip: parts reconstructed by `prismcad reconstruct --freecad` (the bundled samples
# and held-out synthetic parts generated at test time), models that need the loop repair built by
# `prismcad build --freecad` (tests/data/freecad) and free-form polygon sketches (tests/data/freecad/polygon), every script run in one freecadcmd process
# (freecad_roundtrip.py): sketches solve, the rebuilt solid's Boolean IoU with the STEP solid >= 0.999,
# a named dimension edited by +10% recomputes to a valid solid.
if(TARGET prismcad)
  add_test(NAME freecad_roundtrip
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_freecad_roundtrip.sh $<TARGET_FILE:prismcad> ${PRISMCAD_FREECADCMD}
            ${PRISMCAD_SOURCE_DIR})
  set_tests_properties(freecad_roundtrip PROPERTIES TIMEOUT 600 ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endif()

# `prismcad build` through a driver that registers only that subcommand (app/cmd_build.cpp).
add_executable(prismcad-build-cli build_cli_main.cpp ${PRISMCAD_SOURCE_DIR}/app/cmd_build.cpp)
target_link_libraries(prismcad-build-cli PRIVATE pc_cad pc_model CLI11::CLI11)
prismcad_add_test(test_build_cli SOURCES test_build_cli.cpp LIBS pc_cad pc_model pc_sketch)
target_compile_definitions(test_build_cli PRIVATE PRISMCAD_BUILD_CLI="$<TARGET_FILE:prismcad-build-cli>")
add_dependencies(test_build_cli prismcad-build-cli)

# Fillets for rounded inputs (core/cad/fillets.h): radius estimate, edge choice, OCCT fillets.
prismcad_add_test(test_fillets SOURCES test_fillets.cpp
  LIBS pc_cad pc_model TKernel TKMath TKBRep TKPrim TKTopAlgo)

prismcad_add_bench(bench_cad SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_cad.cpp
  LIBS pc_cad pc_model pc_sketch)

# The model JSONs of tests/data/freecad (models that need the loop repair), written by hand when one
# changes: ninja -C build prismcad-make-freecad-models && build/bin/prismcad-make-freecad-models tests/data/freecad
add_executable(prismcad-make-freecad-models EXCLUDE_FROM_ALL ${PRISMCAD_SOURCE_DIR}/tests/data/freecad/make_models.cpp)
target_link_libraries(prismcad-make-freecad-models PRIVATE pc_infer_geom pc_model pc_sketch)
target_compile_definitions(prismcad-make-freecad-models PRIVATE PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
# Exact IoU of solids by OCCT Booleans (core/cad/solid_metrics.h) against analytic answers; the test
# makes its boxes and cylinders with OCCT primitives.
prismcad_add_test(test_solid_metrics SOURCES test_solid_metrics.cpp
  LIBS pc_cad pc_model pc_sketch TKernel TKMath TKBRep TKPrim TKTopAlgo TKBO)

# Triangulation of solids with faces below the deflection (core/cad/cad_export.h tessellate); the test
# makes its shape with OCCT.
prismcad_add_test(test_tessellate SOURCES test_tessellate.cpp
  LIBS pc_cad pc_mesh TKernel TKMath TKG3d TKGeomBase TKBRep TKPrim TKTopAlgo TKBO)
