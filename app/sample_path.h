#pragma once
#include <string>
namespace prismcad::app {
/// Path of the bundled sample model (assets/samples/bracket.npy), found beside the binary's source
/// tree (build/bin/prismcad -> assets/samples/) or at the configured assets directory.
std::string bundled_sample_path();
}  // namespace prismcad::app
