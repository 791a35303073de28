#pragma once
#include <string>
namespace prismcad::app {
/// Path of a file under assets/ (e.g. "weights/extrusion_net.pt"), found beside the binary's source
/// tree (build/bin/prismcad -> assets/) or at the configured assets directory.
std::string asset_path(const std::string& relative);
/// The bundled sample model, assets/samples/bracket.npy.
inline std::string bundled_sample_path() { return asset_path("samples/bracket.npy"); }
}  // namespace prismcad::app
