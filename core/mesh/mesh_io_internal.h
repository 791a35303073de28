#pragma once
// Helpers shared by the hand-written mesh parsers and writers (stl_io.cpp, obj_io.cpp, ply_io.cpp).
// Internal to pc_mesh: not part of the public API.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/expected.h"
#include "core/mesh/tri_mesh.h"

namespace prismcad::mesh_io_detail {

inline Error format_error(const std::string& name, const std::string& msg) {
  return Error(ErrorKind::Format, name + ": " + msg);
}
inline Error value_error(const std::string& name, const std::string& msg) {
  return Error(ErrorKind::InvalidValue, name + ": " + msg);
}

/// Iterates over lines (LF, CRLF or CR endings), counting them from 1.
class LineReader {
 public:
  LineReader(const char* begin, const char* end) : p_(begin), end_(end) {}
  bool next(std::string_view& line) {
    if (p_ >= end_) return false;
    const char* s = p_;
    while (p_ < end_ && *p_ != '\n' && *p_ != '\r') ++p_;
    line = std::string_view(s, size_t(p_ - s));
    if (p_ < end_) {
      char c = *p_++;
      if (c == '\r' && p_ < end_ && *p_ == '\n') ++p_;
    }
    ++line_no_;
    return true;
  }
  size_t line_number() const { return line_no_; }
  const char* position() const { return p_; }

 private:
  const char* p_;
  const char* end_;
  size_t line_no_ = 0;
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r' || c == '\n'; }

/// Splits on whitespace into `out` (cleared first).
inline void split_ws(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  size_t i = 0, n = s.size();
  while (i < n) {
    while (i < n && is_space(s[i])) ++i;
    if (i >= n) break;
    size_t j = i;
    while (j < n && !is_space(s[j])) ++j;
    out.push_back(s.substr(i, j - i));
    i = j;
  }
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Parses a whole token as a double (locale independent; accepts a leading '+').
inline bool parse_double(std::string_view t, double& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

/// Parses a whole token as a signed 64-bit integer.
inline bool parse_int(std::string_view t, int64_t& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

/// Appends the shortest decimal text that reads back to exactly `v`.
inline void append_number(std::string& s, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, size_t(r.ptr - buf));
}
inline void append_number(std::string& s, float v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, size_t(r.ptr - buf));
}
inline void append_int(std::string& s, int64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s.append(buf, size_t(r.ptr - buf));
}

inline bool finite(const Vec3d& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Checks a mesh before writing: triangles present, indices in range, coordinates finite.
inline Status check_writable(const TriMesh& m, const std::string& name) {
  if (m.triangles.empty()) return value_error(name, "mesh has no triangles to write");
  const int64_t n = int64_t(m.vertices.size());
  for (size_t t = 0; t < m.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (m.triangles[t][c] < 0 || m.triangles[t][c] >= n)
        return value_error(name, "triangle " + std::to_string(t) + " has vertex index " +
                                     std::to_string(m.triangles[t][c]) + " out of range [0, " +
                                     std::to_string(n) + ")");
  for (size_t i = 0; i < m.vertices.size(); ++i)
    if (!finite(m.vertices[i]))
      return value_error(name, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
  return {};
}

/// Little-endian load/store helpers (the host is assumed little-endian, checked at compile time).
static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE sizes");
inline uint32_t load_u32le(const char* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  v = __builtin_bswap32(v);
#endif
  return v;
}
inline float load_f32le(const char* p) {
  uint32_t u = load_u32le(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline void store_u32le(std::string& s, uint32_t v) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  v = __builtin_bswap32(v);
#endif
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}
inline void store_f32le(std::string& s, float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  store_u32le(s, u);
}

/// Triangulates the polygon face[0..n) (indices into `verts`, counter-clockwise seen from outside,
/// n >= 3) into exactly n - 2 triangles written to out[0..n-2), keeping its orientation. A convex
/// polygon (in the plane of its Newell normal) is fanned from face[0], as before; a non-convex one is
/// ear-clipped in that plane: a fan from a vertex that does not see the whole polygon makes triangles
/// that overlap each other and cover points outside the face (their parity is still right, but the
/// surface and the distance to it are not). Degenerate or self-intersecting polygons, where no ear is
/// found, fan their remaining vertices. Ear clipping costs up to O(n³) on adversarial polygons:
/// `budget`, when given, counts the corner tests left for the whole file (each candidate ear costs
/// the polygon's remaining corner count); once it runs out, polygons are fanned. Polygons of more
/// than 4096 corners are always fanned.
void triangulate_polygon(const std::vector<Vec3d>& verts, const int* face, size_t n, std::array<int, 3>* out,
                         uint64_t* budget = nullptr);

/// Corner tests allowed for ear clipping per file: under two seconds (about 2 ns a test), far more
/// than real files need (a 6-gon costs under 40; 200 comb-shaped 2000-gons, 8e8).
constexpr uint64_t kEarClipBudget = 1'000'000'000;

/// Re-triangulates the polygons recorded while parsing: each was fanned into triangles [first,
/// first + n - 2) of `m`; `corners` holds their vertex indices one polygon after the other.
struct PendingPolygons {
  std::vector<size_t> first_triangle;
  std::vector<size_t> corner_start;
  std::vector<int> corners;
  void add(size_t first, const int* face, size_t n) {
    first_triangle.push_back(first);
    corner_start.push_back(corners.size());
    corners.insert(corners.end(), face, face + n);
  }
  void apply(TriMesh& m) const {
    uint64_t budget = kEarClipBudget;
    for (size_t p = 0; p < first_triangle.size(); ++p) {
      const size_t b = corner_start[p], e = p + 1 < corner_start.size() ? corner_start[p + 1] : corners.size();
      triangulate_polygon(m.vertices, corners.data() + b, e - b, m.triangles.data() + first_triangle[p], &budget);
    }
  }
};

// Per-format serialisers (bytes, checks already done by the caller).
std::string serialize_stl_binary(const TriMesh& m, const std::string& header);
std::string serialize_stl_ascii(const TriMesh& m, const std::string& solid_name);
std::string serialize_obj(const TriMesh& m);
std::string serialize_ply(const TriMesh& m, bool binary, bool big_endian, bool use_double);

}  // namespace prismcad::mesh_io_detail
