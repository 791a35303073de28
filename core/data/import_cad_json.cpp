// DeepCAD JSON and Fusion 360 Gallery reconstruction JSON -> CadSequence. See import_cad_json.h.

#include "core/data/import_cad_json.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "core/common/atomic_file.h"
#include "core/data/import_loops.h"

namespace prismcad {

namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

// Internal failure carrying an Error; converted at parse_cad_json's boundary, never escapes it.
struct ImportFailure : std::runtime_error {
  Error error;
  explicit ImportFailure(Error e) : std::runtime_error(e.message), error(std::move(e)) {}
};
[[noreturn]] void fail(ErrorKind k, const std::string& m) { throw ImportFailure(Error(k, m)); }

const json& member(const json& j, const char* key, const std::string& path) {
  if (!j.is_object()) fail(ErrorKind::Format, path + " is not an object");
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) fail(ErrorKind::Format, "missing key '" + path + "." + key + "'");
  return *it;
}
const json* find(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  return it == j.end() || it->is_null() ? nullptr : &*it;
}
double number(const json& j, const char* key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_number()) fail(ErrorKind::Format, "'" + path + "." + key + "' is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(ErrorKind::Format, "'" + path + "." + key + "' is not finite");
  return d;
}
std::string text(const json& j, const char* key, const std::string& path) {
  const json& v = member(j, key, path);
  if (!v.is_string()) fail(ErrorKind::Format, "'" + path + "." + key + "' is not a string");
  return v.get<std::string>();
}
Vec3d vec3(const json& j, const char* key, const std::string& path) {
  const json& v = member(j, key, path);
  const std::string p = path + "." + key;
  return {number(v, "x", p), number(v, "y", p), number(v, "z", p)};
}
Vec2d local2(const json& j, const char* key, const std::string& path) {
  const Vec3d v = vec3(j, key, path);
  return {v.x, v.y};
}

std::string feature_label(const char* what, const std::string& name, const std::string& id) {
  return std::string(what) + " '" + name + "' (" + id + ")";
}

SketchFrame read_frame(const json& sketch, const std::string& label, bool allow_tilted, int& tilted) {
  const std::string p = label + ".transform";
  const json& t = member(sketch, "transform", label);
  SketchFrame f;
  f.origin = vec3(t, "origin", p);
  const Vec3d x = vec3(t, "x_axis", p), y = vec3(t, "y_axis", p), z = vec3(t, "z_axis", p);
  if (!(norm(x) > 1e-12 && norm(y) > 1e-12 && norm(z) > 1e-12)) fail(ErrorKind::Format, p + ": an axis has zero length");
  f.x_axis = normalized(x);
  f.y_axis = normalized(y);
  f.z_axis = normalized(z);
  const double dxy = std::abs(dot(f.x_axis, f.y_axis)), dxz = std::abs(dot(f.x_axis, f.z_axis)),
               dyz = std::abs(dot(f.y_axis, f.z_axis));
  if (std::max({dxy, dxz, dyz}) > 1e-6) fail(ErrorKind::Format, p + ": the axes are not orthogonal");
  // Re-orthonormalise exactly: y = z × x keeps right-handed frames as they are; a left-handed frame
  // keeps its y and z (the face is built in (x, y), the extrusion follows z).
  f.y_axis = normalized(f.y_axis - f.x_axis * dot(f.y_axis, f.x_axis));
  if (!f.axis_aligned(1e-9)) {
    ++tilted;
    if (!allow_tilted) fail(ErrorKind::Unsupported, label + ": the sketch plane is tilted (normal not a world axis)");
  }
  return f;
}

