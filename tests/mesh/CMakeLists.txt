prismcad_add_test(test_mesh
  SOURCES test_tri_mesh.cpp test_mesh_io.cpp test_marching_cubes.cpp test_vti_io.cpp test_voxelize.cpp
  LIBS pc_mesh)
prismcad_add_bench(bench_mesh SOURCES ../bench/bench_mesh.cpp LIBS pc_mesh)
