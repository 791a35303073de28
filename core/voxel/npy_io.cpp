#include "core/voxel/npy_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/voxel/distance_transform.h"

namespace prismcad {
namespace {

namespace fs = std::filesystem;
const char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicLen = 6;
constexpr uint64_t kMaxHeaderLen = uint64_t(1) << 20;  // real headers are ~128 bytes

bool host_little_endian() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// ---- a tiny reader for the Python dict literal of the header --------------------------------------

struct Literal {
  enum Type { Str, Bool, Tuple, Other } type = Other;
  std::string str;
  bool boolean = false;
  std::vector<uint64_t> ints;
};

class DictParser {
 public:
  explicit DictParser(const std::string& s) : s_(s) {}

  /// Parses "{key: value, ...}"; returns false with a reason on malformed text.
  bool parse(std::vector<std::pair<std::string, Literal>>& out, std::string& why) {
    skip();
    if (!eat('{')) return fail(why, "the header is not a Python dict (no '{')");
    while (true) {
      skip();
      if (eat('}')) return true;
      std::string key;
      if (!string_lit(key)) return fail(why, "expected a quoted key in the header dict");
      skip();
      if (!eat(':')) return fail(why, "expected ':' after key '" + key + "'");
      skip();
      Literal v;
      if (!value(v, why)) return false;
      out.emplace_back(key, v);
      skip();
      if (eat(',')) continue;
      if (eat('}')) return true;
      return fail(why, "expected ',' or '}' after the value of '" + key + "'");
    }
  }

 private:
  bool fail(std::string& why, const std::string& w) { why = w; return false; }
  void skip() { while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_; }
  bool eat(char c) {
    if (p_ < s_.size() && s_[p_] == c) { ++p_; return true; }
    return false;
  }
  bool word(const char* w) {
    const size_t n = std::strlen(w);
    if (s_.compare(p_, n, w) == 0) { p_ += n; return true; }
    return false;
  }
  bool string_lit(std::string& out) {
    if (p_ >= s_.size() || (s_[p_] != '\'' && s_[p_] != '"')) return false;
    const char q = s_[p_++];
    while (p_ < s_.size() && s_[p_] != q) {
      if (s_[p_] == '\\') return false;  // escapes never occur in a dtype or key
      out += s_[p_++];
    }
    return eat(q);
  }
  bool value(Literal& v, std::string& why) {
    if (p_ < s_.size() && (s_[p_] == '\'' || s_[p_] == '"')) {
      v.type = Literal::Str;
      if (!string_lit(v.str)) return fail(why, "unterminated string in the header");
      return true;
    }
    if (word("True")) { v.type = Literal::Bool; v.boolean = true; return true; }
    if (word("False")) { v.type = Literal::Bool; v.boolean = false; return true; }
    if (eat('(')) {
      v.type = Literal::Tuple;
      while (true) {
        skip();
        if (eat(')')) return true;
        if (p_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[p_])))
          return fail(why, "the shape must be a tuple of non-negative integers");
        uint64_t x = 0;
        while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) {
          if (x > (std::numeric_limits<uint64_t>::max() - 9) / 10) return fail(why, "a shape entry is too large");
          x = x * 10 + uint64_t(s_[p_++] - '0');
        }
        eat('L');  // Python 2 long suffix
        v.ints.push_back(x);
        if (v.ints.size() > 32) return fail(why, "the shape has too many dimensions");
        skip();
        if (eat(',')) continue;
        if (eat(')')) return true;
        return fail(why, "expected ',' or ')' in the shape tuple");
      }
    }
    if (p_ < s_.size() && s_[p_] == '[') {
      why = "unsupported dtype: structured arrays (a list descr) are not voxel grids";
      return false;
    }
    return fail(why, "unexpected value in the header dict");
  }

  const std::string& s_;
  size_t p_ = 0;
};

