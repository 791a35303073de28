// PLY reading and writing: ASCII, binary little endian and binary big endian. Any element and
// property layout is parsed (unknown elements and properties are skipped); the mesh comes from the
// `vertex` element's x, y, z (any scalar type) and the `face` element's `vertex_indices` (or
// `vertex_index`) list, with polygons triangulated (fanned when convex, ear-clipped in their plane
// when not: see triangulate_polygon). See mesh_io.h.

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/mesh/mesh_io.h"
#include "core/mesh/mesh_io_internal.h"

namespace prismcad {
using namespace mesh_io_detail;

namespace {

enum class PlyType { None, I8, U8, I16, U16, I32, U32, F32, F64 };

PlyType ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return PlyType::I8;
  if (t == "uchar" || t == "uint8") return PlyType::U8;
  if (t == "short" || t == "int16") return PlyType::I16;
  if (t == "ushort" || t == "uint16") return PlyType::U16;
  if (t == "int" || t == "int32") return PlyType::I32;
  if (t == "uint" || t == "uint32") return PlyType::U32;
  if (t == "float" || t == "float32") return PlyType::F32;
  if (t == "double" || t == "float64") return PlyType::F64;
  return PlyType::None;
}

size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
    default: return 0;
  }
}

bool is_integer(PlyType t) { return t != PlyType::F32 && t != PlyType::F64; }

double load_scalar(const char* p, PlyType t, bool big) {
  unsigned char b[8];
  size_t n = type_size(t);
  std::memcpy(b, p, n);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  const bool swap = !big;
#else
  const bool swap = big;
#endif
  if (swap)
    for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
  switch (t) {
    case PlyType::I8: { int8_t v; std::memcpy(&v, b, 1); return v; }
    case PlyType::U8: return b[0];
    case PlyType::I16: { int16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::U16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::I32: { int32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::U32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::F32: { float v; std::memcpy(&v, b, 4); return v; }
    case PlyType::F64: { double v; std::memcpy(&v, b, 8); return v; }
    default: return 0;
  }
}

struct Property {
  std::string name;
  PlyType type = PlyType::None;       // scalar type, or list item type
  PlyType count_type = PlyType::None; // list only
  bool list() const { return count_type != PlyType::None; }
};
struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> props;
};

}  // namespace

