// libFuzzer target: the Wavefront OBJ reader (core/mesh/mesh_io.h).
#include <cstddef>
#include <cstdint>

#include "core/mesh/mesh_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)prismcad::parse_obj(prismcad::fuzz::as_string(data, size), "fuzz.obj");
  return 0;
}
