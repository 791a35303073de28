#pragma once
// Real geometry for the network tests: parts built by core/recipe's ground-truth voxelizer from
// rectangle and disc profiles, with their SDF from core/voxel's exact distance transform.
#include <cmath>

#include "core/net/sample.h"
#include "core/recipe/assemble.h"
#include "core/voxel/distance_transform.h"

namespace prismcad::testing {

/// Binary (1 outside) 128² profile of a rectangle, in voxel units (profile frame of assemble.h).
inline Grid2f rect_profile(double u0, double u1, double v0, double v1) {
  Grid2f im(128, 128, 1.0f);
  im.set_origin({0.25, 0.25});
  im.set_spacing(0.5);
  for (int p = 0; p < 128; ++p)
    for (int q = 0; q < 128; ++q) {
      double u = 0.5 + 0.5 * p, v = 0.5 + 0.5 * q;
      if (u > u0 && u < u1 && v > v0 && v < v1) im(p, q) = 0.0f;
    }
  return im;
}

/// Binary (1 outside) 128² profile of a disc.
inline Grid2f disc_profile(double cu, double cv, double r) {
  Grid2f im(128, 128, 1.0f);
  im.set_origin({0.25, 0.25});
  im.set_spacing(0.5);
  for (int p = 0; p < 128; ++p)
    for (int q = 0; q < 128; ++q) {
      double u = 0.5 + 0.5 * p - cu, v = 0.5 + 0.5 * q - cv;
      if (u * u + v * v < r * r) im(p, q) = 0.0f;
    }
  return im;
}

/// A complete training sample of `recipe` from binary profiles and (start, end) planes.
inline Sample make_sample(int recipe, std::vector<Grid2f> profiles, const std::vector<std::pair<double, double>>& planes) {
  Sample s;
  s.recipe = recipe;
  const Recipe& r = recipe_at(recipe);
  auto occ = voxelize_recipe(r, profiles, planes);
  s.target = occ ? *occ : Grid3u8(64, 64, 64, 0);
  s.input_sdf = signed_distance_from_occupancy(s.target);
  s.profiles = std::move(profiles);
  for (const auto& p : planes) {
    s.starts.push_back(start_array_from_plane(p.first));
    s.ends.push_back(end_array_from_plane(p.second));
  }
  return s;
}

/// Four different parts: a plate (A), a plate with a boss (B), a plate with a round pocket (C) and a
/// block with an orthogonal slot (E).
inline std::vector<Sample> tiny_batch() {
  std::vector<Sample> b;
  b.push_back(make_sample(0, {rect_profile(6, 58, 12, 52)}, {{20, 36}}));
  b.push_back(make_sample(1, {rect_profile(6, 58, 6, 58), disc_profile(32, 32, 12)}, {{10, 26}, {26, 50}}));
  b.push_back(make_sample(2, {disc_profile(32, 32, 26), disc_profile(32, 32, 10)}, {{12, 44}, {30, 44}}));
  b.push_back(make_sample(4, {rect_profile(8, 56, 8, 56), rect_profile(26, 38, 30, 60)}, {{8, 40}, {0, 64}}));
  return b;
}

}  // namespace prismcad::testing
