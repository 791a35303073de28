prismcad_add_test(test_voxel
  SOURCES
    test_distance_transform.cpp
  LIBS pc_voxel)
prismcad_add_bench(bench_voxel SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_voxel.cpp LIBS pc_voxel)
