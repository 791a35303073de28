prismcad_add_test(test_recipe SOURCES test_recipe.cpp LIBS pc_recipe)
