#include "render/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "core/common/atomic_file.h"

namespace prismcad::render {

void flip_rows(Image& img) {
  size_t row = size_t(img.width) * 4;
  std::vector<uint8_t> tmp(row);
  for (int y = 0; y < img.height / 2; ++y) {
    uint8_t* a = img.rgba.data() + size_t(y) * row;
    uint8_t* b = img.rgba.data() + size_t(img.height - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
}

Status write_png(const std::string& path, const Image& img) {
  if (img.empty() || img.rgba.size() != size_t(img.width) * img.height * 4)
    return Error(ErrorKind::InvalidValue, path + ": image to write is empty or inconsistent");
  std::string bytes;
  auto sink = [](void* ctx, void* data, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size_t(size));
  };
  if (!stbi_write_png_to_func(sink, &bytes, img.width, img.height, 4, img.rgba.data(), img.width * 4))
    return Error(ErrorKind::Io, path + ": PNG encoding failed");
  return write_file_atomic(path, bytes);
}

Expected<Image> read_png(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes->data()),
                                            int(bytes->size()), &w, &h, &n, 4);
  if (!px) return Error(ErrorKind::Format, path + ": not a readable PNG (" + stbi_failure_reason() + ")");
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(px, px + size_t(w) * h * 4);
  stbi_image_free(px);
  return img;
}

CompareResult compare_images(const Image& actual, const Image& expected, const CompareOptions& opts) {
  CompareResult r;
  r.same_size = actual.width == expected.width && actual.height == expected.height &&
                actual.rgba.size() == expected.rgba.size() && !actual.empty();
  if (!r.same_size) return r;
  r.diff.width = expected.width;
  r.diff.height = expected.height;
  r.diff.rgba.resize(expected.rgba.size());
  size_t n = size_t(expected.width) * expected.height;
  for (size_t p = 0; p < n; ++p) {
    int d = 0;
    for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(actual.rgba[p * 4 + c]) - int(expected.rgba[p * 4 + c])));
    r.max_channel_delta = std::max(r.max_channel_delta, d);
    uint8_t* o = &r.diff.rgba[p * 4];
    if (d > opts.channel_tolerance) {
      ++r.bad_pixels;
      o[0] = 255; o[1] = 0; o[2] = 0;
    } else {
      for (int c = 0; c < 3; ++c) o[c] = uint8_t(expected.rgba[p * 4 + c] / 4);
    }
    o[3] = 255;
  }
  r.match = double(r.bad_pixels) <= opts.max_bad_fraction * double(n);
  return r;
}

}  // namespace prismcad::render
