prismcad_add_test(test_align SOURCES test_principal_frame.cpp LIBS pc_align pc_mesh)
prismcad_add_bench(bench_align SOURCES ../bench/bench_align.cpp LIBS pc_align pc_mesh)
