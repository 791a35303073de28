#include "core/voxel/binvox_io.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "core/common/atomic_file.h"
#include "core/voxel/distance_transform.h"

namespace prismcad {
namespace {

constexpr size_t kMaxHeaderBytes = 4096;

std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream s(line);
  std::string w;
  while (s >> w) out.push_back(w);
  return out;
}

bool parse_uint(const std::string& s, uint64_t& out) {
  if (s.empty() || s.size() > 12) return false;
  out = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + uint64_t(c - '0');
  }
  return true;
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty() || s.size() > 64) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno == 0 && std::isfinite(out);
}

}  // namespace

Expected<Grid3u8> read_binvox_occupancy(const std::string& path, const BinvoxReadOptions& opts) {
  Expected<std::string> bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  const std::string& b = *bytes;
  if (b.compare(0, 7, "#binvox") != 0) {
    return Error(ErrorKind::Format, path + ": not a .binvox file (wrong magic: it must start with \"#binvox\")");
  }
  // Header lines up to and including "data".
  size_t pos = 0;
  bool got_dim = false, got_data = false;
  uint64_t dims[3] = {0, 0, 0};
  double translate[3] = {0, 0, 0}, scale = 1.0;
  int line_no = 0;
  bool hit_end = false;
  while (pos < b.size() && pos < kMaxHeaderBytes) {
    size_t eol = b.find('\n', pos);
    if (eol == std::string::npos) hit_end = true;
    if (eol == std::string::npos || eol > kMaxHeaderBytes) break;
    std::string line = b.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = eol + 1;
    ++line_no;
    const std::vector<std::string> w = split_ws(line);
    auto bad = [&](const std::string& what) {
      return Error(ErrorKind::Format, path + ": malformed .binvox header, line " + std::to_string(line_no) +
                                          " \"" + line.substr(0, 80) + "\": " + what);
    };
    if (line_no == 1) {
      uint64_t version = 0;
      if (w.size() != 2 || w[0] != "#binvox" || !parse_uint(w[1], version)) return bad("expected \"#binvox 1\"");
      if (version != 1) {
        return Error(ErrorKind::Unsupported, path + ": unsupported .binvox version " + w[1] + " (only 1 is read)");
      }
      continue;
    }
    if (w.empty()) continue;
    if (w[0] == "data") {
      got_data = true;
      break;
    }
    if (w[0] == "dim") {
      if (w.size() != 4 || !parse_uint(w[1], dims[0]) || !parse_uint(w[2], dims[1]) || !parse_uint(w[3], dims[2]))
        return bad("expected \"dim D0 D1 D2\" with three non-negative integers");
      got_dim = true;
    } else if (w[0] == "translate") {
      if (w.size() != 4 || !parse_double(w[1], translate[0]) || !parse_double(w[2], translate[1]) ||
          !parse_double(w[3], translate[2]))
        return bad("expected \"translate tx ty tz\" with three finite numbers");
    } else if (w[0] == "scale") {
      if (w.size() != 2 || !parse_double(w[1], scale)) return bad("expected \"scale s\" with a finite number");
      if (!(scale > 0)) return bad("the scale must be positive");
    } else {
      return bad("unknown keyword \"" + w[0].substr(0, 20) + "\"");
    }
  }
  if (!got_data) {
    if (hit_end || pos >= b.size()) {
      return Error(ErrorKind::Format, path + ": truncated header: the file ends before the \"data\" line");
    }
    return Error(ErrorKind::Format, path + ": malformed .binvox header: no \"data\" line within the first " +
                                        std::to_string(kMaxHeaderBytes) + " bytes");
  }
  if (!got_dim) return Error(ErrorKind::Format, path + ": malformed .binvox header: no \"dim\" line before \"data\"");
  Status dims_ok = validate_dims(dims, 3, opts.max_voxels, path);
  if (!dims_ok) return dims_ok.error();
  const int nx = int(dims[0]), ny = int(dims[1]), nz = int(dims[2]);
  const uint64_t total = dims[0] * dims[1] * dims[2];
  // Each (value, count) pair covers at most 255 voxels: a header claiming more voxels than the data
  // can cover is refused before the grid is allocated (a 60-byte file must not allocate 512³).
  const uint64_t coverable = uint64_t(b.size() - pos) / 2 * 255;
  if (coverable < total) {
    return Error(ErrorKind::Format, path + ": truncated data: " + std::to_string(b.size() - pos) +
                                        " data bytes cover at most " + std::to_string(coverable) + " of the " +
                                        std::to_string(total) + " voxels of dim " + std::to_string(nx) + " " +
                                        std::to_string(ny) + " " + std::to_string(nz));
  }

  Grid3u8 occ(nx, ny, nz);
  const double dim = double(std::max({nx, ny, nz}));
  occ.set_origin({translate[0], translate[1], translate[2]});
  occ.set_spacing(scale / dim);
  uint64_t filled = 0;
  const size_t data_bytes = b.size() - pos;
  for (size_t p = pos; p + 1 < b.size(); p += 2) {
    const uint8_t value = static_cast<unsigned char>(b[p]) ? 1 : 0;
    const uint64_t count = static_cast<unsigned char>(b[p + 1]);
    if (filled + count > total) {
      return Error(ErrorKind::Format, path + ": header/size mismatch: the run-length data holds more than the " +
                                          std::to_string(total) + " voxels of dim " + std::to_string(nx) + " " +
                                          std::to_string(ny) + " " + std::to_string(nz));
    }
    for (uint64_t c = 0; c < count; ++c, ++filled) {
      // stored index s = x * (ny * nz) + z * ny + y
      const uint64_t x = filled / (uint64_t(ny) * nz), rem = filled % (uint64_t(ny) * nz);
      const uint64_t z = rem / ny, y = rem % ny;
      occ(int(x), int(y), int(z)) = value;
    }
    if (filled == total && p + 2 < b.size()) {
      return Error(ErrorKind::Format, path + ": header/size mismatch: " + std::to_string(b.size() - p - 2) +
                                          " bytes after the run-length data of all " + std::to_string(total) +
                                          " voxels");
    }
  }
  if (filled < total || data_bytes % 2 != 0) {
    return Error(ErrorKind::Format, path + ": truncated data: the run-length data covers " + std::to_string(filled) +
                                        " of the " + std::to_string(total) + " voxels of dim " + std::to_string(nx) +
                                        " " + std::to_string(ny) + " " + std::to_string(nz) +
                                        (data_bytes % 2 ? " (odd number of data bytes)" : ""));
  }
  if (opts.validate) {
    Status st = validate_occupancy(occ, path, opts.validate_options);
    if (!st) return st.error();
  }
  return occ;
}

