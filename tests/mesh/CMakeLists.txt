prismcad_add_test(test_mesh
  SOURCES test_tri_mesh.cpp test_mesh_io.cpp test_marching_cubes.cpp test_vti_io.cpp test_voxelize.cpp test_fine_voxelize.cpp
  LIBS pc_mesh)
prismcad_add_bench(bench_mesh SOURCES ../bench/bench_mesh.cpp LIBS pc_mesh)
# The untidy mesh fixtures of tests/data/mesh (make_untidy_meshes.py) through the real loader.
prismcad_add_test(test_untidy_meshes SOURCES test_untidy_meshes.cpp LIBS pc_input)