ProfileCurve read_curve(const json& c, CadJsonFormat format, double tol, const std::string& path) {
  ProfileCurve out;
  const std::string type = text(c, "type", path);
  if (const json* id = find(c, "curve"); id && id->is_string()) out.curve_id = id->get<std::string>();
  const std::string what = path + (out.curve_id.empty() ? "" : " (curve " + out.curve_id + ")");
  if (type == "Line3D") {
    out.kind = SequenceCurveKind::Line;
    out.start = local2(c, "start_point", path);
    out.end = local2(c, "end_point", path);
    return out;
  }
  if (type == "Circle3D") {
    out.kind = SequenceCurveKind::Circle;
    out.center = local2(c, "center_point", path);
    out.radius = number(c, "radius", path);
    return out;
  }
  if (type != "Arc3D") fail(ErrorKind::Unsupported, what + ": curve type '" + type + "' is not supported (lines, arcs and circles are)");
  out.kind = SequenceCurveKind::Arc;
  out.center = local2(c, "center_point", path);
  out.radius = number(c, "radius", path);
  const double sweep = number(c, "end_angle", path) - number(c, "start_angle", path);
  const Vec2d s_file = local2(c, "start_point", path), e_file = local2(c, "end_point", path);
  if (!(out.radius > tol)) fail(ErrorKind::Format, what + ": arc radius " + std::to_string(out.radius) + " is not positive");
  if (!(std::abs(sweep) > 1e-9) || std::abs(sweep) > 2 * kPi + 1e-9)
    fail(ErrorKind::Format, what + ": arc sweep " + std::to_string(sweep) + " rad is outside (0, 2 pi]");
  auto rot = [](const Vec2d& v, double a) {
    return Vec2d{v.x * std::cos(a) - v.y * std::sin(a), v.x * std::sin(a) + v.y * std::cos(a)};
  };
  const double match_tol = std::max(tol, 1e-6 * out.radius) * 10;
  if (format == CadJsonFormat::DeepCad) {
    // Counter-clockwise in local 2D from centre + r * reference_vector (see the header).
    const Vec2d ref = normalized(local2(c, "reference_vector", path));
    if (!(norm(ref) > 0.5)) fail(ErrorKind::Format, what + ": reference_vector has zero length");
    const Vec2d s = out.center + ref * out.radius, m = out.center + rot(ref, sweep / 2) * out.radius,
                e = out.center + rot(ref, sweep) * out.radius;
    const bool same = norm(s - s_file) <= match_tol && norm(e - e_file) <= match_tol;
    const bool swapped = norm(s - e_file) <= match_tol && norm(e - s_file) <= match_tol;
    if (!same && !swapped)
      fail(ErrorKind::Format, what + ": the arc from reference_vector through end_angle does not meet its start_point and end_point");
    out.start = s_file;  // the file's points (exact junctions); mid fixes the direction
    out.end = e_file;
    if (swapped) std::swap(out.start, out.end);
    out.mid = m;
    return out;
  }
  // Fusion: from start_point, counter-clockwise by the sweep (or clockwise when only that fits).
  const Vec2d r0 = s_file - out.center;
  const Vec2d e_ccw = out.center + rot(r0, sweep), e_cw = out.center + rot(r0, -sweep);
  const bool ccw_ok = norm(e_ccw - e_file) <= match_tol, cw_ok = norm(e_cw - e_file) <= match_tol;
  double dir = 1;
  if (!ccw_ok && cw_ok) dir = -1;
  else if (!ccw_ok) fail(ErrorKind::Format, what + ": the arc from start_point through end_angle - start_angle does not reach end_point");
  else if (cw_ok) {
    // A half circle: both directions reach the end; the Arc3D normal says which way it turns.
    if (const json* n = find(c, "normal"); n && n->is_object() && n->contains("z") && (*n)["z"].is_number())
      dir = (*n)["z"].get<double>() < 0 ? -1 : 1;
  }
  out.start = s_file;
  out.end = e_file;
  out.mid = out.center + rot(r0, dir * sweep / 2);
  return out;
}

