// Mesh file format detection, dispatch and atomic writing. The per-format parsers live in
// stl_io.cpp, obj_io.cpp and ply_io.cpp. See mesh_io.h.

#include "core/mesh/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/common/atomic_file.h"
#include "core/mesh/mesh_io_internal.h"

namespace prismcad {
using namespace mesh_io_detail;

const char* mesh_format_name(MeshFormat f) {
  switch (f) {
    case MeshFormat::StlAscii: return "stl-ascii";
    case MeshFormat::StlBinary: return "stl-binary";
    case MeshFormat::Obj: return "obj";
    case MeshFormat::PlyAscii: return "ply-ascii";
    case MeshFormat::PlyBinaryLittleEndian: return "ply-binary-little-endian";
    case MeshFormat::PlyBinaryBigEndian: return "ply-binary-big-endian";
    default: return "unknown";
  }
}

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

bool has_nul(const std::string& b, size_t limit) {
  return std::find(b.begin(), b.begin() + std::min(limit, b.size()), '\0') != b.begin() + std::min(limit, b.size());
}

bool starts_with_word(const std::string& b, const char* w) {
  size_t i = 0;
  while (i < b.size() && is_space(b[i])) ++i;
  size_t n = std::strlen(w);
  if (b.size() - i < n) return false;
  for (size_t k = 0; k < n; ++k)
    if (std::tolower(static_cast<unsigned char>(b[i + k])) != w[k]) return false;
  return i + n == b.size() || is_space(b[i + n]);
}

bool looks_like_obj(const std::string& b) {
  LineReader lines(b.data(), b.data() + std::min<size_t>(b.size(), 1 << 16));
  std::string_view line;
  std::vector<std::string_view> tok;
  int records = 0;
  while (lines.next(line) && records < 8) {
    split_ws(line, tok);
    if (tok.empty() || tok[0].front() == '#') continue;
    std::string_view k = tok[0];
    if (k == "v" || k == "vt" || k == "vn" || k == "f" || k == "o" || k == "g" || k == "s" || k == "mtllib" ||
        k == "usemtl" || k == "l" || k == "p")
      ++records;
    else
      return false;
  }
  return records > 0;
}

MeshFormat ply_format_from_header(const std::string& b) {
  size_t pos = b.find("\nformat ");
  if (pos == std::string::npos || pos > 4096) return MeshFormat::PlyAscii;
  std::string_view rest(b.data() + pos + 8, std::min<size_t>(32, b.size() - pos - 8));
  if (rest.substr(0, 20) == "binary_little_endian") return MeshFormat::PlyBinaryLittleEndian;
  if (rest.substr(0, 17) == "binary_big_endian") return MeshFormat::PlyBinaryBigEndian;
  return MeshFormat::PlyAscii;
}

}  // namespace

namespace mesh_io_detail {

void triangulate_polygon(const std::vector<Vec3d>& verts, const int* face, size_t n, std::array<int, 3>* out,
                         uint64_t* budget) {
  auto fan = [&](const int* f, size_t k, std::array<int, 3>* o) {
    for (size_t c = 1; c + 1 < k; ++c) *o++ = {f[0], f[c], f[c + 1]};
  };
  if (n <= 3 || n > 4096) return fan(face, n, out);  // triangles; huge polygons: ear clipping is O(n³)
  // Newell normal; the polygon is projected along its dominant axis, counter-clockwise in 2D.
  Vec3d nrm{0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    const Vec3d& a = verts[size_t(face[i])];
    const Vec3d& b = verts[size_t(face[(i + 1) % n])];
    nrm.x += (a.y - b.y) * (a.z + b.z);
    nrm.y += (a.z - b.z) * (a.x + b.x);
    nrm.z += (a.x - b.x) * (a.y + b.y);
  }
  const double ax = std::abs(nrm.x), ay = std::abs(nrm.y), az = std::abs(nrm.z);
  const int drop = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
  if (!(std::abs(nrm[drop]) > 0)) return fan(face, n, out);  // no area: nothing to get right
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  const double flip = nrm[drop] > 0 ? 1.0 : -1.0;
  std::vector<Vec2d> p(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3d& q = verts[size_t(face[i])];
    p[i] = {q[u], flip * q[v]};
  }
  auto turn = [&](size_t a, size_t b, size_t c) {
    return (p[b].x - p[a].x) * (p[c].y - p[b].y) - (p[b].y - p[a].y) * (p[c].x - p[b].x);
  };
  bool convex = true;
  for (size_t i = 0; i < n && convex; ++i) convex = turn((i + n - 1) % n, i, (i + 1) % n) >= 0;
  if (convex) return fan(face, n, out);
  // Ear clipping over the remaining corners `left` (positions into face / p).
  std::vector<size_t> left(n);
  for (size_t i = 0; i < n; ++i) left[i] = i;
  auto inside_or_on = [&](size_t m, size_t a, size_t b, size_t c) {
    return turn(a, b, m) >= 0 && turn(b, c, m) >= 0 && turn(c, a, m) >= 0;
  };
  size_t start = 0;
  while (left.size() > 3) {
    const size_t k = left.size();
    bool clipped = false;
    for (size_t t = 0; t < k && !clipped; ++t) {
      const size_t at = (start + t) % k;
      const size_t a = left[(at + k - 1) % k], b = left[at], c = left[(at + 1) % k];
      if (!(turn(a, b, c) > 0)) continue;  // reflex or flat corner: not an ear
      if (budget) {
        if (*budget < k) break;  // out of work for this file: fan the rest
        *budget -= k;
      }
      bool ear = true;
      for (size_t r = 0; r < k && ear; ++r) {
        const size_t m = left[r];
        if (m == a || m == b || m == c) continue;
        const bool same_point = (p[m].x == p[a].x && p[m].y == p[a].y) || (p[m].x == p[b].x && p[m].y == p[b].y) ||
                                (p[m].x == p[c].x && p[m].y == p[c].y);
        if (!same_point && inside_or_on(m, a, b, c)) ear = false;
      }
      if (!ear) continue;
      *out++ = {face[a], face[b], face[c]};
      left.erase(left.begin() + std::ptrdiff_t(at));
      start = at;
      clipped = true;
    }
    if (!clipped) break;  // self-intersecting or degenerate: fan what is left
  }
  std::vector<int> rest(left.size());
  for (size_t i = 0; i < left.size(); ++i) rest[i] = face[left[i]];
  fan(rest.data(), rest.size(), out);
}

}  // namespace mesh_io_detail