uint32_t read_le(const std::string& b, size_t at, int n) {
  uint32_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

const char* kSupported = "supported: float32 '<f4', float64 '<f8', uint8 '|u1', bool '|b1', big-endian '>f4'/'>f8'";

// ---- raw array reading ---------------------------------------------------------------------------

struct RawArray {
  NpyHeader header;
  std::string data;
};

Expected<RawArray> read_raw(const std::string& path, size_t rank, uint64_t max_voxels) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Error(ErrorKind::Io, path + ": is a directory, not a .npy file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error(ErrorKind::Io, path + ": cannot open: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return Error(ErrorKind::Io, path + ": cannot determine the file size");
  in.seekg(0);
  std::string head(static_cast<size_t>(std::min<std::streamoff>(size, 12)), '\0');
  in.read(head.data(), std::streamsize(head.size()));
  if (head.size() >= 10 && head[6] == 1) head.resize(10);
  // The header text: read only what the length field announces, capped by the file size.
  if (head.size() >= 10 && head.compare(0, kMagicLen, kMagic, kMagicLen) == 0) {
    const size_t lenbytes = head[6] == 1 ? 2 : 4;
    if (head.size() >= 8 + lenbytes) {
      const uint64_t hlen = read_le(head, 8, int(lenbytes));
      const uint64_t want = std::min<uint64_t>(uint64_t(size), 8 + lenbytes + std::min<uint64_t>(hlen, kMaxHeaderLen));
      if (want > head.size()) {
        const size_t have = head.size();
        head.resize(size_t(want));
        in.seekg(std::streamoff(have));
        in.read(head.data() + have, std::streamsize(want - have));
      }
    }
  }
  Expected<NpyHeader> h = parse_npy_header(head, path);
  if (!h) return h.error();
  if (h->shape.size() != rank) {
    return Error(ErrorKind::Unsupported,
                 path + ": not a " + std::to_string(rank) + "D array: shape " +
                     format_shape(h->shape.data(), int(h->shape.size())) + " has " +
                     std::to_string(h->shape.size()) + " dimension(s); " +
                     (rank == 3 ? "a voxel grid needs 3 (x, y, z)" : "an image needs 2 (u, v)"));
  }
  Status dims_ok = validate_dims(h->shape.data(), int(rank), max_voxels, path);
  if (!dims_ok) return dims_ok.error();
  uint64_t count = 1;
  for (uint64_t d : h->shape) count *= d;
  const uint64_t need = count * uint64_t(h->item_size);
  const uint64_t have = uint64_t(size) - h->data_offset;
  const std::string shp = format_shape(h->shape.data(), int(rank));
  if (have < need) {
    return Error(ErrorKind::Format, path + ": truncated data: shape " + shp + " of '" + h->descr + "' needs " +
                                        std::to_string(need) + " bytes after the header, the file has " +
                                        std::to_string(have));
  }
  if (have > need) {
    return Error(ErrorKind::Format, path + ": header/size mismatch: shape " + shp + " of '" + h->descr +
                                        "' needs " + std::to_string(need) + " bytes after the header, the file has " +
                                        std::to_string(have) + " (extra data)");
  }
  RawArray r;
  r.header = *h;
  r.data.resize(size_t(need));
  in.seekg(std::streamoff(h->data_offset));
  in.read(r.data.data(), std::streamsize(need));
  if (uint64_t(in.gcount()) != need) return Error(ErrorKind::Io, path + ": read error in the data");
  return r;
}

/// Element `e` of the raw data as double.
double element(const RawArray& r, size_t e) {
  const NpyHeader& h = r.header;
  const char* p = r.data.data() + e * size_t(h.item_size);
  if (h.kind == 'u' || h.kind == 'b') return double(static_cast<unsigned char>(*p));
  unsigned char b[8];
  std::memcpy(b, p, size_t(h.item_size));
  if (h.big_endian == host_little_endian()) std::reverse(b, b + h.item_size);
  if (h.item_size == 4) {
    float f;
    std::memcpy(&f, b, 4);
    return f;
  }
  double d;
  std::memcpy(&d, b, 8);
  return d;
}

// ---- sidecar --------------------------------------------------------------------------------------

struct Sidecar {
  bool present = false;
  std::vector<double> origin;   // empty or `n` values
  std::vector<double> spacing;  // empty, 1 value, or `n` values
};

Expected<Sidecar> read_sidecar(const std::string& npy_path, size_t n, bool scalar_spacing_only) {
  Sidecar sc;
  const std::string sp = npy_sidecar_path(npy_path);
  std::error_code ec;
  if (!fs::exists(sp, ec)) return sc;
  const std::string who = sp + " (sidecar of " + npy_path + ")";
  Expected<std::string> text = read_file_bytes(sp);
  if (!text) return text.error();
  try {
    nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
    if (j.is_discarded()) return Error(ErrorKind::Format, who + ": not valid JSON");
    if (!j.is_object()) return Error(ErrorKind::Format, who + ": must be a JSON object with origin and voxel_size");
    sc.present = true;
    auto numbers = [&](const nlohmann::json& v, const char* key, bool positive, std::vector<double>& out,
                       bool allow_scalar, bool allow_list) -> Status {
      std::string want = std::string("'") + key + "' must be " +
                         (allow_scalar ? std::string(positive ? "a positive number" : "a number") : std::string()) +
                         (allow_scalar && allow_list ? " or " : "") +
                         (allow_list ? "a list of " + std::to_string(n) + (positive ? " positive" : "") + " numbers" : "");
      auto ok = [&](const nlohmann::json& x) {
        if (!x.is_number()) return false;
        const double d = x.get<double>();
        return std::isfinite(d) && (!positive || d > 0);
      };
      if (v.is_number() && allow_scalar) {
        if (!ok(v)) return Error(ErrorKind::InvalidValue, who + ": " + want);
        out = {v.get<double>()};
        return {};
      }
      if (v.is_array() && allow_list && v.size() == n) {
        for (const auto& x : v) {
          if (!ok(x)) return Error(ErrorKind::InvalidValue, who + ": " + want);
          out.push_back(x.get<double>());
        }
        return {};
      }
      return Error(ErrorKind::InvalidValue, who + ": " + want);
    };
    if (j.contains("origin")) {
      Status st = numbers(j["origin"], "origin", false, sc.origin, false, true);
      if (!st) return st.error();
    }
    if (j.contains("voxel_size")) {
      Status st = numbers(j["voxel_size"], "voxel_size", true, sc.spacing, true, !scalar_spacing_only);
      if (!st) return st.error();
    }
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, who + ": " + e.what());
  }
  return sc;
}

