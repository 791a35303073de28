prismcad_add_test(test_common SOURCES test_atomic_file.cpp test_bit_count.cpp test_expected.cpp LIBS pc_common)
