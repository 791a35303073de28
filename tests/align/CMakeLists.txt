prismcad_add_test(test_align SOURCES test_principal_frame.cpp LIBS pc_align pc_mesh)
prismcad_add_bench(bench_align SOURCES ../bench/bench_align.cpp LIBS pc_align pc_mesh)
# prismcad align end to end (a turned STL written by the script, the STEP plate, the voxel sample).
if(TARGET prismcad)
  add_test(NAME cli_align
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_align_cli.sh $<TARGET_FILE:prismcad> ${PRISMCAD_SOURCE_DIR})
endif()
