# pc_recipe: the 18 recipes, orientations and the CPU assembly of φ (plain C++, no third-party deps).
add_library(pc_recipe STATIC
  recipe.cpp
  orientation.cpp
  assemble.cpp
)
target_link_libraries(pc_recipe PUBLIC pc_common)
