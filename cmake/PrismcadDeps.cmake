# Finds the third-party libraries. Every one comes from Debian's packages (scripts/install-deps).
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)

if(NOT PRISMCAD_TRAIN_ONLY)
  find_package(CLI11 REQUIRED)

  find_package(OpenCASCADE REQUIRED COMPONENTS FoundationClasses ModelingData ModelingAlgorithms Visualization ApplicationFramework DataExchange)
  # OCCT targets carry no include directories.
  include_directories(SYSTEM ${OpenCASCADE_INCLUDE_DIR})
  find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore IOGeometry IOPLY IOXML)

  find_path(SLVS_INCLUDE_DIR slvs.h REQUIRED)
  find_library(SLVS_LIBRARY slvs REQUIRED)
  add_library(prismcad_slvs INTERFACE)
  target_include_directories(prismcad_slvs SYSTEM INTERFACE ${SLVS_INCLUDE_DIR})
  target_link_libraries(prismcad_slvs INTERFACE ${SLVS_LIBRARY})

  find_package(NLopt REQUIRED)

  find_package(glfw3 REQUIRED)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)

  find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
endif()

# LibTorch: Debian's libtorch-dev, or the one bundled with a Python PyTorch (set Torch_DIR).
find_package(Torch REQUIRED)
message(STATUS "LibTorch found: ${TORCH_INSTALL_PREFIX}")

if(PRISMCAD_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(PRISMCAD_BUILD_BENCH)
  find_package(benchmark QUIET)
endif()
