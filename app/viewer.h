#pragma once
// The interactive viewer window (GLFW + OpenGL 3.3 core): shows a marching-cubes surface with an orbit
// camera. Left drag orbits, right or middle drag pans, the wheel zooms, F fits the view, W toggles
// wireframe, Escape closes.

#include <string>

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad::app {

struct ViewerOptions {
  int width = 1280, height = 800;
  std::string title = "prismcad";
  int max_frames = -1;  ///< close after this many frames (-1: run until closed); for smoke tests
};

/// Opens a window showing `mesh`; returns when the window is closed. Fails (without a crash) when no
/// display or GL 3.3 context is available.
Status run_viewer(const TriMesh& mesh, const ViewerOptions& options);

}  // namespace prismcad::app
