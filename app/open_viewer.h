#pragma once
#include <string>
namespace prismcad::app {
/// `prismcad [FILE]`: loads FILE (default: the bundled sample) and opens the viewer on its
/// marching-cubes surface. Returns the process exit code.
int open_viewer(const std::string& file, int max_frames);
/// Path of the bundled sample model.
std::string bundled_sample_path();
}  // namespace prismcad::app
