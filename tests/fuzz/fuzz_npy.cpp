// libFuzzer target: the .npy reader (core/voxel/npy_io.h), through a file as users give it; no sidecar.
#include <cstddef>
#include <cstdint>

#include "core/voxel/npy_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  prismcad::NpyReadOptions opts;
  opts.read_sidecar = false;
  const std::string& path = prismcad::fuzz::write_temp(data, size, ".npy");
  (void)prismcad::read_npy_grid3(path, opts);
  (void)prismcad::read_npy_grid2(path, opts);
  return 0;
}
