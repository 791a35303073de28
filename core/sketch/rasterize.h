#pragma once
// Rasteriser: a Profile (closed loops of lines and arcs) to a square image, as a binary mask and as a
// signed distance image, the 2D inputs of the profile autoencoder (paper section 3.3: 128 x 128, SDF
// negative inside).
//
// Pixel frame: pixel (i, j) (i along x, j along y; Grid2 index (i, j)) covers [i, i+1] x [j, j+1] in
// pixel coordinates, its sample is the centre (i + 0.5, j + 0.5). A RasterFrame maps pixel coordinates
// to sketch coordinates: x_sketch = offset + scale * x_pixel (scale = sketch units per pixel), the same
// direction as CanonicalTransform in 3D. Returned grids have origin (0, 0) and spacing 1 (pixel units),
// and SDF values are in pixels.
//
// Mask: even-odd scanline fill of the loops (outer and holes) with arcs flattened to within
// `chord_tolerance` pixels, optionally supersampled; a pixel is inside when more than half of its
// samples are. SDF: exact distance from the pixel centre to the nearest line or arc (no flattening),
// negative where the mask is inside.

#include <vector>

#include "core/sketch/geometry.h"
#include "core/voxel/grid.h"

namespace prismcad {

struct RasterOptions {
  int size = 128;                ///< image width and height, pixels
  double margin = 4.0;           ///< normalised frame: free border on each side, pixels
  double chord_tolerance = 0.01; ///< max arc-to-chord distance, pixels
  int supersample = 1;           ///< samples per pixel along each axis (1: pixel centres only)
};

struct RasterFrame {
  int width = 128, height = 128;
  Vec2d offset{0, 0};  ///< sketch position of pixel coordinate (0, 0)
  double scale = 1.0;  ///< sketch units per pixel
  Vec2d to_sketch(Vec2d px) const { return offset + px * scale; }
  Vec2d to_pixel(Vec2d s) const { return (s - offset) / scale; }
};

/// The frame that centres the profile's bounding box in a size x size image and scales its longer side
/// to size - 2 * margin pixels.
RasterFrame normalizing_frame(const Profile& p, const RasterOptions& opt = {});

/// The x coordinates, sorted, where the edges of the closed polygons cross the horizontal line at
/// height y, by the half-open rule (an edge crosses when its end points lie on different sides of
/// y, so a vertex on the line is counted once): the spans between pairs of them are inside by the
/// even-odd rule. `xs` is cleared first (a buffer reused across lines).
void scanline_crossings(const std::vector<std::vector<Vec2d>>& polys, double y, std::vector<double>& xs);

/// Binary mask (1 inside) of the profile in `frame`.
Grid2u8 rasterize_mask(const Profile& p, const RasterFrame& frame, const RasterOptions& opt = {});

/// Signed distance image (pixels, negative inside) of the profile in `frame`.
Grid2f rasterize_sdf(const Profile& p, const RasterFrame& frame, const RasterOptions& opt = {});

struct RasterImage {
  RasterFrame frame;
  Grid2u8 mask;
  Grid2f sdf;
};
/// Normalised mask and SDF (frame from normalizing_frame).
RasterImage rasterize_normalized(const Profile& p, const RasterOptions& opt = {});

}  // namespace prismcad
