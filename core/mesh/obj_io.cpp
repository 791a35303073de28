// Wavefront OBJ reading and writing. Reads `v` and `f` records; polygons are triangulated (fanned
// when convex, ear-clipped in their plane when not: see triangulate_polygon);
// negative (relative) indices are resolved; `vt`, `vn`, groups, objects, materials, smoothing groups,
// lines and points are ignored. See mesh_io.h.

#include <string>
#include <vector>

#include "core/mesh/mesh_io.h"
#include "core/mesh/mesh_io_internal.h"

namespace prismcad {
using namespace mesh_io_detail;

Expected<TriMesh> parse_obj(const std::string& bytes, const std::string& name, const MeshReadOptions& opts) {
  if (bytes.find('\0') != std::string::npos)
    return format_error(name, "not an OBJ file: binary content (NUL bytes) in a text format");
  LineReader lines(bytes.data(), bytes.data() + bytes.size());
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<int64_t> face;
  std::vector<int> polygon;
  PendingPolygons polygons;  // faces with more than three corners
  TriMesh m;
  // Positive indices may refer to vertices defined later in the file; they are checked at the end.
  int64_t max_index = 0;
  size_t max_index_line = 0;
  auto at = [&](const std::string& msg) {
    return format_error(name, "line " + std::to_string(lines.line_number()) + ": " + msg);
  };
  while (lines.next(line)) {
    // Line continuation with a trailing backslash is rare; not supported (reported as a bad record).
    size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    split_ws(line, tok);
    if (tok.empty()) continue;
    std::string_view k = tok[0];
    if (k == "v") {
      if (tok.size() < 4) return at("'v' needs three coordinates");
      Vec3d v;
      for (int c = 0; c < 3; ++c)
        if (!parse_double(tok[1 + c], v[c])) return at("bad coordinate '" + std::string(tok[1 + c].substr(0, 40)) + "'");
      if (!finite(v)) return value_error(name, "line " + std::to_string(lines.line_number()) + ": NaN or infinite coordinate");
      if (m.vertices.size() >= opts.max_vertices)
        return value_error(name, "more than " + std::to_string(opts.max_vertices) + " vertices");
      m.vertices.push_back(v);
    } else if (k == "f" || k == "fo") {
      if (tok.size() < 4) return at("face with " + std::to_string(tok.size() - 1) + " vertices, needs at least 3");
      face.clear();
      for (size_t i = 1; i < tok.size(); ++i) {
        std::string_view t = tok[i];
        size_t slash = t.find('/');
        std::string_view vi = t.substr(0, slash);
        int64_t idx;
        if (!parse_int(vi, idx)) return at("bad face index '" + std::string(t.substr(0, 40)) + "'");
        if (idx == 0) return at("bad face index 0 (OBJ indices start at 1)");
        if (idx < 0) {
          int64_t resolved = int64_t(m.vertices.size()) + idx;  // -1 is the last vertex so far
          if (resolved < 0)
            return at("bad face index " + std::to_string(idx) + ": only " + std::to_string(m.vertices.size()) +
                      " vertices defined so far");
          face.push_back(resolved);
        } else {
          if (idx > int64_t(opts.max_vertices)) return at("bad face index " + std::to_string(idx) + " (absurdly large)");
          if (idx > max_index) { max_index = idx; max_index_line = lines.line_number(); }
          face.push_back(idx - 1);
        }
      }
      const size_t first = m.triangles.size();
      for (size_t c = 1; c + 1 < face.size(); ++c) {
        if (m.triangles.size() >= opts.max_triangles)
          return value_error(name, "more than " + std::to_string(opts.max_triangles) + " triangles");
        m.triangles.push_back({int(face[0]), int(face[c]), int(face[c + 1])});
      }
      if (face.size() > 3) {
        // Fanned for now; triangulated properly once every vertex is known (a face may use vertices
        // defined after it).
        polygon.assign(face.begin(), face.end());
        polygons.add(first, polygon.data(), polygon.size());
      }
    } else if (k == "vt" || k == "vn" || k == "vp" || k == "g" || k == "o" || k == "s" || k == "usemtl" ||
               k == "mtllib" || k == "l" || k == "p" || k == "cstype" || k == "deg" || k == "curv" ||
               k == "surf" || k == "parm" || k == "end" || k == "mg" || k == "lod" || k == "maplib" ||
               k == "usemap" || k == "bevel" || k == "c_interp" || k == "d_interp" || k == "shadow_obj" ||
               k == "trace_obj") {
      continue;
    } else {
      return at("not an OBJ record: '" + std::string(k.substr(0, 40)) + "'");
    }
  }
  if (max_index > int64_t(m.vertices.size()))
    return format_error(name, "line " + std::to_string(max_index_line) + ": bad face index " +
                                  std::to_string(max_index) + ", the file has only " +
                                  std::to_string(m.vertices.size()) + " vertices");
  if (m.triangles.empty())
    return value_error(name, m.vertices.empty() ? "OBJ file has no vertices and no faces" : "OBJ file has no faces (no triangles)");
  polygons.apply(m);
  return m;
}

namespace mesh_io_detail {

std::string serialize_obj(const TriMesh& m) {
  std::string s;
  s.reserve(m.vertices.size() * 40 + m.triangles.size() * 24);
  s += "# prismcad mesh: " + std::to_string(m.vertices.size()) + " vertices, " +
       std::to_string(m.triangles.size()) + " triangles\n";
  for (const Vec3d& v : m.vertices) {
    s += "v ";
    append_number(s, v.x); s += ' '; append_number(s, v.y); s += ' '; append_number(s, v.z); s += '\n';
  }
  for (const auto& t : m.triangles) {
    s += "f ";
    append_int(s, t[0] + 1); s += ' '; append_int(s, t[1] + 1); s += ' '; append_int(s, t[2] + 1); s += '\n';
  }
  return s;
}

}  // namespace mesh_io_detail
}  // namespace prismcad