SequenceProfile read_profile(const json& sketch, const std::string& sketch_id, const std::string& sketch_name,
                     const std::string& profile_id, const SketchFrame& frame, CadJsonFormat format, double tol) {
  const std::string label = "sketch '" + sketch_name + "' (" + sketch_id + ") profile '" + profile_id + "'";
  const json& profiles = member(sketch, "profiles", label);
  const json* pj = find(profiles, profile_id.c_str());
  if (!pj) fail(ErrorKind::Format, "sketch '" + sketch_name + "' (" + sketch_id + ") has no profile '" + profile_id + "'");
  SequenceProfile prof;
  prof.sketch_id = sketch_id;
  prof.profile_id = profile_id;
  prof.frame = frame;
  const json& loops = member(*pj, "loops", label);
  if (!loops.is_array() || loops.empty()) fail(ErrorKind::Format, label + ": the profile has no loops (empty profile)");
  for (size_t li = 0; li < loops.size(); ++li) {
    const std::string lp = label + " loop " + std::to_string(li);
    const json& pc = member(loops[li], "profile_curves", lp);
    if (!pc.is_array() || pc.empty()) fail(ErrorKind::Format, lp + ": the loop has no curves (empty profile)");
    std::vector<ProfileCurve> curves;
    for (size_t ci = 0; ci < pc.size(); ++ci) curves.push_back(read_curve(pc[ci], format, tol, lp + " curve " + std::to_string(ci)));
    auto loop = chain_loop(std::move(curves), tol, lp);
    if (!loop) throw ImportFailure(loop.error());
    prof.loops.push_back(std::move(*loop));
  }
  if (Status st = arrange_profile(prof, tol); !st) throw ImportFailure(st.error());
  return prof;
}

ExtrudeOperation read_operation(const std::string& s, const std::string& label) {
  if (s == "NewBodyFeatureOperation") return ExtrudeOperation::NewBody;
  if (s == "JoinFeatureOperation") return ExtrudeOperation::Join;
  if (s == "CutFeatureOperation") return ExtrudeOperation::Cut;
  if (s == "IntersectFeatureOperation") return ExtrudeOperation::Intersect;
  fail(ErrorKind::Unsupported, label + ": operation '" + s + "' is not supported");
}

// Reads a DistanceExtentDefinition: signed distance and taper.
void read_extent(const json& ext, const std::string& path, double& distance, double& taper, bool* full_length) {
  const std::string type = text(ext, "type", path);
  if (type != "DistanceExtentDefinition")
    fail(ErrorKind::Unsupported, path + ": extent type '" + type + "' is not supported (only DistanceExtentDefinition)");
  const json& d = member(ext, "distance", path);
  distance = number(d, "value", path + ".distance");
  if (full_length) {
    const json* f = find(d, "is_full_length");
    *full_length = f && f->is_boolean() && f->get<bool>();
  }
  taper = 0;
  if (const json* t = find(ext, "taper_angle")) taper = number(*t, "value", path + ".taper_angle");
}

struct Parser {
  const json& root;
  CadJsonFormat format;
  std::string name;
  CadImportOptions opt;
  CadSequence seq;
  double tol = 1e-6;
  int tilted = 0;
  std::map<std::string, SketchFrame> frames;

  const json& entities() const { return member(root, "entities", "(root)"); }

