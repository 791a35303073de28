# app/gui is added by app/CMakeLists.txt; until it is, add it here so the UI tests build.
if(NOT TARGET pc_gui)
  add_subdirectory(${PRISMCAD_SOURCE_DIR}/app/gui ${CMAKE_BINARY_DIR}/app/gui)
endif()
prismcad_add_test(test_ui SOURCES test_ui.cpp LIBS pc_gui_cmd pc_gui pc_render_glvnd)
target_compile_options(test_ui PRIVATE -Wno-maybe-uninitialized)

# The screenshot-regression tests live beside (tests/screenshots/); tests/CMakeLists.txt does not list
# that folder, so it is added from here.
add_subdirectory(${PRISMCAD_SOURCE_DIR}/tests/screenshots ${CMAKE_BINARY_DIR}/tests/screenshots)

prismcad_add_bench(bench_ui SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_ui.cpp LIBS pc_gui pc_render_glvnd)
if(TARGET bench_ui)
  target_compile_options(bench_ui PRIVATE -Wno-maybe-uninitialized)
endif()
