// libFuzzer target: the headless UI script reader (core/document/command_json.h); every parsed command is
// written back with command_to_json and the result must parse again.
#include <cstddef>
#include <cstdint>

#include <cstdlib>
#include <string>
#include "core/document/command_json.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto cmds = prismcad::parse_script(prismcad::fuzz::as_string(data, size));
  if (!cmds) return 0;
  std::string text = "[";
  for (size_t i = 0; i < cmds->size(); ++i) text += (i ? "," : "") + prismcad::command_to_json((*cmds)[i]);
  text += "]";
  auto again = prismcad::parse_script(text);
  if (!again || again->size() != cmds->size()) std::abort();  // a written script must read back
  return 0;
}
