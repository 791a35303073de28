# Tests mirror the source tree: tests/<module>/ holds the unit tests of core/<module>/.
# Each module folder adds its own gtest executable with prismcad_add_test() and, where Google Benchmark
# is present, its bench target (benchmarks are not tests: they are run by hand, see README).
include(GoogleTest)

# prismcad_add_test(NAME SOURCES... LIBS ...): a gtest executable registered with ctest.
function(prismcad_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PRISMCAD_SOURCE_DIR="${PRISMCAD_SOURCE_DIR}"
    PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OPENBLAS_NUM_THREADS=1")
endfunction()

# prismcad_add_bench(NAME SOURCES... LIBS ...): a Google Benchmark executable (not run by ctest).
function(prismcad_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(PRISMCAD_BUILD_BENCH AND benchmark_FOUND)
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
    target_compile_definitions(${name} PRIVATE
      PRISMCAD_SOURCE_DIR="${PRISMCAD_SOURCE_DIR}"
      PRISMCAD_ASSETS_DIR="${PRISMCAD_ASSETS_DIR}")
  endif()
endfunction()

if(PRISMCAD_TRAIN_ONLY)
  set(test_modules layering common voxel recipe data net)
else()
  set(test_modules layering common voxel mesh align input recipe model sketch data data_import net infer cad eval
      document render ui screenshots app hardening)
endif()
foreach(mod ${test_modules})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