  // Entity ids in construction order.
  std::vector<std::string> order() const {
    std::vector<std::pair<double, std::string>> items;
    const char* key = format == CadJsonFormat::Fusion360 && find(root, "timeline") ? "timeline" : "sequence";
    const json& list = member(root, key, "(root)");
    if (!list.is_array()) fail(ErrorKind::Format, std::string("'") + key + "' is not an array");
    std::set<std::string> seen;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string p = std::string(key) + "[" + std::to_string(i) + "]";
      const std::string id = text(list[i], "entity", p);
      const json* idx = find(list[i], "index");
      if (!seen.insert(id).second) continue;  // Fusion's "sequence" repeats a sketch per curve
      items.push_back({idx && idx->is_number() ? idx->get<double>() : double(i), id});
    }
    std::stable_sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> ids;
    for (auto& it : items) ids.push_back(it.second);
    return ids;
  }

  const SketchFrame& frame_of(const std::string& sketch_id, const json& sketch, const std::string& label) {
    auto it = frames.find(sketch_id);
    if (it != frames.end()) return it->second;
    return frames.emplace(sketch_id, read_frame(sketch, label, opt.allow_tilted_planes, tilted)).first->second;
  }

  void sketch_checks(const std::string& id, const json& e) {
    const std::string sname = find(e, "name") && e["name"].is_string() ? e["name"].get<std::string>() : id;
    const std::string label = feature_label("sketch", sname, id);
    if (format == CadJsonFormat::Fusion360 && opt.require_reference_plane && !find(e, "reference_plane"))
      fail(ErrorKind::Format, label + " has no reference_plane (a Fusion 360 sketch must name the plane or face it lies on)");
    const json* prof = find(e, "profiles");
    if (!prof || !prof->is_object() || prof->empty()) seq.warnings.push_back(label + ": no profiles, skipped");
  }

  void extrude(const std::string& id, const json& e) {
    const std::string fname = find(e, "name") && e["name"].is_string() ? e["name"].get<std::string>() : id;
    const std::string label = feature_label("extrude", fname, id);
    const json& profs = member(e, "profiles", label);
    if (!profs.is_array()) fail(ErrorKind::Format, label + ": 'profiles' is not an array");
    if (profs.empty()) {
      if (!opt.skip_empty_features) fail(ErrorKind::Format, label + ": no profiles (an empty extrude)");
      seq.warnings.push_back(label + ": no profiles, skipped");
      return;
    }
    ExtrudeFeature f;
    f.id = id;
    f.name = fname;
    f.operation = read_operation(text(e, "operation", label), label);
    const std::string et = text(e, "extent_type", label);
    if (et == "OneSideFeatureExtentType") f.extent = ExtentType::OneSide;
    else if (et == "SymmetricFeatureExtentType") f.extent = ExtentType::Symmetric;
    else if (et == "TwoSidesFeatureExtentType") f.extent = ExtentType::TwoSides;
    else fail(ErrorKind::Unsupported, label + ": extent type '" + et + "' is not supported");
    bool full = false;
    read_extent(member(e, "extent_one", label), label + ".extent_one", f.distance_one, f.taper_one, &full);
    if (f.extent == ExtentType::Symmetric && format == CadJsonFormat::Fusion360 && full) f.distance_one *= 0.5;
    if (f.extent == ExtentType::TwoSides)
      read_extent(member(e, "extent_two", label), label + ".extent_two", f.distance_two, f.taper_two, nullptr);
    if (std::abs(f.taper_one) > 1e-12 || std::abs(f.taper_two) > 1e-12)
      fail(ErrorKind::Unsupported, label + ": taper angles (" + std::to_string(f.taper_one) + ", " + std::to_string(f.taper_two) +
                                       " rad) are not supported");
    if (const json* s = find(e, "start_extent")) {
      const std::string st = text(*s, "type", label + ".start_extent");
      if (st == "OffsetStartDefinition") f.start_offset = number(member(*s, "offset", label + ".start_extent"), "value", label + ".start_extent.offset");
      else if (st != "ProfilePlaneStartDefinition")
        fail(ErrorKind::Unsupported, label + ": start extent '" + st + "' is not supported");
    }
    const auto span = extrude_span(f);
    if (!(span.second - span.first > opt.min_extrude_length_mm / seq.mm_per_unit))
      fail(ErrorKind::InvalidValue, label + " has zero length (" + extent_name(f.extent) + " extent, distances " +
                                        std::to_string(f.distance_one) + ", " + std::to_string(f.distance_two) + ")");
    std::set<std::pair<std::string, std::string>> seen;
    for (size_t i = 0; i < profs.size(); ++i) {
      const std::string p = label + ".profiles[" + std::to_string(i) + "]";
      const std::string sk = text(profs[i], "sketch", p), pr = text(profs[i], "profile", p);
      if (!seen.insert({sk, pr}).second) {
        seq.warnings.push_back(label + ": profile '" + pr + "' listed twice, used once");
        continue;
      }
      const json* sketch = find(entities(), sk.c_str());
      if (!sketch) fail(ErrorKind::Format, p + ": no sketch entity '" + sk + "'");
      if (text(*sketch, "type", "entities." + sk) != "Sketch") fail(ErrorKind::Format, p + ": entity '" + sk + "' is not a Sketch");
      const std::string sname = find(*sketch, "name") && (*sketch)["name"].is_string() ? (*sketch)["name"].get<std::string>() : sk;
      const SketchFrame& fr = frame_of(sk, *sketch, feature_label("sketch", sname, sk));
      f.profiles.push_back(read_profile(*sketch, sk, sname, pr, fr, format, tol));
    }
    seq.extrudes.push_back(std::move(f));
  }

  void reference() {
    const json* props = find(root, "properties");
    if (!props) return;
    if (const json* bb = find(*props, "bounding_box")) {
      if (find(*bb, "min_point") && find(*bb, "max_point")) {
        Box3d b;
        b.add(vec3(*bb, "min_point", "properties.bounding_box"));
        b.add(vec3(*bb, "max_point", "properties.bounding_box"));
        seq.reference.bounding_box = b;
      }
    }
    auto opt_num = [&](const char* k) -> std::optional<double> {
      const json* v = find(*props, k);
      if (v && v->is_number()) return v->get<double>();
      return std::nullopt;
    };
    seq.reference.volume = opt_num("volume");
    seq.reference.area = opt_num("area");
    if (auto v = opt_num("face_count")) seq.reference.face_count = int(*v);
    if (auto v = opt_num("body_count")) seq.reference.body_count = int(*v);
  }

  void run() {
    seq.format = format;
    seq.source = name;
    seq.length_unit = format == CadJsonFormat::DeepCad ? "m" : "cm";
    seq.mm_per_unit = format == CadJsonFormat::DeepCad ? 1000.0 : 10.0;
    tol = opt.endpoint_tolerance_mm / seq.mm_per_unit;
    if (!root.is_object()) fail(ErrorKind::Format, "the top level is not a JSON object");
    const json& ents = entities();
    if (!ents.is_object()) fail(ErrorKind::Format, "'entities' is not an object");
    for (const std::string& id : order()) {
      const json* e = find(ents, id.c_str());
      if (!e) fail(ErrorKind::Format, "the sequence names entity '" + id + "', which 'entities' does not have");
      const std::string type = text(*e, "type", "entities." + id);
      if (type == "Sketch") sketch_checks(id, *e);
      else if (type == "ExtrudeFeature") extrude(id, *e);
      else fail(ErrorKind::Unsupported, "entity '" + id + "': feature type '" + type + "' is not supported (sketches and extrudes are)");
    }
    if (seq.extrudes.empty()) fail(ErrorKind::InvalidValue, "no extrude feature with a profile: nothing to build");
    if (tilted > 0) seq.warnings.push_back(std::to_string(tilted) + " sketch plane(s) tilted from the world axes");
    reference();
  }
};

}  // namespace