std::string npy_header_text(const char* descr, const std::vector<int>& shape) {
  std::ostringstream h;
  h << "{'descr': '" << descr << "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i) h << (i ? ", " : "") << shape[i];
  if (shape.size() == 1) h << ",";
  h << "), }";
  std::string s = h.str();
  const size_t total = 10 + s.size() + 1;
  s.append((64 - total % 64) % 64, ' ');
  s += '\n';
  std::string out(kMagic, kMagicLen);
  out += char(1);
  out += char(0);
  out += char(s.size() & 0xff);
  out += char((s.size() >> 8) & 0xff);
  return out + s;
}

std::string float_bytes(const float* v, size_t n) {
  std::string out(n * 4, '\0');
  std::memcpy(out.data(), v, n * 4);
  if (!host_little_endian())
    for (size_t i = 0; i < n; ++i) std::reverse(out.begin() + long(4 * i), out.begin() + long(4 * i + 4));
  return out;
}

std::string json_number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

Status write_with_sidecar(const std::string& path, const std::string& bytes, bool sidecar,
                          const std::string& sidecar_text) {
  // The sidecar is written (atomically) while the .npy is still a temporary file: if it fails, the
  // .npy is not moved into place either.
  return write_file_atomic(path, [&](std::ostream& out) -> Status {
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out) return Error(ErrorKind::Io, path + ": write failed (disk full?)");
    if (sidecar) return write_file_atomic(npy_sidecar_path(path), sidecar_text);
    return {};
  });
}

std::string sidecar3(const Vec3d& o, const Vec3d& s) {
  std::string sz = s.x == s.y && s.y == s.z ? json_number(s.x)
                                            : "[" + json_number(s.x) + ", " + json_number(s.y) + ", " + json_number(s.z) + "]";
  return "{\"origin\": [" + json_number(o.x) + ", " + json_number(o.y) + ", " + json_number(o.z) +
         "], \"voxel_size\": " + sz + "}\n";
}

}  // namespace

std::string npy_sidecar_path(const std::string& npy_path) {
  fs::path p(npy_path);
  std::string ext = p.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".npy") return p.replace_extension(".json").string();
  return npy_path + ".json";
}

