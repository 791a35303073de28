#pragma once
// `prismcad heads IN [--weights W] [--orientations 3|6|12] [--top 10] [--json OUT] [--mesh DIR]`:
// the ranked table of (head, orientation) pairs of the extrusion network for one input.
namespace CLI { class App; }
namespace prismcad::app {
void register_heads_command(CLI::App& app, int& exit_code);
}  // namespace prismcad::app
