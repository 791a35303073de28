# pc_model: the parametric model (recipe, orientation, planes, sketches, placement), its JSON form and
# the geometric consistency and repair helpers. Plain C++: no OCCT, no torch. The repairs solve the
# constrained sketch (pc_sketch, libslvs) so that a repaired loop stays expressed by its dimensions.
add_library(pc_model STATIC
  parametric_model.cpp
  model_json.cpp
  model_repair.cpp
  design_intent.cpp
)
target_link_libraries(pc_model PUBLIC pc_recipe pc_sketch_geom PRIVATE pc_sketch nlohmann_json::nlohmann_json)
