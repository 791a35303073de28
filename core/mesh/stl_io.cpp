// STL reading and writing (binary and ASCII). See mesh_io.h.

#include <algorithm>
#include <string>
#include <vector>

#include "core/mesh/mesh_io.h"
#include "core/mesh/mesh_io_internal.h"

namespace prismcad {
using namespace mesh_io_detail;

namespace {

Expected<TriMesh> parse_stl_binary(const std::string& bytes, const std::string& name, const MeshReadOptions& opts) {
  if (bytes.size() < 84)
    return format_error(name, "truncated binary STL: " + std::to_string(bytes.size()) +
                                  " bytes, shorter than the 84-byte header");
  const uint64_t count = load_u32le(bytes.data() + 80);
  const uint64_t expected = 84 + 50 * count;
  if (expected != bytes.size()) {
    std::string what = expected > bytes.size() ? "truncated binary STL" : "binary STL with trailing data";
    return format_error(name, what + ": header says " + std::to_string(count) + " triangles (" +
                                  std::to_string(expected) + " bytes) but the file has " +
                                  std::to_string(bytes.size()) + " bytes");
  }
  if (count == 0) return value_error(name, "binary STL has no triangles");
  if (count > opts.max_triangles)
    return value_error(name, "binary STL has " + std::to_string(count) + " triangles, more than the limit " +
                                 std::to_string(opts.max_triangles));
  TriMesh m;
  m.vertices.reserve(size_t(count) * 3);
  m.triangles.reserve(size_t(count));
  const char* p = bytes.data() + 84;
  for (uint64_t t = 0; t < count; ++t, p += 50) {
    for (int c = 0; c < 3; ++c) {
      const char* q = p + 12 + 12 * c;
      Vec3d v(load_f32le(q), load_f32le(q + 4), load_f32le(q + 8));
      if (!finite(v))
        return value_error(name, "triangle " + std::to_string(t) + " has a NaN or infinite coordinate");
      m.vertices.push_back(v);
    }
    int b = int(3 * t);
    m.triangles.push_back({b, b + 1, b + 2});
  }
  return m;
}

Expected<TriMesh> parse_stl_ascii(const std::string& bytes, const std::string& name, const MeshReadOptions& opts) {
  LineReader lines(bytes.data(), bytes.data() + bytes.size());
  std::string_view line;
  std::vector<std::string_view> tok;
  TriMesh m;
  bool seen_solid = false, in_loop = false;
  int loop_vertices = 0;
  std::vector<int> loop;
  uint64_t ear_budget = kEarClipBudget;
  size_t facets = 0;
  auto at = [&](const std::string& msg) { return format_error(name, "line " + std::to_string(lines.line_number()) + ": " + msg); };
  while (lines.next(line)) {
    split_ws(line, tok);
    if (tok.empty()) continue;
    std::string_view k = tok[0];
    if (k == "solid") { seen_solid = true; continue; }
    if (!seen_solid) return at("ASCII STL must begin with 'solid'");
    if (k == "facet") {
      if (in_loop) return at("'facet' inside an open loop");
      if (tok.size() >= 2 && tok[1] != "normal") return at("expected 'facet normal nx ny nz'");
      ++facets;
      if (facets > opts.max_triangles) return value_error(name, "more than " + std::to_string(opts.max_triangles) + " facets");
    } else if (k == "outer") {
      if (in_loop) return at("nested 'outer loop'");
      in_loop = true;
      loop_vertices = 0;
    } else if (k == "vertex") {
      if (!in_loop) return at("'vertex' outside 'outer loop'");
      if (tok.size() != 4) return at("'vertex' needs three coordinates");
      Vec3d v;
      for (int c = 0; c < 3; ++c)
        if (!parse_double(tok[1 + c], v[c])) return at("bad coordinate '" + std::string(tok[1 + c]) + "'");
      if (!finite(v)) return value_error(name, "line " + std::to_string(lines.line_number()) + ": NaN or infinite coordinate");
      m.vertices.push_back(v);
      ++loop_vertices;
    } else if (k == "endloop") {
      if (!in_loop) return at("'endloop' without 'outer loop'");
      if (loop_vertices < 3) return at("facet loop has " + std::to_string(loop_vertices) + " vertices, needs 3");
      // Polygonal loops (rare) are triangulated like OBJ polygons (ear-clipped when not convex).
      int b = int(m.vertices.size()) - loop_vertices;
      loop.resize(size_t(loop_vertices));
      for (int c = 0; c < loop_vertices; ++c) loop[size_t(c)] = b + c;
      const size_t first = m.triangles.size();
      m.triangles.resize(first + size_t(loop_vertices - 2));
      triangulate_polygon(m.vertices, loop.data(), loop.size(), m.triangles.data() + first, &ear_budget);
      in_loop = false;
    } else if (k == "endfacet" || k == "endsolid") {
      if (in_loop) return at("'" + std::string(k) + "' inside an open loop");
    } else {
      return at("unexpected '" + std::string(k.substr(0, 40)) + "' in ASCII STL");
    }
  }
  if (in_loop) return format_error(name, "truncated ASCII STL: file ends inside a facet loop");
  if (m.triangles.empty()) return value_error(name, "ASCII STL has no triangles");
  return m;
}

}  // namespace

Expected<TriMesh> parse_stl(const std::string& bytes, const std::string& name, const MeshReadOptions& opts) {
  MeshFormat f = detect_mesh_format(bytes, ".stl");
  Expected<TriMesh> m = f == MeshFormat::StlAscii ? parse_stl_ascii(bytes, name, opts) : parse_stl_binary(bytes, name, opts);
  if (m && opts.weld_stl) weld_vertices(*m, 0.0);
  return m;
}

namespace mesh_io_detail {

static Vec3d facet_normal(const TriMesh& m, const std::array<int, 3>& t) {
  return normalized(cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]));
}

std::string serialize_stl_binary(const TriMesh& m, const std::string& header) {
  std::string s;
  s.reserve(84 + 50 * m.triangles.size());
  std::string h = header.substr(0, 80);
  // A binary header that starts with "solid" confuses readers that trust it; avoid writing one.
  if (h.compare(0, 5, "solid") == 0) h[0] = 'S';
  h.resize(80, ' ');
  s += h;
  store_u32le(s, uint32_t(m.triangles.size()));
  for (const auto& t : m.triangles) {
    Vec3d n = facet_normal(m, t);
    store_f32le(s, float(n.x)); store_f32le(s, float(n.y)); store_f32le(s, float(n.z));
    for (int c = 0; c < 3; ++c) {
      const Vec3d& v = m.vertices[t[c]];
      store_f32le(s, float(v.x)); store_f32le(s, float(v.y)); store_f32le(s, float(v.z));
    }
    s.append(2, '\0');
  }
  return s;
}

std::string serialize_stl_ascii(const TriMesh& m, const std::string& solid_name) {
  std::string s;
  std::string nm = solid_name.substr(0, 80);
  std::replace_if(nm.begin(), nm.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  s += "solid " + nm + "\n";
  auto put3 = [&](const Vec3d& v) {
    append_number(s, v.x); s += ' '; append_number(s, v.y); s += ' '; append_number(s, v.z); s += '\n';
  };
  for (const auto& t : m.triangles) {
    s += "  facet normal ";
    put3(facet_normal(m, t));
    s += "    outer loop\n";
    for (int c = 0; c < 3; ++c) { s += "      vertex "; put3(m.vertices[t[c]]); }
    s += "    endloop\n  endfacet\n";
  }
  s += "endsolid " + nm + "\n";
  return s;
}

}  // namespace mesh_io_detail
}  // namespace prismcad
