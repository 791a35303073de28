cmake_minimum_required(VERSION 3.20)
project(prismcad VERSION 0.1.0 LANGUAGES C CXX)

# prismcad: rounded voxel models to editable prismatic CAD.
# Libraries depend one way only: core <- render <- ui <- app. Each core/ folder is its own target.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Build only what LibTorch alone needs (prismcad-train on a machine without OCCT, VTK or GL).
option(PRISMCAD_TRAIN_ONLY "Build only core pieces without OCCT/VTK/GL, plus prismcad-train" OFF)
option(PRISMCAD_BUILD_TESTS "Build unit tests" ON)
option(PRISMCAD_BUILD_BENCH "Build Google Benchmark targets" ON)
option(PRISMCAD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PRISMCAD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; instruments everything)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(PRISMCAD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Fuzzing: coverage + ASan + UBSan on every target; only tests/fuzz links libFuzzer's main.
if(PRISMCAD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PRISMCAD_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(PrismcadDeps)

set(PRISMCAD_SOURCE_DIR ${CMAKE_SOURCE_DIR})
set(PRISMCAD_ASSETS_DIR ${CMAKE_SOURCE_DIR}/assets)

if(PRISMCAD_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(core)
if(NOT PRISMCAD_TRAIN_ONLY)
  add_subdirectory(render)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
if(PRISMCAD_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PRISMCAD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
