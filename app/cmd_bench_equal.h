#pragma once
// prismcad bench-equal [--n N] [--seed S] [--rounding R] [--json OUT]
// The false-fire rate of the cross-loop rule equal_circle_holes (core/model/model_repair.h) on
// synthetic parts whose truth is known (see cmd_bench_equal.cpp): of the hole pairs the rule made
// equal in the reconstructed models, how many are not equal in the truth.

namespace CLI {
class App;
}

namespace prismcad::app {
void register_bench_equal_command(CLI::App& app, int& exit_code);
}  // namespace prismcad::app
