// libFuzzer target: the PLY reader (core/mesh/mesh_io.h): ASCII, binary little and big endian.
#include <cstddef>
#include <cstdint>

#include "core/mesh/mesh_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)prismcad::parse_ply(prismcad::fuzz::as_string(data, size), "fuzz.ply");
  return 0;
}
