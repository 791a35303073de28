#pragma once
// Image: 8-bit RGBA pixels, top row first. PNG read/write (stb) and the comparison used by the
// screenshot-regression tests: per-channel absolute differences against a tolerance, with a diff image
// (mismatching pixels red over a faded copy of the expected image) to look at when a test fails.
// No GL here: the tests and tools can use it without a context.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/expected.h"

namespace prismcad::render {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  ///< width * height * 4 bytes, row-major, top row first
  bool empty() const { return width == 0 || height == 0; }
};

/// Reverses the row order in place (GL reads bottom-up).
void flip_rows(Image& img);

/// Writes a PNG atomically (core/common/atomic_file.h). Errors name the path.
Status write_png(const std::string& path, const Image& img);
/// Reads a PNG (any channel count, converted to RGBA). Errors name the path.
Expected<Image> read_png(const std::string& path);

struct CompareOptions {
  int channel_tolerance = 2;        ///< a pixel matches when every channel differs by at most this
  double max_bad_fraction = 0.0005; ///< the images match when at most this fraction of pixels mismatch
};

struct CompareResult {
  bool same_size = false;
  bool match = false;           ///< same size and bad_pixels within max_bad_fraction
  size_t bad_pixels = 0;        ///< pixels with a channel difference above the tolerance
  int max_channel_delta = 0;    ///< largest channel difference anywhere
  Image diff;                   ///< expected faded to 25%, mismatching pixels pure red
};

/// Compares `actual` with `expected`. Different sizes never match (diff is then empty).
CompareResult compare_images(const Image& actual, const Image& expected, const CompareOptions& opts = {});

}  // namespace prismcad::render
