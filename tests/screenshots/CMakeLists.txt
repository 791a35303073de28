# Screenshot-regression tests (see test_screenshots.cpp). test_screenshots renders with EGL (the
# backend the goldens were made with); test_screenshots_osmesa renders the same scenarios with OSMesa
# and compares with the same goldens (Mesa's llvmpipe gives the same pixels through both).
prismcad_add_test(test_screenshots SOURCES test_screenshots.cpp LIBS pc_gui pc_render_glvnd)
target_compile_definitions(test_screenshots PRIVATE PRISMCAD_SCREENSHOT_OUT="${CMAKE_BINARY_DIR}/screenshots")
if(TARGET pc_render_osmesa)
  prismcad_add_test(test_screenshots_osmesa SOURCES test_screenshots.cpp LIBS pc_render_osmesa pc_gui)
  target_compile_definitions(test_screenshots_osmesa PRIVATE PRISMCAD_SCREENSHOT_OUT="${CMAKE_BINARY_DIR}/screenshots")
endif()
