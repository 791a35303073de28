#pragma once
// From a profile image to loops (paper section 4.4): the decoded 2n x 2n profile image of an extrusion
// is binarised, split into connected components, and each component into its outer loop (the component
// with its holes filled) and its holes (filled minus original, each hole connected component a loop of
// its own). For every loop a square query image is cut around its mask and resampled to 128 x 128, as
// the 2D autoencoder and the sketch fitting read it.
//
// Frames and units:
//  * profile pixel coordinates: pixel (p, q) of the profile image (Grid2 index (p, q), p along u)
//    covers [p, p+1] x [q, q+1]. With the recipe's profile image frame (assemble.h: origin 0.25, spacing
//    0.5 voxel units) a profile pixel coordinate x maps to u = 0.25 + 0.5 x voxel units (v likewise).
//    The map is taken from the options (image_origin, image_spacing; defaults: the recipe frame), not
//    from the Grid2's own origin/spacing, which network outputs leave at 0 and 1.
//  * query pixel coordinates: pixel (a, b) of a query image covers [a, a+1] x [b, b+1], sample at the
//    centre, as core/sketch/rasterize.h. LoopCrop maps them to profile pixel coordinates and
//    `frame` (a RasterFrame) maps them straight to the (u, v) voxel frame of the profile plane, so a
//    sketch fitted in query pixels is placed back with (u, v) = frame.offset + frame.scale * x_query.
//  * query SDF values are in query pixels, negative inside (signed_distance_from_occupancy).
//
// Connectivity: foreground components are 8-connected by default (option: 4); the background, and so
// the holes, use the complementary connectivity (4 for an 8-connected foreground), the usual digital
// topology pairing, so a diagonal gap in a ring does not open the hole.

#include <vector>

#include "core/common/expected.h"
#include "core/sketch/rasterize.h"
#include "core/voxel/grid.h"

namespace prismcad {

enum class LoopResample : int {
  Nearest = 0,  ///< the profile pixel under each query pixel centre
  Area = 1,     ///< area-weighted coverage of the query pixel's footprint, inside when >= 0.5
};

struct ProfileLoopOptions {
  float threshold = 0.0f;     ///< binarisation threshold
  bool inside_below = true;   ///< true: inside where value < threshold (logits, SDF: negative inside);
                              ///< false: inside where value > threshold (an occupancy image, 1 inside)
  int connectivity = 8;       ///< 8 or 4: connectivity of the foreground; the background uses 4 or 8
  int min_pixels = 4;         ///< components and holes with fewer profile pixels are dropped as specks
  int query_size = 128;       ///< query image width and height, pixels
  double margin = 4.0;        ///< free border of the query image on each side, query pixels: the
                              ///< loop's longer bounding-box side spans query_size - 2 * margin pixels
  LoopResample resample = LoopResample::Area;
  double image_origin = 0.25;   ///< (u, v) of profile pixel coordinate 0 (min corner), voxel units
  double image_spacing = 0.5;   ///< voxel units per profile pixel
};

/// Query pixel -> profile pixel: x_profile = offset + scale * x_query (scale = profile pixels per
/// query pixel, > 0).
struct LoopCrop {
  Vec2d offset{0, 0};
  double scale = 1.0;
  Vec2d to_profile(Vec2d q) const { return offset + q * scale; }
  Vec2d to_query(Vec2d p) const { return (p - offset) / scale; }
};

struct ProfileLoop {
  bool hole = false;       ///< false: outer loop of a component; true: a hole of component `component`
  int component = 0;       ///< index of the connected component (0.., order of first pixel in C order)
  int pixels = 0;          ///< profile pixels of the loop's region
  int lo[2] = {0, 0};      ///< bounding box of the region, profile pixels, inclusive
  int hi[2] = {0, 0};
  Grid2u8 mask;            ///< the loop's region in the profile image frame (1 inside), same size
  Grid2u8 query_mask;      ///< query_size^2, 1 inside
  Grid2f query_sdf;        ///< query_size^2, query pixels, negative inside
  LoopCrop crop;           ///< query pixel -> profile pixel
  RasterFrame frame;       ///< query pixel -> (u, v) of the profile plane, voxel units (image_origin/spacing)
};

struct ProfileLoops {
  Grid2u8 binary;                  ///< the binarised profile (1 inside), specks kept
  int components = 0;              ///< components kept (outer loops)
  std::vector<ProfileLoop> loops;  ///< per kept component: its outer loop, then its holes
};

/// Binary image (1 inside) of a profile image by the options' threshold and convention.
Grid2u8 binarize_profile(const Grid2f& image, const ProfileLoopOptions& opt = {});

/// Labels of the connected components of `mask` (non-zero pixels), 0 for background, 1..count in C
/// order of first pixel; `connectivity` 4 or 8. Returns the count.
int label_components(const Grid2u8& mask, int connectivity, std::vector<int>* labels);

/// The region with its holes filled: every pixel not reachable from the image border through
/// background pixels (background connectivity `background_connectivity`, 4 or 8).
Grid2u8 fill_holes(const Grid2u8& region, int background_connectivity);

/// Query image of a region: crop around its bounding box with the margin, resample, SDF. Fills
/// query_mask, query_sdf, crop, frame, pixels, lo, hi of `loop` (mask must be set). Error when the
/// region is empty.
Status make_loop_query(const Grid2u8& region, const ProfileLoopOptions& opt, ProfileLoop* loop);

/// The whole pipeline on a profile image (logits, SDF or occupancy by the options). Error (InvalidValue)
/// for an empty image or bad options; an image with no inside pixel gives no loops (not an error).
Expected<ProfileLoops> extract_profile_loops(const Grid2f& image, const ProfileLoopOptions& opt = {});

}  // namespace prismcad
