# core/sketch: constrained parametric sketches, their geometry, the template library and variations.
#
# Two libraries, so that code needing only shapes links no solver:
#   pc_sketch_geom  sketch model + JSON, profile geometry, exact intersection tests, rasteriser,
#                   template library reading, variations asset reading/writing. Depends on pc_common,
#                   nlohmann_json only; builds with PRISMCAD_TRAIN_ONLY (the training-data generator
#                   reads assets/templates/variations.json through it).
#   pc_sketch       the libslvs solver adapter (solver_slvs.cpp, the only file including slvs.h),
#                   template instantiation, the variation flood, and the annotated drawing used by
#                   `prismcad templates render`. Depends on pc_sketch_geom and prismcad_slvs; not built
#                   with PRISMCAD_TRAIN_ONLY.
add_library(pc_sketch_geom STATIC
  sketch.cpp
  sketch_json.cpp
  constraint_eval.cpp
  geometry.cpp
  intersect.cpp
  rasterize.cpp
  template_library.cpp
  variations_io.cpp
)
target_link_libraries(pc_sketch_geom PUBLIC pc_common PRIVATE nlohmann_json::nlohmann_json)

if(NOT PRISMCAD_TRAIN_ONLY)
  add_library(pc_sketch STATIC
    solver.cpp
    solver_slvs.cpp
    variations.cpp
    sketch_draw.cpp
  )
  target_link_libraries(pc_sketch PUBLIC pc_sketch_geom PRIVATE prismcad_slvs nlohmann_json::nlohmann_json)
  target_include_directories(pc_sketch SYSTEM PRIVATE ${STB_INCLUDE_DIR})
endif()
