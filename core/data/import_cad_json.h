#pragma once
// Importers of public sketch-and-extrude datasets: DeepCAD JSON (cad_json/NNNN/NNNNNNNN.json) and
// Fusion 360 Gallery reconstruction JSON, both read into the neutral CadSequence of
// core/data/cad_sequence.h (sketch frames, oriented profile loops, extrude features). No OCCT here:
// core/cad/sequence_build.h builds the solid. Small hand-made files of both formats, with analytic
// volumes, are in tests/data/cad_json/ (its README.md lists what each one exercises).
//
// The two formats (the DeepCAD parser writes Onshape data in the Fusion 360 Gallery layout):
//  - Top level: "entities" maps ids to Sketch and ExtrudeFeature objects; the construction order is
//    DeepCAD's "sequence" or Fusion's "timeline" ({index, entity} lists), never the key order of
//    "entities". Fusion files also have a "sequence" with one entry per sketch curve (not used here).
//    "properties" holds the finished part's bounding_box (both) and volume, area, face_count and
//    body_count (Fusion), read into CadSequence::reference for checks.
//  - Sketch: "transform" {origin, x_axis, y_axis, z_axis} in world coordinates; every curve point is
//    local (u, v, ~0), world = origin + u * x_axis + v * y_axis, z_axis the normal. "profiles" maps a
//    profile id to {"loops": [{"is_outer", "profile_curves": [Line3D | Arc3D | Circle3D ...]}]}; a
//    profile is one region of the sketch's planar arrangement, so a ring and the disk inside it are two
//    profiles, and a curve shared by two regions appears in both. DeepCAD's is_outer is always true
//    (the outer loop must be found by containment); Fusion's is meaningful. Within a loop the curves
//    form a chain but each may run either way. Fusion sketches also carry the raw sketch graph
//    (points, curves, constraints, dimensions: not used) and a "reference_plane" (a construction
//    plane, a B-Rep face or a profile) that DeepCAD leaves empty.
//  - ExtrudeFeature: "profiles" [{sketch, profile}], "operation" (NewBody / Join / Cut / Intersect
//    FeatureOperation, acting on the whole model so far), "extent_type" (OneSide / Symmetric /
//    TwoSides FeatureExtentType), "extent_one" / "extent_two" {distance {value}, taper_angle {value}},
//    "start_extent" (ProfilePlaneStartDefinition, or Fusion's OffsetStartDefinition {offset {value}}).
//
// What is read (checked on real files of both datasets):
//  - Order: DeepCAD's "sequence", Fusion's "timeline" (by index); only ExtrudeFeature entries act.
//  - Units: DeepCAD metres, Fusion centimetres (mm_per_unit 1000 and 10).
//  - Sketch frames from "transform" (origin, x/y/z axes), normalised; a frame whose axes are not
//    orthogonal is an error. Tilted planes are supported (a rotation of the frame) and counted.
//  - SequenceProfile curves Line3D / Arc3D / Circle3D in sketch-local coordinates (their z ignored).
//    DeepCAD arcs: start = c + r * reference_vector, counter-clockwise through the sweep
//    end_angle - start_angle in local 2D; the "normal" field (often (0, 0, -1)) is not used. The result
//    must meet the file's start_point/end_point (in either order), else the file is rejected. Fusion
//    arcs: from start_point, sweeping end_angle - start_angle counter-clockwise (as the dataset's own
//    importer, addByCenterStartSweep); when that misses end_point and the clockwise sweep meets it,
//    clockwise. Other curve types (splines, ellipses) are an Unsupported error naming the curve.
//  - Loops: chained head to tail, outer loop by area (DeepCAD's is_outer is always true).
//  - Extrudes: NewBody / Join / Cut / Intersect; OneSide (signed d1: negative goes against the
//    normal), Symmetric (DeepCAD stores the half length; Fusion the half, or the full length when
//    is_full_length), TwoSides (d1 along the normal, d2 against it); Fusion's OffsetStartDefinition
//    shifts the start plane. Non-zero tapers and non-distance extents (to an entity) are Unsupported
//    errors.
// Per-file errors (messages start with the file name and name the feature/sketch/profile):
//  - an extrude without profiles, or a sketch without profiles: skipped with a warning
//    ("extrude 'Extrude 2' (id): no profiles, skipped"), or an error with skip_empty_features = false
//    for the extrude; a file left with nothing to build is an error;
//  - a profile reference to a missing sketch or profile; a profile without loops or curves;
//  - a Fusion sketch without a reference_plane ("sketch 'Sketch1' (id) has no reference_plane");
//  - a zero-length extrude ("extrude 'X' (id) has zero length");
//  - malformed JSON, a missing key or a value of the wrong type (the key's path is named).

#include <string>

#include "core/common/expected.h"
#include "core/data/cad_sequence.h"

namespace prismcad {

struct CadImportOptions {
  /// End points closer than this are one point (millimetres; DeepCAD's 1e-6 m). Converted to the
  /// file's unit.
  double endpoint_tolerance_mm = 1e-3;
  /// Extrude lengths at or below this are "zero length" (millimetres).
  double min_extrude_length_mm = 1e-6;
  /// Skip extrudes without profiles (with a warning) rather than failing the file (real DeepCAD files
  /// have such extrudes).
  bool skip_empty_features = true;
  /// Fusion: a sketch without reference_plane fails the file (the Fusion 360 importer cannot place it).
  bool require_reference_plane = true;
  /// Accept sketch planes whose normal is not a world axis (they are a rotation of the frame).
  bool allow_tilted_planes = true;
};

/// Parses JSON text of the given format. `name` (usually the file name) starts every message.
Expected<CadSequence> parse_cad_json(const std::string& text, CadJsonFormat format, const std::string& name,
                                     const CadImportOptions& options = {});

/// Reads and parses a file. Errors name the file.
Expected<CadSequence> read_cad_json(const std::string& path, CadJsonFormat format, const CadImportOptions& options = {});

/// "deepcad" or "fusion" (also "fusion360") -> format. Error lists the accepted names.
Expected<CadJsonFormat> cad_json_format_from_name(const std::string& name);
const char* cad_json_format_name(CadJsonFormat format);

}  // namespace prismcad
