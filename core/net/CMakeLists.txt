# pc_net_samples: training samples, their sources and the on-disk sample directory format (sample.h).
# Plain C++ (no torch), so the data generator and `prismcad synth` use it without linking LibTorch.
add_library(pc_net_samples STATIC
  sample.cpp
)
target_link_libraries(pc_net_samples PUBLIC pc_recipe pc_voxel pc_common PRIVATE nlohmann_json::nlohmann_json)

# pc_net: the extrusion network, the 2D profile autoencoder, training and checkpoints. The only target
# that includes torch headers (privately: its public headers are torch-free). Skipped without LibTorch.
if(NOT Torch_FOUND)
  message(STATUS "pc_net skipped: LibTorch not found")
  return()
endif()
add_library(pc_net STATIC
  net_options.cpp
  modules.cpp
  extrusion_net.cpp
  trainer.cpp
  profile_autoencoder.cpp
)
target_link_libraries(pc_net
  PUBLIC pc_net_samples pc_recipe pc_voxel pc_common
  PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
target_compile_options(pc_net PRIVATE ${TORCH_CXX_FLAGS})

# prismcad-train (app/train) links pc_net and nothing heavier; it is added from here so that it exists
# in every configuration that has pc_net, PRISMCAD_TRAIN_ONLY included.
if(EXISTS ${PRISMCAD_SOURCE_DIR}/app/train/CMakeLists.txt)
  add_subdirectory(${PRISMCAD_SOURCE_DIR}/app/train ${CMAKE_BINARY_DIR}/app/train)
endif()