Expected<NpyHeader> parse_npy_header(const std::string& b, const std::string& name) {
  if (b.size() < kMagicLen || b.compare(0, kMagicLen, kMagic, kMagicLen) != 0) {
    return Error(ErrorKind::Format, name + ": not a NumPy .npy file (wrong magic: it must start with \\x93NUMPY)");
  }
  if (b.size() < 10) return Error(ErrorKind::Format, name + ": truncated header: the file ends after " +
                                                         std::to_string(b.size()) + " bytes");
  NpyHeader h;
  h.major_version = static_cast<unsigned char>(b[6]);
  if (h.major_version < 1 || h.major_version > 3) {
    return Error(ErrorKind::Unsupported, name + ": unsupported .npy format version " +
                                             std::to_string(h.major_version) + " (1, 2 and 3 are read)");
  }
  const size_t lenbytes = h.major_version == 1 ? 2 : 4;
  if (b.size() < 8 + lenbytes) return Error(ErrorKind::Format, name + ": truncated header: no header length");
  const uint64_t hlen = read_le(b, 8, int(lenbytes));
  if (hlen > kMaxHeaderLen) {
    return Error(ErrorKind::Format, name + ": malformed .npy header: implausible header length " + std::to_string(hlen));
  }
  h.data_offset = 8 + lenbytes + hlen;
  if (b.size() < h.data_offset) {
    return Error(ErrorKind::Format, name + ": truncated header: it announces " + std::to_string(hlen) +
                                        " bytes of header text, the file ends before");
  }
  const std::string text = b.substr(8 + lenbytes, size_t(hlen));
  std::vector<std::pair<std::string, Literal>> items;
  std::string why;
  if (!DictParser(text).parse(items, why)) {
    const bool unsup = why.rfind("unsupported", 0) == 0;
    return Error(unsup ? ErrorKind::Unsupported : ErrorKind::Format, name + ": malformed .npy header: " + why);
  }
  bool has_descr = false, has_order = false, has_shape = false;
  for (const auto& [k, v] : items) {
    if (k == "descr" && v.type == Literal::Str) { h.descr = v.str; has_descr = true; }
    else if (k == "fortran_order" && v.type == Literal::Bool) { h.fortran_order = v.boolean; has_order = true; }
    else if (k == "shape" && v.type == Literal::Tuple) { h.shape = v.ints; has_shape = true; }
    else if (k == "descr" || k == "fortran_order" || k == "shape")
      return Error(ErrorKind::Format, name + ": malformed .npy header: '" + k + "' has the wrong type");
  }
  if (!has_descr || !has_order || !has_shape) {
    return Error(ErrorKind::Format, name + ": malformed .npy header: it needs 'descr', 'fortran_order' and 'shape'");
  }
  // dtype
  const std::string& d = h.descr;
  auto unsupported = [&]() {
    return Error(ErrorKind::Unsupported, name + ": unsupported dtype '" + d + "' (" + kSupported + ")");
  };
  if (d.size() != 3) return unsupported();
  const char order = d[0], kind = d[1], size = d[2];
  if (std::strchr("<>|=", order) == nullptr) return unsupported();
  if ((kind == 'u' || kind == 'b') && size == '1') {
    h.kind = kind;
    h.item_size = 1;
  } else if (kind == 'f' && (size == '4' || size == '8') && order != '|') {
    h.kind = 'f';
    h.item_size = size - '0';
    h.big_endian = order == '>' || (order == '=' && !host_little_endian());
  } else {
    return unsupported();
  }
  return h;
}

