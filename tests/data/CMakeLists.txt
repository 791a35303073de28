# Tests of core/data (the "data" module). tests/data/voxel and tests/data/mesh are fixture folders of
# other modules, not test sources. The sample-directory io and validate_sample live in pc_net, so the
# tests that use them are built where pc_net exists.
if(TARGET pc_data)
  set(_synth_libs pc_data)
  set(_synth_defs "")
  if(TARGET pc_net)
    list(APPEND _synth_libs pc_net)
    set(_synth_defs PRISMCAD_HAVE_PC_NET=1)
  endif()
  prismcad_add_test(test_synth
    SOURCES test_synth.cpp test_synth_rules.cpp
    LIBS ${_synth_libs})
  if(_synth_defs)
    target_compile_definitions(test_synth PRIVATE ${_synth_defs})
  endif()
  prismcad_add_bench(bench_data SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_data.cpp LIBS pc_data)
endif()
