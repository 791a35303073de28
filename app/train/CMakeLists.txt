# prismcad-train: trains the extrusion network (3d) and the profile autoencoder (2d). Links LibTorch
# through pc_net, generates data with pc_data, and nothing heavier (no OCCT, VTK, GL, slvs, NLopt, CLI11: args.cpp is a small
# hand-written parser), so it builds with PRISMCAD_TRAIN_ONLY on a GPU machine. Added from
# core/net/CMakeLists.txt (it exists exactly when pc_net does).
add_executable(prismcad-train
  train_main.cpp
  args.cpp
)
target_link_libraries(prismcad-train PRIVATE pc_net pc_data pc_recipe pc_voxel pc_common)
target_compile_definitions(prismcad-train PRIVATE PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
