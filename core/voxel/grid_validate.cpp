#include "core/voxel/grid_validate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace prismcad {

std::string format_shape(const uint64_t* dims, int count) {
  std::ostringstream s;
  s << "(";
  for (int i = 0; i < count; ++i) s << (i ? ", " : "") << dims[i];
  if (count == 1) s << ",";
  s << ")";
  return s.str();
}

Status validate_dims(const uint64_t* dims, int count, uint64_t max_voxels, const std::string& name) {
  for (int i = 0; i < count; ++i) {
    if (dims[i] == 0) {
      return Error(ErrorKind::InvalidValue, name + ": empty grid: shape " + format_shape(dims, count) +
                                                " has a zero-length axis");
    }
  }
  uint64_t total = 1;
  bool overflow = false;
  for (int i = 0; i < count; ++i) {
    if (total > std::numeric_limits<uint64_t>::max() / dims[i]) overflow = true;
    else total *= dims[i];
  }
  // Grid3 holds dims as int and the distance transforms use 32-bit voxel indices.
  const uint64_t hard_limit = uint64_t(std::numeric_limits<int32_t>::max());
  if (overflow || total > max_voxels || total > hard_limit) {
    max_voxels = std::min(max_voxels, hard_limit);
    std::ostringstream s;
    s << name << ": grid too large: shape " << format_shape(dims, count) << " has ";
    if (overflow) s << "more than 2^64";
    else s << total;
    s << " voxels, over the limit of " << max_voxels << " (raise max_voxels to allow it)";
    return Error(ErrorKind::Unsupported, s.str());
  }
  return {};
}

namespace {
std::string voxel_str(const std::array<int, 3>& d, size_t idx) {
  const size_t nyz = size_t(d[1]) * d[2];
  std::ostringstream s;
  s << "(" << idx / nyz << ", " << (idx / d[2]) % d[1] << ", " << idx % d[2] << ")";
  return s.str();
}
std::string dims_str(const std::array<int, 3>& d) {
  return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}
}  // namespace

Status validate_sdf(const Grid3f& sdf, const std::string& name, const GridValidateOptions& opts) {
  if (sdf.empty()) return Error(ErrorKind::InvalidValue, name + ": empty grid (dims " + dims_str(sdf.dims()) + ")");
  bool any_in = false, any_out = false;
  float lo = sdf[0], hi = sdf[0];
  for (size_t i = 0; i < sdf.size(); ++i) {
    const float v = sdf[i];
    if (!std::isfinite(v)) {
      return Error(ErrorKind::InvalidValue, name + ": value " + (std::isnan(v) ? "NaN" : v > 0 ? "+Inf" : "-Inf") +
                                                " at voxel " + voxel_str(sdf.dims(), i) + " (flat index " +
                                                std::to_string(i) + "); a signed distance grid needs finite values");
    }
    if (v < 0) any_in = true;
    else any_out = true;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (opts.require_inside && !any_in) {
    std::ostringstream s;
    s << name << ": the grid has nothing inside (no negative value; values range from " << lo << " to " << hi << ")";
    return Error(ErrorKind::InvalidValue, s.str());
  }
  if (opts.require_outside && !any_out) {
    std::ostringstream s;
    s << name << ": the grid is entirely inside (every value is negative, from " << lo << " to " << hi
      << "); the surface must lie within the grid";
    return Error(ErrorKind::InvalidValue, s.str());
  }
  return {};
}

Status validate_occupancy(const Grid3u8& occ, const std::string& name, const GridValidateOptions& opts) {
  if (occ.empty()) return Error(ErrorKind::InvalidValue, name + ": empty grid (dims " + dims_str(occ.dims()) + ")");
  size_t inside = 0;
  for (uint8_t v : occ.values()) inside += v != 0;
  if (opts.require_inside && inside == 0) {
    return Error(ErrorKind::InvalidValue, name + ": the grid has nothing inside (every voxel of the occupancy is 0)");
  }
  if (opts.require_outside && inside == occ.size()) {
    return Error(ErrorKind::InvalidValue, name + ": the grid is entirely inside (every voxel of the occupancy is "
                                                 "set); the surface must lie within the grid");
  }
  return {};
}

}  // namespace prismcad
