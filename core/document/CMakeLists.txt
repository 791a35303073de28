# core/document: the document the GUI edits (model, edit state, cached stage results, undo, errors),
# the commands that change it, script parsing, and the worker thread for long work. No GL.
add_library(pc_document STATIC
  command.cpp
  command_json.cpp
  deviation_target.cpp
  document.cpp
  head_stage.cpp
  interpolation_stage.cpp
  model.cpp
  reconstruct_stage.cpp
  worker.cpp
)
target_link_libraries(pc_document PUBLIC pc_infer pc_cad pc_input pc_mesh pc_voxel pc_common Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
# PNG frames of the interpolation export (stb_image_write, as render/ uses it).
target_include_directories(pc_document SYSTEM PRIVATE ${STB_INCLUDE_DIR})
find_library(PRISMCAD_STB_LIBRARY stb)
if(PRISMCAD_STB_LIBRARY)
  target_link_libraries(pc_document PRIVATE ${PRISMCAD_STB_LIBRARY})
endif()