Expected<TriMesh> parse_ply(const std::string& bytes, const std::string& name, const MeshReadOptions& opts) {
  if (bytes.compare(0, 3, "ply") != 0 || (bytes.size() > 3 && bytes[3] != '\n' && bytes[3] != '\r'))
    return format_error(name, "not a PLY file: it does not start with the 'ply' magic line");
  LineReader lines(bytes.data(), bytes.data() + bytes.size());
  std::string_view line;
  std::vector<std::string_view> tok;
  lines.next(line);  // "ply"
  enum { Unset, Ascii, BinLE, BinBE } fmt = Unset;
  std::vector<Element> elements;
  bool ended = false;
  auto hdr = [&](const std::string& msg) {
    return format_error(name, "bad PLY header, line " + std::to_string(lines.line_number()) + ": " + msg);
  };
  while (!ended && lines.next(line)) {
    split_ws(line, tok);
    if (tok.empty()) continue;
    std::string_view k = tok[0];
    if (k == "format") {
      if (tok.size() != 3) return hdr("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (tok[1] == "ascii") fmt = Ascii;
      else if (tok[1] == "binary_little_endian") fmt = BinLE;
      else if (tok[1] == "binary_big_endian") fmt = BinBE;
      else return hdr("unknown format '" + std::string(tok[1].substr(0, 40)) + "'");
    } else if (k == "comment" || k == "obj_info") {
      continue;
    } else if (k == "element") {
      int64_t n;
      if (tok.size() != 3 || !parse_int(tok[2], n) || n < 0) return hdr("expected 'element <name> <count>'");
      elements.push_back({std::string(tok[1]), uint64_t(n), {}});
    } else if (k == "property") {
      if (elements.empty()) return hdr("'property' before any 'element'");
      Property p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.count_type = ply_type(tok[2]);
        p.type = ply_type(tok[3]);
        p.name = std::string(tok[4]);
        if (p.count_type == PlyType::None || p.type == PlyType::None) return hdr("unknown list property type");
        if (!is_integer(p.count_type)) return hdr("list count type must be an integer type");
      } else if (tok.size() == 3) {
        p.type = ply_type(tok[1]);
        p.name = std::string(tok[2]);
        if (p.type == PlyType::None) return hdr("unknown property type '" + std::string(tok[1].substr(0, 40)) + "'");
      } else {
        return hdr("expected 'property <type> <name>' or 'property list <count type> <item type> <name>'");
      }
      elements.back().props.push_back(p);
    } else if (k == "end_header") {
      ended = true;
    } else {
      return hdr("unexpected '" + std::string(k.substr(0, 40)) + "'");
    }
  }
  if (!ended) return format_error(name, "bad PLY header: no 'end_header' line (truncated or not a PLY file)");
  if (fmt == Unset) return format_error(name, "bad PLY header: no 'format' line");

  // Locate the mesh properties.
  int vert_el = -1, face_el = -1, px = -1, py = -1, pz = -1, pf = -1;
  for (size_t e = 0; e < elements.size(); ++e) {
    const Element& el = elements[e];
    if (el.name == "vertex") {
      vert_el = int(e);
      for (size_t i = 0; i < el.props.size(); ++i) {
        if (el.props[i].list()) continue;
        if (el.props[i].name == "x") px = int(i);
        if (el.props[i].name == "y") py = int(i);
        if (el.props[i].name == "z") pz = int(i);
      }
    } else if (el.name == "face") {
      face_el = int(e);
      for (size_t i = 0; i < el.props.size(); ++i)
        if (el.props[i].list() && (el.props[i].name == "vertex_indices" || el.props[i].name == "vertex_index")) pf = int(i);
    }
  }
  if (vert_el < 0) return format_error(name, "bad PLY header: no 'vertex' element");
  if (px < 0 || py < 0 || pz < 0) return format_error(name, "bad PLY header: the 'vertex' element lacks x, y or z");
  if (face_el < 0 || elements[face_el].count == 0)
    return value_error(name, "PLY has no faces (a point cloud, not a mesh): no triangles");
  if (pf < 0) return format_error(name, "bad PLY header: the 'face' element has no 'vertex_indices' list");
  if (elements[vert_el].count > opts.max_vertices)
    return value_error(name, "PLY declares " + std::to_string(elements[vert_el].count) + " vertices, over the limit");
  if (elements[face_el].count > opts.max_triangles)
    return value_error(name, "PLY declares " + std::to_string(elements[face_el].count) + " faces, over the limit");

  // Reject counts the remaining bytes cannot hold, before allocating.
  const char* p = lines.position();
  const char* end = bytes.data() + bytes.size();
  {
    const uint64_t remaining = uint64_t(end - p);
    long double need = 0;
    for (const Element& el : elements) {
      uint64_t rec = 0;
      for (const Property& pr : el.props)
        rec += fmt == Ascii ? 2 : (pr.list() ? type_size(pr.count_type) : type_size(pr.type));
      need += static_cast<long double>(el.count) * rec;
    }
    if (fmt == Ascii) need -= 1;  // the last token needs no separator
    if (need > static_cast<long double>(remaining))
      return format_error(name, "truncated PLY: the header's element counts need at least " +
                                    std::to_string(uint64_t(need)) + " bytes of data, the file has " +
                                    std::to_string(remaining));
  }

  TriMesh m;
  m.vertices.resize(size_t(elements[vert_el].count));
  m.triangles.reserve(size_t(elements[face_el].count));
  std::vector<double> list_vals;
  std::vector<int> polygon;
  PendingPolygons polygons;  // faces with more than three corners
  const bool big = fmt == BinBE;

  // ASCII token cursor over the data region.
  auto next_token = [&](std::string_view& t) -> bool {
    while (p < end && is_space(*p)) ++p;
    if (p >= end) return false;
    const char* s = p;
    while (p < end && !is_space(*p)) ++p;
    t = std::string_view(s, size_t(p - s));
    return true;
  };
  auto read_value = [&](PlyType t, double& v) -> bool {
    if (fmt == Ascii) {
      std::string_view s;
      if (!next_token(s)) return false;
      if (is_integer(t)) {
        int64_t i;
        if (!parse_int(s, i)) return false;
        v = double(i);
        return true;
      }
      return parse_double(s, v);
    }
    size_t n = type_size(t);
    if (size_t(end - p) < n) return false;
    v = load_scalar(p, t, big);
    p += n;
    return true;
  };

  for (size_t e = 0; e < elements.size(); ++e) {
    const Element& el = elements[e];
    for (uint64_t r = 0; r < el.count; ++r) {
      auto bad = [&]() {
        return format_error(name, std::string(p >= end ? "truncated PLY data" : "bad PLY data") + " in element '" +
                                      el.name + "' record " + std::to_string(r) + " of " + std::to_string(el.count));
      };
      Vec3d v;
      for (size_t i = 0; i < el.props.size(); ++i) {
        const Property& pr = el.props[i];
        if (!pr.list()) {
          double val;
          if (!read_value(pr.type, val)) return bad();
          if (int(e) == vert_el) {
            if (int(i) == px) v.x = val;
            else if (int(i) == py) v.y = val;
            else if (int(i) == pz) v.z = val;
          }
          continue;
        }
        double cnt_d;
        if (!read_value(pr.count_type, cnt_d) || cnt_d < 0) return bad();
        const uint64_t cnt = uint64_t(cnt_d);
        if (cnt > uint64_t(end - p)) return bad();  // each item needs at least one byte
        list_vals.resize(size_t(cnt));
        for (uint64_t c = 0; c < cnt; ++c)
          if (!read_value(pr.type, list_vals[c])) return bad();
        if (int(e) == face_el && int(i) == pf) {
          if (cnt < 3)
            return format_error(name, "face " + std::to_string(r) + " has " + std::to_string(cnt) + " vertices, needs at least 3");
          const double nv = double(m.vertices.size());
          for (uint64_t c = 0; c < cnt; ++c) {
            const double v = list_vals[c];
            if (!(v >= 0 && v < nv) || v != std::floor(v))
              return format_error(name, "face " + std::to_string(r) + ": bad vertex index " +
                                            (std::isfinite(v) && std::abs(v) < 1e18 ? std::to_string(int64_t(v)) : std::string("(not a number)")) +
                                            ", the file has " + std::to_string(m.vertices.size()) + " vertices");
          }
          const size_t first = m.triangles.size();
          for (uint64_t c = 1; c + 1 < cnt; ++c)
            m.triangles.push_back({int(list_vals[0]), int(list_vals[c]), int(list_vals[c + 1])});
          if (cnt > 3) {  // triangulated properly at the end (the vertex element may come later)
            polygon.resize(size_t(cnt));
            for (uint64_t c = 0; c < cnt; ++c) polygon[size_t(c)] = int(list_vals[c]);
            polygons.add(first, polygon.data(), polygon.size());
          }
        }
      }
      if (int(e) == vert_el) {
        if (!finite(v)) return value_error(name, "vertex " + std::to_string(r) + " has a NaN or infinite coordinate");
        m.vertices[size_t(r)] = v;
      }
    }
  }
  if (m.triangles.empty()) return value_error(name, "PLY has no triangles");
  polygons.apply(m);
  return m;
}

