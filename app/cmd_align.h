#pragma once
// prismcad align: the part's own frame (core/align/principal_frame.h) of a mesh, STEP solid or voxel
// grid (meshed by marching cubes first). Prints the rotation that aligns it, its angle from the
// identity, the share of the surface area that agrees with the frame and the method used. Exit 0 when
// a frame was found; 2 when the file cannot be read or holds no usable surface; 1 on a usage error.

namespace CLI { class App; }

namespace prismcad::app {

/// Registers `prismcad align FILE [--json OUT.json]`; the callback stores its exit code in `exit_code`.
void register_align_command(CLI::App& app, int& exit_code);

}  // namespace prismcad::app
