prismcad_add_test(test_voxel
  SOURCES
    test_distance_transform.cpp
    test_npy_io.cpp
    test_binvox_io.cpp
    test_voxel_format.cpp
    test_rounding.cpp
    test_normalize.cpp
    test_axis_permutation.cpp
    test_occupancy.cpp
    test_fine_grid.cpp
    test_sdf_cylinders.cpp
  LIBS pc_voxel)
prismcad_add_bench(bench_voxel SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_voxel.cpp LIBS pc_voxel)
