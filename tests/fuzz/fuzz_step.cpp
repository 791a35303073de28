// libFuzzer target: the STEP entry point (core/cad/step_read.h: OCCT reader, triangulation, welding), via a file.
#include <cstddef>
#include <cstdint>

#include "core/cad/step_read.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  prismcad::StepReadOptions opts;
  opts.parallel = false;  // one thread: findings reproduce
  const std::string& path = prismcad::fuzz::write_temp(data, size, ".step");
  (void)prismcad::read_step(path, opts);
  return 0;
}
