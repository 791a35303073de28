// libFuzzer target: the STL reader (core/mesh/mesh_io.h), ASCII and binary (detected from the content).
#include <cstddef>
#include <cstdint>

#include "core/mesh/mesh_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)prismcad::parse_stl(prismcad::fuzz::as_string(data, size), "fuzz.stl");
  return 0;
}
