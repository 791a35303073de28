// libFuzzer target: the parametric model JSON reader (core/model/model_json.h), parse and validation.
#include <cstddef>
#include <cstdint>

#include "core/model/model_json.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)prismcad::model_from_json_text(prismcad::fuzz::as_string(data, size), "fuzz.json");
  return 0;
}
