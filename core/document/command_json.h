#pragma once
// Scripts: a JSON list of commands, one object each whose single key names the command, e.g.
//   [{"open": "assets/samples/bracket.npy"}, {"frames": 3}, {"panel": "file_browser"},
//    {"view": "iso"}, {"rounding_preview": 3.7}, {"wireframe": true}, {"undo": null},
//    {"select_head": {"recipe": "B", "orientation": 2}}, {"panel": "heads"},
//    {"swap_sketch": {"loop": 0, "candidate": 1}}, {"set_parameter": {"loop": 0, "name": "width", "value": 30}},
//    {"cad_overlay": "deviation"}, {"export": {"format": "step", "path": "out.step"}},
//    {"interpolate": {"a": 0, "b": 1, "t": 0.5}}]
// select_head's recipe is a recipe id ("A".."R") or index; {"select_head": null} clears the override.
// {"panel": "file_browser"} opens a panel; {"panel": {"name": "file_browser", "open": false}} closes it.
// Relative "open" paths are resolved against `base_dir` when given (the script's directory or the
// working directory, as the caller decides).

#include <string>
#include <vector>

#include "core/common/expected.h"
#include "core/document/command.h"

namespace prismcad {

/// Parses a script. Errors name the entry index and what is wrong with it.
Expected<std::vector<Command>> parse_script(const std::string& json_text);
/// Reads and parses a script file; errors name the file.
Expected<std::vector<Command>> read_script(const std::string& path);
/// The JSON object of one command (for logs and round trips).
std::string command_to_json(const Command& c);

}  // namespace prismcad
