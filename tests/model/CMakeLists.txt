# Parametric model tests (core/model): validation, JSON round trip and errors, repair helpers.
# The fixtures instantiate real templates, so they need the solver (pc_sketch).
prismcad_add_test(test_model SOURCES test_model.cpp
  LIBS pc_model pc_sketch nlohmann_json::nlohmann_json)