Expected<Grid3f> read_binvox(const std::string& path, const BinvoxReadOptions& opts) {
  Expected<Grid3u8> occ = read_binvox_occupancy(path, opts);
  if (!occ) return occ.error();
  return signed_distance_from_occupancy(*occ);
}

Status write_binvox(const std::string& path, const Grid3u8& occ) {
  if (!occ.isotropic()) {
    return Error(ErrorKind::Unsupported, path + ": .binvox needs isotropic voxels; this grid's spacing is " +
                                             std::to_string(occ.spacing().x) + " x " + std::to_string(occ.spacing().y) +
                                             " x " + std::to_string(occ.spacing().z));
  }
  if (occ.empty()) return Error(ErrorKind::InvalidValue, path + ": cannot write an empty grid as .binvox");
  const int nx = occ.nx(), ny = occ.ny(), nz = occ.nz();
  std::ostringstream h;
  h.precision(17);
  h << "#binvox 1\ndim " << nx << " " << ny << " " << nz << "\ntranslate " << occ.origin().x << " "
    << occ.origin().y << " " << occ.origin().z << "\nscale " << occ.spacing().x * std::max({nx, ny, nz}) << "\ndata\n";
  std::string out = h.str();
  uint8_t cur = 0;
  int run = 0;
  for (int x = 0; x < nx; ++x)
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y) {
        const uint8_t v = occ(x, y, z) ? 1 : 0;
        if (run > 0 && (v != cur || run == 255)) {
          out += char(cur);
          out += char(run);
          run = 0;
        }
        cur = v;
        ++run;
      }
  if (run > 0) {
    out += char(cur);
    out += char(run);
  }
  return write_file_atomic(path, out);
}

Status write_binvox(const std::string& path, const Grid3f& sdf) {
  Grid3u8 occ = Grid3u8::like(sdf);
  for (size_t i = 0; i < sdf.size(); ++i) occ[i] = sdf[i] < 0 ? 1 : 0;
  return write_binvox(path, occ);
}

}  // namespace prismcad
