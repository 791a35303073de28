#pragma once
// prismcad bench2d [--n N] [--seed S] [--json OUT] [-k K] [--fit F] [--sdf-only | --mask-only]
// Retrieval and sketch fitting measured on held-out profile loops (see cmd_bench2d.cpp): one figure per
// line ("fit IoU 0.951 ± 0.060", "retrieval IoU ...", "mask-input fit IoU ...", family retrieval
// rates, milliseconds per loop for embedding, search and fitting).

namespace CLI {
class App;
}

namespace prismcad::app {
void register_bench2d_command(CLI::App& app, int& exit_code);
}  // namespace prismcad::app