namespace mesh_io_detail {

std::string serialize_ply(const TriMesh& m, bool binary, bool big_endian, bool use_double) {
  std::string s = "ply\nformat ";
  s += !binary ? "ascii" : big_endian ? "binary_big_endian" : "binary_little_endian";
  s += " 1.0\ncomment prismcad mesh\nelement vertex " + std::to_string(m.vertices.size()) + "\n";
  const char* ct = use_double ? "double" : "float";
  for (const char* a : {"x", "y", "z"}) s += std::string("property ") + ct + " " + a + "\n";
  s += "element face " + std::to_string(m.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  if (!binary) {
    for (const Vec3d& v : m.vertices) {
      for (int c = 0; c < 3; ++c) {
        if (use_double) append_number(s, v[c]); else append_number(s, float(v[c]));
        s += c < 2 ? ' ' : '\n';
      }
    }
    for (const auto& t : m.triangles) {
      s += "3 ";
      append_int(s, t[0]); s += ' '; append_int(s, t[1]); s += ' '; append_int(s, t[2]); s += '\n';
    }
    return s;
  }
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  const bool swap = !big_endian;
#else
  const bool swap = big_endian;
#endif
  auto put = [&](const void* src, size_t n) {
    char b[8];
    std::memcpy(b, src, n);
    if (swap)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    s.append(b, n);
  };
  s.reserve(s.size() + m.vertices.size() * (use_double ? 24 : 12) + m.triangles.size() * 13);
  for (const Vec3d& v : m.vertices)
    for (int c = 0; c < 3; ++c) {
      if (use_double) { double d = v[c]; put(&d, 8); }
      else { float f = float(v[c]); put(&f, 4); }
    }
  for (const auto& t : m.triangles) {
    s.push_back(char(3));
    for (int c = 0; c < 3; ++c) { int32_t i = t[c]; put(&i, 4); }
  }
  return s;
}

}  // namespace mesh_io_detail
}  // namespace prismcad
