# app: the prismcad executable (GUI when given no subcommand, CLI subcommands with CLI11) and
# prismcad-train (LibTorch only).
if(NOT PRISMCAD_TRAIN_ONLY)
  add_executable(prismcad
    main.cpp
    cmd_info.cpp
    cmd_voxelize.cpp
    cmd_round.cpp
    cmd_mesh.cpp
    cmd_templates.cpp
    cmd_import.cpp
    cmd_synth.cpp
    cmd_build.cpp
    cmd_heads.cpp
    cmd_eval_heads.cpp
    cmd_eval.cpp
    eval_gallery.cpp
    cmd_reconstruct.cpp
    cmd_bench2d.cpp
    cmd_bench_equal.cpp
    cmd_align.cpp
    asset_paths.cpp
  )
  target_compile_definitions(prismcad PRIVATE PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
  # The desktop application (app/gui/): pc_gui_cmd holds the gui subcommand and builds the OSMesa runner.
  add_subdirectory(gui)
  target_link_libraries(prismcad PRIVATE pc_gui_cmd)
  target_include_directories(prismcad SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  target_link_libraries(prismcad PRIVATE nlohmann_json::nlohmann_json)
  target_link_libraries(prismcad PRIVATE pc_align)
  target_link_libraries(prismcad PRIVATE pc_render pc_eval_job pc_eval pc_infer pc_input pc_cad pc_model pc_data pc_mesh pc_voxel pc_sketch pc_common CLI11::CLI11)
endif()
# prismcad-train (app/train/) is added from core/net, the only place LibTorch is found and linked.

# Rebuilds the bundled samples of assets/samples/ (run by hand; see assets/samples/README.md).
if(NOT PRISMCAD_TRAIN_ONLY)
  add_executable(prismcad-make-samples ${PRISMCAD_ASSETS_DIR}/samples/make_samples.cpp)
  target_link_libraries(prismcad-make-samples PRIVATE pc_voxel pc_common)
endif()
