# The GUI targets (pc_gui, pc_gui_cmd) come from app/gui, added by app/CMakeLists.txt.
prismcad_add_test(test_ui SOURCES test_ui.cpp LIBS pc_gui_cmd pc_gui pc_render_glvnd)
target_compile_options(test_ui PRIVATE -Wno-maybe-uninitialized)

prismcad_add_bench(bench_ui SOURCES ${PRISMCAD_SOURCE_DIR}/tests/bench/bench_ui.cpp LIBS pc_gui pc_render_glvnd)
if(TARGET bench_ui)
  target_compile_options(bench_ui PRIVATE -Wno-maybe-uninitialized)
endif()
