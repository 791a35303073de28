// libFuzzer target: the DeepCAD JSON importer (core/data/import_cad_json.h).
#include <cstddef>
#include <cstdint>

#include "core/data/import_cad_json.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  (void)prismcad::parse_cad_json(prismcad::fuzz::as_string(data, size), prismcad::CadJsonFormat::DeepCad,
                                 "fuzz.json");
  return 0;
}
