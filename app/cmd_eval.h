#pragma once
// prismcad eval INPUTS... --out results.jsonl [--round R ...] [--jobs N] [--shard i/N] [--table OUT.md]
// prismcad eval --merge A.jsonl B.jsonl ... [--table OUT.md]
// Evaluation like the paper's Table 1 (core/eval): every input (DeepCAD / Fusion 360 JSON, STEP,
// meshes, grids, synthetic sample folders; a directory expands to the inputs in it) at every rounding
// radius is imported, rounded, reconstructed and scored, one JSON line per (input, radius) appended to
// --out as soon as it is done; a rerun skips what the file already holds (resume after a kill), and
// --shard i/N takes every N-th input (i from 0) so shards can run as separate processes. The summary
// table (valid ratio, CAD IoU, voxel IoU, Chamfer, time; overall, per source, per radius and on the
// axis-aligned ≤ 3 extrusion subset) of everything in --out is printed at the end, or, with --merge,
// of the named files deduplicated by (input, round).
// --jobs N > 1 sets OMP_NUM_THREADS=1 (unless set) so that each worker runs torch on one thread.
// Exit codes: 0 the run finished (failed inputs are lines with an error, not a failed run); 1 usage;
// 2 an error of the run itself (missing weights, unwritable results file, unreadable merge file).
namespace CLI {
class App;
}
namespace prismcad::app {
void register_eval_command(CLI::App& app, int& exit_code);
}  // namespace prismcad::app
