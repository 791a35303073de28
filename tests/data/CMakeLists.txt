# Tests of core/data (the "data" module). tests/data/voxel and tests/data/mesh are fixture folders of
# other modules, not test sources.
#   test_synth     generator, rules and sources; links pc_data only (starts fast: no LibTorch)
#   test_synth_io  the core/net sample format (validate_sample, sample directories: pc_net_samples)
if(TARGET pc_data)
  prismcad_add_test(test_synth
    SOURCES test_synth_fixture.cpp test_synth.cpp test_synth_rules.cpp
    LIBS pc_data)
  prismcad_add_test(test_synth_io
    SOURCES test_synth_fixture.cpp test_synth_io.cpp
    LIBS pc_data pc_net_samples)
  prismcad_add_bench(bench_data SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_data.cpp LIBS pc_data)
endif()
