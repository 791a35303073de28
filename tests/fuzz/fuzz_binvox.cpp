// libFuzzer target: the .binvox reader (core/voxel/binvox_io.h), occupancy and signed distance.
#include <cstddef>
#include <cstdint>

#include "core/voxel/binvox_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = prismcad::fuzz::write_temp(data, size, ".binvox");
  (void)prismcad::read_binvox(path);
  return 0;
}