namespace {
/// A UTF-8 byte order mark, as some Windows exporters put at the start of text files.
bool has_bom(const std::string& b) { return b.size() >= 3 && b.compare(0, 3, "\xEF\xBB\xBF") == 0; }
bool binary_stl_size(const std::string& b) {
  return b.size() >= 84 && 84 + 50 * uint64_t(load_u32le(b.data() + 80)) == b.size();
}
}  // namespace

MeshFormat detect_mesh_format(const std::string& b, const std::string& path) {
  if (has_bom(b) && !binary_stl_size(b)) return detect_mesh_format(b.substr(3), path);
  const std::string ext = lower_extension(path);
  if (b.empty()) {
    if (ext == ".stl") return MeshFormat::StlBinary;
    if (ext == ".obj") return MeshFormat::Obj;
    if (ext == ".ply") return MeshFormat::PlyAscii;
    return MeshFormat::Unknown;
  }
  if (b.compare(0, 3, "ply") == 0 && b.size() > 3 && (b[3] == '\n' || b[3] == '\r')) return ply_format_from_header(b);
  if (binary_stl_size(b)) return MeshFormat::StlBinary;
  const bool text = !has_nul(b, 1 << 16);
  if (text && starts_with_word(b, "solid")) return MeshFormat::StlAscii;
  if (text && looks_like_obj(b)) return MeshFormat::Obj;
  if (ext == ".stl") return text && b.size() < 84 ? MeshFormat::StlAscii : MeshFormat::StlBinary;
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".ply") return MeshFormat::PlyAscii;
  return MeshFormat::Unknown;
}

Expected<TriMesh> parse_mesh(const std::string& bytes, const std::string& name, const MeshReadOptions& opts) {
  if (bytes.empty()) return format_error(name, "empty file (0 bytes), not a mesh");
  const MeshFormat format = detect_mesh_format(bytes, name);
  if (has_bom(bytes) && format != MeshFormat::StlBinary) return parse_mesh(bytes.substr(3), name, opts);
  switch (format) {
    case MeshFormat::StlAscii:
    case MeshFormat::StlBinary: return parse_stl(bytes, name, opts);
    case MeshFormat::Obj: return parse_obj(bytes, name, opts);
    case MeshFormat::PlyAscii:
    case MeshFormat::PlyBinaryLittleEndian:
    case MeshFormat::PlyBinaryBigEndian: return parse_ply(bytes, name, opts);
    default:
      return format_error(name, "not a mesh file: the content is not STL (ASCII or binary), OBJ or PLY");
  }
}

Expected<TriMesh> read_mesh(const std::string& path, const MeshReadOptions& opts) {
  Expected<std::string> bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return parse_mesh(*bytes, path, opts);
}

Expected<std::string> serialize_mesh(const TriMesh& mesh, MeshFormat format, const MeshWriteOptions& opts) {
  Status ok = check_writable(mesh, std::string("mesh (") + mesh_format_name(format) + ")");
  if (!ok) return ok.error();
  switch (format) {
    case MeshFormat::StlBinary: return serialize_stl_binary(mesh, opts.stl_header);
    case MeshFormat::StlAscii: return serialize_stl_ascii(mesh, opts.stl_header);
    case MeshFormat::Obj: return serialize_obj(mesh);
    case MeshFormat::PlyAscii: return serialize_ply(mesh, false, false, opts.ply_double);
    case MeshFormat::PlyBinaryLittleEndian: return serialize_ply(mesh, true, false, opts.ply_double);
    case MeshFormat::PlyBinaryBigEndian: return serialize_ply(mesh, true, true, opts.ply_double);
    default: return Error(ErrorKind::InvalidValue, "serialize_mesh: no format given");
  }
}

Status write_mesh(const std::string& path, const TriMesh& mesh, const MeshWriteOptions& opts) {
  MeshFormat f = opts.format;
  if (f == MeshFormat::Unknown) {
    const std::string ext = lower_extension(path);
    if (ext == ".stl") f = MeshFormat::StlBinary;
    else if (ext == ".obj") f = MeshFormat::Obj;
    else if (ext == ".ply") f = MeshFormat::PlyBinaryLittleEndian;
    else
      return Error(ErrorKind::Unsupported, path + ": unknown mesh extension '" + ext + "' (use .stl, .obj or .ply)");
  }
  Status ok = check_writable(mesh, path);
  if (!ok) return ok;
  Expected<std::string> bytes = serialize_mesh(mesh, f, opts);
  if (!bytes) return bytes.error().context(path);
  return write_file_atomic(path, *bytes);
}

}  // namespace prismcad
