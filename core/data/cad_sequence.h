#pragma once
// CadSequence: a sketch-and-extrude construction sequence in a neutral form, read from DeepCAD JSON or
// Fusion 360 Gallery reconstruction JSON (core/data/import_cad_json.h) and built into an OpenCASCADE
// solid by core/cad/sequence_build.h. Plain data, no OCCT, no json: the training-only build keeps it.
//
// Frames and units:
//  - Every length is in the source file's unit (`CadSequence::length_unit`: metres for DeepCAD,
//    centimetres for Fusion 360 Gallery); `mm_per_unit` converts to millimetres (1000 or 10).
//  - A profile's curves are 2D points in its sketch's local frame; the world point of local (u, v) is
//    origin + u * x_axis + v * y_axis. z_axis is the sketch normal and the extrusion direction. The
//    frame is orthonormal and right-handed (the importer checks and re-orthonormalises; any plane
//    orientation is allowed, tilted ones included).
//  - Arcs are stored by three points (start, a point in the middle of the arc, end) plus centre and
//    radius, so no direction convention survives the importer: the curve is the one through the three
//    points.
//  - Loops: loops[0] of a profile is the outer boundary, the rest are holes. Within a loop curves run
//    head to tail (curve i's end is curve i+1's start, the last one's end the first one's start), the
//    outer loop counter-clockwise and holes clockwise in local (u, v). A circle is a loop by itself.
//  - An extrusion spans the signed offsets [lo, hi] (lo < hi) along the sketch normal from the sketch
//    plane (extrude_span()).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/vec.h"

namespace prismcad {

/// A sketch plane: origin and orthonormal axes in world coordinates (source units).
struct SketchFrame {
  Vec3d origin{0, 0, 0};
  Vec3d x_axis{1, 0, 0};
  Vec3d y_axis{0, 1, 0};
  Vec3d z_axis{0, 0, 1};  ///< the normal; z = x × y
  Vec3d to_world(const Vec2d& p) const { return origin + x_axis * p.x + y_axis * p.y; }
  /// True when the normal is parallel to a world axis (within `tol` on the cosine).
  bool axis_aligned(double tol = 1e-9) const {
    const double m = std::max({std::abs(z_axis.x), std::abs(z_axis.y), std::abs(z_axis.z)});
    return m > 1.0 - tol;
  }
};

/// Values are stable (they may be written to files): never reuse one.
enum class SequenceCurveKind : int { Line = 0, Arc = 1, Circle = 2 };

/// One boundary curve in sketch-local 2D coordinates (source units).
struct ProfileCurve {
  SequenceCurveKind kind = SequenceCurveKind::Line;
  Vec2d start, end;    ///< Line, Arc: end points in loop order (Circle: unused)
  Vec2d mid;           ///< Arc: the point half way along the arc
  Vec2d center;        ///< Arc, Circle
  double radius = 0;   ///< Arc, Circle
  bool clockwise = false;  ///< Circle: traversed clockwise (a hole); arcs carry their direction in mid
  std::string curve_id;  ///< the source's curve id, for messages
};

struct SequenceLoop {
  std::vector<ProfileCurve> curves;  ///< head to tail (see above)
  double signed_area = 0;            ///< local 2D, positive = counter-clockwise (outer), negative = hole
};

/// One region of a sketch: the outer loop and its holes, with the sketch's frame.
struct SequenceProfile {
  std::string sketch_id, profile_id;  ///< source ids, for messages
  SketchFrame frame;
  std::vector<SequenceLoop> loops;     ///< loops[0] outer, the rest holes
};

/// Values are stable: never reuse one.
enum class ExtrudeOperation : int { NewBody = 0, Join = 1, Cut = 2, Intersect = 3 };
enum class ExtentType : int { OneSide = 0, Symmetric = 1, TwoSides = 2 };

inline const char* operation_name(ExtrudeOperation op) {
  switch (op) {
    case ExtrudeOperation::NewBody: return "new body";
    case ExtrudeOperation::Join: return "join";
    case ExtrudeOperation::Cut: return "cut";
    case ExtrudeOperation::Intersect: return "intersect";
  }
  return "?";
}
inline const char* extent_name(ExtentType e) {
  switch (e) {
    case ExtentType::OneSide: return "one side";
    case ExtentType::Symmetric: return "symmetric";
    case ExtentType::TwoSides: return "two sides";
  }
  return "?";
}

/// One extrude feature, its distances already interpreted (source units):
///  - OneSide: from the start plane to distance_one along the normal (signed: negative goes against it);
///  - Symmetric: total length 2 * |distance_one|, centred on the start plane (the importer converts
///    Fusion's is_full_length to this half length);
///  - TwoSides: from -distance_two to +distance_one (each signed the same way as OneSide's).
/// start_offset shifts the start plane along the normal (Fusion's OffsetStartDefinition; else 0).
struct ExtrudeFeature {
  std::string id, name;              ///< source entity id and display name
  std::vector<SequenceProfile> profiles;     ///< regions extruded together (at least one)
  ExtrudeOperation operation = ExtrudeOperation::NewBody;
  ExtentType extent = ExtentType::OneSide;
  double distance_one = 0, distance_two = 0;
  double start_offset = 0;
  double taper_one = 0, taper_two = 0;  ///< radians; the importer rejects non-zero tapers
};

/// The signed span [lo, hi] along the sketch normal that `f` occupies, relative to the sketch plane.
inline std::pair<double, double> extrude_span(const ExtrudeFeature& f) {
  double a = 0, b = 0;
  switch (f.extent) {
    case ExtentType::OneSide: a = 0; b = f.distance_one; break;
    case ExtentType::Symmetric: a = -std::abs(f.distance_one); b = std::abs(f.distance_one); break;
    case ExtentType::TwoSides: a = -f.distance_two; b = f.distance_one; break;
  }
  if (a > b) std::swap(a, b);
  return {a + f.start_offset, b + f.start_offset};
}

/// Reference values stored in the source file, in source units, for checking a rebuilt solid.
struct SequenceReference {
  std::optional<Box3d> bounding_box;  ///< DeepCAD and Fusion (DeepCAD's is not always consistent)
  std::optional<double> volume;       ///< Fusion only (units³)
  std::optional<double> area;         ///< Fusion only (units²)
  std::optional<int> face_count;      ///< Fusion only
  std::optional<int> body_count;      ///< Fusion only
};

/// Values are stable: never reuse one.
enum class CadJsonFormat : int { DeepCad = 0, Fusion360 = 1 };

struct CadSequence {
  CadJsonFormat format = CadJsonFormat::DeepCad;
  std::string source;                 ///< file name or label used in messages
  std::string length_unit = "m";      ///< "m" (DeepCAD) or "cm" (Fusion)
  double mm_per_unit = 1000.0;        ///< millimetres per source unit
  std::vector<ExtrudeFeature> extrudes;  ///< in construction order
  SequenceReference reference;
  std::vector<std::string> warnings;  ///< features skipped and why, repaired frames, ...
  /// True when every sketch normal is parallel to a world axis.
  bool axis_aligned() const {
    for (const auto& e : extrudes)
      for (const auto& p : e.profiles)
        if (!p.frame.axis_aligned(1e-6)) return false;
    return true;
  }
};

}  // namespace prismcad