Expected<CadSequence> parse_cad_json(const std::string& text_in, CadJsonFormat format, const std::string& name,
                                     const CadImportOptions& options) {
  try {
    const json root = json::parse(text_in);
    Parser p{root, format, name, options, {}, 1e-6, 0, {}};
    p.run();
    return std::move(p.seq);
  } catch (const ImportFailure& f) {
    return f.error.context(name);
  } catch (const json::parse_error& e) {
    return Error(ErrorKind::Format, name + ": not valid JSON: " + e.what());
  } catch (const std::exception& e) {
    return Error(ErrorKind::Format, name + ": " + e.what());
  }
}

Expected<CadSequence> read_cad_json(const std::string& path, CadJsonFormat format, const CadImportOptions& options) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  return parse_cad_json(*bytes, format, path, options);
}

Expected<CadJsonFormat> cad_json_format_from_name(const std::string& n) {
  if (n == "deepcad") return CadJsonFormat::DeepCad;
  if (n == "fusion" || n == "fusion360") return CadJsonFormat::Fusion360;
  return Error(ErrorKind::InvalidValue, "unknown dataset format '" + n + "' (use deepcad or fusion)");
}

const char* cad_json_format_name(CadJsonFormat f) { return f == CadJsonFormat::DeepCad ? "deepcad" : "fusion"; }

}  // namespace prismcad
