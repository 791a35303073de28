// libFuzzer target: the sketch / template JSON reader (core/sketch/sketch_json.h), parse and validation.
#include <cstddef>
#include <cstdint>

#include "core/sketch/sketch_json.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)prismcad::sketch_from_json_text(prismcad::fuzz::as_string(data, size), "fuzz.json");
  return 0;
}
