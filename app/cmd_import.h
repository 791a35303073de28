#pragma once
// prismcad import deepcad|fusion IN.json -o OUT.npy [--target OUT_target.npy] [--step OUT.step]
//                 [--round R] [--res 64] [--margin 2] [--strict]
//
// Imports a DeepCAD JSON or Fusion 360 Gallery reconstruction JSON file (core/data/import_cad_json.h),
// builds the solid with OpenCASCADE (core/cad/sequence_build.h, millimetres), and writes:
//  - OUT.npy: the input SDF in the canonical frame (res³ voxel units, origin 0, spacing 1, so no
//    sidecar), rounded by R voxels when --round is given (the paper's augmentation);
//  - OUT_target.npy (--target): the unrounded occupancy (uint8, 1 inside) in the same frame;
//  - OUT.step (--step): the built solid, in millimetres.
// The canonical-to-mm transform, the solid's volume and validity and the file's reference values
// are printed. Features the importer skips (extrudes without profiles) are warnings, or
// errors with --strict. Every output is written atomically, and when any step fails no output is
// left behind: "prismcad: error: ..." on stderr and exit code 2 (an invalid solid is such a failure).

namespace CLI { class App; }

namespace prismcad::app {

/// Registers the `import` subcommand; its callback stores its exit code in `exit_code`.
void register_import_command(CLI::App& app, int& exit_code);

}  // namespace prismcad::app
