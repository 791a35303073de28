# libFuzzer targets, one per reader (configured only with -DPRISMCAD_FUZZ=ON and clang; see
# scripts/fuzz and the README's Hardening section). The whole build is then instrumented with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt); these executables add
# libFuzzer's main. They are not ctest tests: scripts/fuzz runs each for a bounded time.

# prismcad_add_fuzzer(NAME LIBS...): fuzz_NAME from fuzz_NAME.cpp.
function(prismcad_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND PRISMCAD_FUZZERS fuzz_${name})
  set(PRISMCAD_FUZZERS ${PRISMCAD_FUZZERS} PARENT_SCOPE)
endfunction()

set(PRISMCAD_FUZZERS "")
prismcad_add_fuzzer(npy pc_voxel)
prismcad_add_fuzzer(binvox pc_voxel)
prismcad_add_fuzzer(vti pc_mesh)
prismcad_add_fuzzer(stl pc_mesh)
prismcad_add_fuzzer(obj pc_mesh)
prismcad_add_fuzzer(ply pc_mesh)
prismcad_add_fuzzer(step pc_cad)
prismcad_add_fuzzer(deepcad_json pc_data)
prismcad_add_fuzzer(fusion_json pc_data)
prismcad_add_fuzzer(model_json pc_model)
prismcad_add_fuzzer(sketch_json pc_sketch_geom)
# The script reader alone: pc_document links the network (LibTorch), which the reader does not need.
prismcad_add_fuzzer(script_json pc_recipe pc_common nlohmann_json::nlohmann_json)
target_sources(fuzz_script_json PRIVATE ${PRISMCAD_SOURCE_DIR}/core/document/command.cpp
                                        ${PRISMCAD_SOURCE_DIR}/core/document/command_json.cpp)

# `ninja fuzzers` builds them all (and only the libraries they need).
add_custom_target(fuzzers DEPENDS ${PRISMCAD_FUZZERS})
