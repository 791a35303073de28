prismcad_add_test(test_input SOURCES test_load_input.cpp test_fine_input.cpp LIBS pc_input)