Expected<NpyGrid3> read_npy_grid3(const std::string& path, const NpyReadOptions& opts) {
  Expected<RawArray> raw = read_raw(path, 3, opts.max_voxels);
  if (!raw) return raw.error();
  const NpyHeader& h = raw->header;
  const int nx = int(h.shape[0]), ny = int(h.shape[1]), nz = int(h.shape[2]);
  Vec3d origin{0, 0, 0}, spacing{1, 1, 1};
  NpyGrid3 out;
  out.descr = h.descr;
  if (opts.read_sidecar) {
    Expected<Sidecar> sc = read_sidecar(path, 3, false);
    if (!sc) return sc.error();
    out.had_sidecar = sc->present;
    if (sc->origin.size() == 3) origin = {sc->origin[0], sc->origin[1], sc->origin[2]};
    if (sc->spacing.size() == 1) spacing = {sc->spacing[0], sc->spacing[0], sc->spacing[0]};
    if (sc->spacing.size() == 3) spacing = {sc->spacing[0], sc->spacing[1], sc->spacing[2]};
  }
  // File element index of voxel (i, j, k).
  auto file_index = [&](int i, int j, int k) -> size_t {
    return h.fortran_order ? (size_t(k) * ny + j) * nx + i : (size_t(i) * ny + j) * nz + k;
  };
  if (h.kind == 'f') {
    Grid3f g(nx, ny, nz);
    g.set_origin(origin);
    g.set_spacing(spacing);
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k) g(i, j, k) = static_cast<float>(element(*raw, file_index(i, j, k)));
    if (opts.validate) {
      Status st = validate_sdf(g, path, opts.validate_options);
      if (!st) return st.error();
    }
    out.sdf = std::move(g);
    return out;
  }
  Grid3u8 occ(nx, ny, nz);
  occ.set_origin(origin);
  occ.set_spacing(spacing);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) occ(i, j, k) = raw->data[file_index(i, j, k)] != 0 ? 1 : 0;
  raw->data.clear();
  if (opts.validate) {
    Status st = validate_occupancy(occ, path, opts.validate_options);
    if (!st) return st.error();
  }
  out.sdf = signed_distance_from_occupancy(occ);
  out.from_occupancy = true;
  return out;
}

Expected<Grid2f> read_npy_grid2(const std::string& path, const NpyReadOptions& opts) {
  Expected<RawArray> raw = read_raw(path, 2, opts.max_voxels);
  if (!raw) return raw.error();
  const NpyHeader& h = raw->header;
  const int nu = int(h.shape[0]), nv = int(h.shape[1]);
  Grid2f g(nu, nv);
  if (opts.read_sidecar) {
    Expected<Sidecar> sc = read_sidecar(path, 2, true);
    if (!sc) return sc.error();
    if (sc->origin.size() == 2) g.set_origin({sc->origin[0], sc->origin[1]});
    if (sc->spacing.size() == 1) g.set_spacing(sc->spacing[0]);
  }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const size_t e = h.fortran_order ? size_t(j) * nu + i : size_t(i) * nv + j;
      const double v = element(*raw, e);
      if (!std::isfinite(v) || std::fabs(v) > std::numeric_limits<float>::max()) {
        return Error(ErrorKind::InvalidValue, path + ": value " + (std::isnan(v) ? "NaN" : "Inf") + " at pixel (" +
                                                  std::to_string(i) + ", " + std::to_string(j) + ")");
      }
      g(i, j) = static_cast<float>(v);
    }
  return g;
}

Status write_npy(const std::string& path, const Grid3f& grid, const NpyWriteOptions& opts) {
  std::string bytes = npy_header_text("<f4", {grid.nx(), grid.ny(), grid.nz()}) + float_bytes(grid.data(), grid.size());
  return write_with_sidecar(path, bytes, opts.write_sidecar, sidecar3(grid.origin(), grid.spacing()));
}

Status write_npy(const std::string& path, const Grid3u8& grid, const NpyWriteOptions& opts) {
  std::string bytes = npy_header_text("|u1", {grid.nx(), grid.ny(), grid.nz()});
  bytes.append(reinterpret_cast<const char*>(grid.data()), grid.size());
  return write_with_sidecar(path, bytes, opts.write_sidecar, sidecar3(grid.origin(), grid.spacing()));
}

Status write_npy(const std::string& path, const Grid2f& grid, const NpyWriteOptions& opts) {
  std::string bytes = npy_header_text("<f4", {grid.nu(), grid.nv()}) + float_bytes(grid.data(), grid.size());
  const std::string sc = "{\"origin\": [" + json_number(grid.origin().x) + ", " + json_number(grid.origin().y) +
                         "], \"voxel_size\": " + json_number(grid.spacing()) + "}\n";
  return write_with_sidecar(path, bytes, opts.write_sidecar, sc);
}

}  // namespace prismcad
