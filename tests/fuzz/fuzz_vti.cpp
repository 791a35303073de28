// libFuzzer target: the VTK XML image data reader (core/mesh/vti_io.h).
#include <cstddef>
#include <cstdint>

#include "core/mesh/vti_io.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = prismcad::fuzz::write_temp(data, size, ".vti");
  (void)prismcad::read_vti(path);
  return 0;
}
