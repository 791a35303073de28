#pragma once
// `prismcad eval-heads [-n N] [--seed S] [--weights W] [--orientations 3|6|12] [--json OUT]`: the
// differentiable voxel model's quality on held-out synthetic parts (the test seed by default).
namespace CLI { class App; }
namespace prismcad::app {
void register_eval_heads_command(CLI::App& app, int& exit_code);
}  // namespace prismcad::app
