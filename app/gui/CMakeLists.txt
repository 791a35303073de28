# app/gui: the GUI runners over ui/ and core/document.
#   pc_gui          the session (Document + UiState + ImGui frame), options, the headless runner;
#                   no GL provider: the executable links one render flavour (render/CMakeLists.txt).
#   pc_gui_window   the windowed runner (GLFW platform backend), GLVND flavour.
#   prismcad-gui-osmesa  the headless runner on OSMesa (`prismcad gui --backend osmesa` runs it).
add_library(pc_gui STATIC
  draw_damage.cpp
  gui_options.cpp
  gui_session.cpp
  run_headless.cpp
)
target_include_directories(pc_gui PRIVATE /usr/include/imgui/backends)
target_compile_definitions(pc_gui PRIVATE PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
target_link_libraries(pc_gui PUBLIC pc_ui pc_document pc_render CLI11::CLI11 PkgConfig::IMGUI)
target_compile_options(pc_gui PRIVATE -Wno-maybe-uninitialized)

add_library(pc_gui_window STATIC
  run_window.cpp
)
target_include_directories(pc_gui_window PRIVATE /usr/include/imgui/backends)
target_link_libraries(pc_gui_window PUBLIC pc_gui pc_render_glvnd glfw)

if(TARGET pc_render_osmesa)
  add_executable(prismcad-gui-osmesa osmesa_main.cpp)
  # pc_render_osmesa first: its ImGui OpenGL3 backend objects and libOSMesa's GL entry points win.
  target_link_libraries(prismcad-gui-osmesa PRIVATE pc_render_osmesa pc_gui)
endif()

# The `gui` subcommand of prismcad (app/cmd_gui.cpp) is compiled here so app/CMakeLists.txt only links
# pc_gui_cmd (and the osmesa runner is built alongside).
add_library(pc_gui_cmd STATIC ${PRISMCAD_SOURCE_DIR}/app/cmd_gui.cpp)
target_link_libraries(pc_gui_cmd PUBLIC pc_gui_window pc_gui CLI11::CLI11)
if(TARGET prismcad-gui-osmesa)
  add_dependencies(pc_gui_cmd prismcad-gui-osmesa)
endif()
