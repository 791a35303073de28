// Orientation table and grid permutation.
#include "core/recipe/orientation.h"

#include <sstream>

namespace prismcad {
namespace {

const char* kAxis = "xyz";

Orientation make(int z_axis, bool z_flip, int x_axis) {
  Orientation o;
  o.src[2] = z_axis;
  o.flip[2] = z_flip;
  o.src[0] = x_axis;
  o.flip[0] = false;
  o.src[1] = 3 - z_axis - x_axis;
  o.flip[1] = false;
  if (orientation_determinant(o) < 0) o.flip[1] = true;  // make it a proper rotation
  return o;
}

}  // namespace

int orientation_determinant(const Orientation& o) {
  // Sign of the permutation times the product of the flips.
  int inversions = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      if (o.src[a] > o.src[b]) ++inversions;
  int s = (inversions % 2) ? -1 : 1;
  for (bool f : o.flip)
    if (f) s = -s;
  return s;
}

std::string Orientation::name() const {
  std::string s = "z=";
  s += flip[2] ? '-' : '+';
  s += kAxis[src[2]];
  s += " x=";
  s += flip[0] ? '-' : '+';
  s += kAxis[src[0]];
  return s;
}

const std::vector<Orientation>& all_orientations() {
  static const std::vector<Orientation> table = [] {
    std::vector<Orientation> t;
    for (int z = 2; z >= 0; --z)          // z first so identity comes first
      for (int zf = 0; zf < 2; ++zf)
        for (int x = 0; x < 3; ++x)
          if (x != z) t.push_back(make(z, zf != 0, x));
    return t;
  }();
  return table;
}

std::vector<Orientation> permutation_orientations() {
  std::vector<Orientation> out;
  for (const Orientation& o : all_orientations())
    if (!o.flip[2]) out.push_back(o);
  return out;
}

std::vector<Orientation> paper_orientations() {
  return {make(2, false, 0),   // identity
          make(1, false, 0),   // 90° about x: recipe z = input +y, recipe x = input x
          make(0, true, 2)};   // 90° about y: recipe z = input -x, recipe x = input +z
}

int orientation_index(const Orientation& o) {
  const auto& t = all_orientations();
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] == o) return int(i);
  return -1;
}

Expected<Orientation> parse_orientation(const std::string& name) {
  for (const Orientation& o : all_orientations())
    if (o.name() == name) return o;
  return Error(ErrorKind::InvalidValue, "unknown orientation '" + name + "' (expected e.g. \"z=+y x=+x\")");
}

template <typename T>
Grid3<T> to_recipe_frame(const Grid3<T>& in, const Orientation& o) {
  const std::array<int, 3> d{in.dim(o.src[0]), in.dim(o.src[1]), in.dim(o.src[2])};
  Grid3<T> out(d[0], d[1], d[2]);
  // Strides of the input per recipe axis, and the start offset.
  const std::array<long long, 3> in_stride{(long long)in.ny() * in.nz(), in.nz(), 1};
  std::array<long long, 3> step{};
  long long base = 0;
  for (int r = 0; r < 3; ++r) {
    long long s = in_stride[o.src[r]];
    if (o.flip[r]) {
      base += s * (d[r] - 1);
      step[r] = -s;
    } else {
      step[r] = s;
    }
  }
  const T* src = in.data();
  T* dst = out.data();
  size_t w = 0;
  for (int i = 0; i < d[0]; ++i)
    for (int j = 0; j < d[1]; ++j) {
      long long p = base + i * step[0] + j * step[1];
      for (int k = 0; k < d[2]; ++k, p += step[2]) dst[w++] = src[p];
    }
  return out;
}

template <typename T>
Grid3<T> from_recipe_frame(const Grid3<T>& rec, const Orientation& o) {
  std::array<int, 3> d{};
  for (int r = 0; r < 3; ++r) d[o.src[r]] = rec.dim(r);
  Grid3<T> out(d[0], d[1], d[2]);
  const std::array<long long, 3> out_stride{(long long)d[1] * d[2], d[2], 1};
  std::array<long long, 3> step{};
  long long base = 0;
  for (int r = 0; r < 3; ++r) {
    long long s = out_stride[o.src[r]];
    if (o.flip[r]) {
      base += s * (rec.dim(r) - 1);
      step[r] = -s;
    } else {
      step[r] = s;
    }
  }
  const T* src = rec.data();
  T* dst = out.data();
  size_t w = 0;
  for (int i = 0; i < rec.nx(); ++i)
    for (int j = 0; j < rec.ny(); ++j) {
      long long p = base + i * step[0] + j * step[1];
      for (int k = 0; k < rec.nz(); ++k, p += step[2]) dst[p] = src[w++];
    }
  return out;
}

template Grid3<float> to_recipe_frame(const Grid3<float>&, const Orientation&);
template Grid3<uint8_t> to_recipe_frame(const Grid3<uint8_t>&, const Orientation&);
template Grid3<float> from_recipe_frame(const Grid3<float>&, const Orientation&);
template Grid3<uint8_t> from_recipe_frame(const Grid3<uint8_t>&, const Orientation&);

Vec3d recipe_point_to_input(const Vec3d& p, const Orientation& o, double n) {
  Vec3d q;
  for (int r = 0; r < 3; ++r) q[o.src[r]] = o.flip[r] ? n - p[r] : p[r];
  return q;
}

Vec3d input_point_to_recipe(const Vec3d& p, const Orientation& o, double n) {
  Vec3d q;
  for (int r = 0; r < 3; ++r) q[r] = o.flip[r] ? n - p[o.src[r]] : p[o.src[r]];
  return q;
}

Vec3d recipe_dir_to_input(const Vec3d& d, const Orientation& o) {
  Vec3d q;
  for (int r = 0; r < 3; ++r) q[o.src[r]] = o.flip[r] ? -d[r] : d[r];
  return q;
}

}  // namespace prismcad
