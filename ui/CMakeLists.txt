# ui: Dear ImGui panels over the Document: frame(const Document&, UiState&) -> commands. One panel per
# file. GL entry points come from the executable's render flavour (render/CMakeLists.txt).
add_library(pc_ui STATIC
  frame.cpp
  main_menu.cpp
  status_bar.cpp
  viewer_panel.cpp
  file_browser.cpp
  error_dialog.cpp
  help_panel.cpp
  heads_panel.cpp
  profiles_panel.cpp
  sketches_panel.cpp
  sketch_glyphs.cpp
  export_panel.cpp
  interpolation_panel.cpp
  frame_panel.cpp
  shortcuts.cpp
)
target_link_libraries(pc_ui PUBLIC pc_document pc_render PkgConfig::IMGUI)
# GLFW's key codes only (shortcuts.cpp); no GLFW call is made from ui/.
target_include_directories(pc_ui PRIVATE $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>)
# GCC 12 reports false maybe-uninitialized warnings when pushing std::variant commands built in place.
target_compile_options(pc_ui PRIVATE -Wno-maybe-uninitialized)
