// Parsing of DeepCAD and Fusion 360 Gallery JSON into CadSequence (core/data/import_cad_json.h), on
// the repository's fixtures (tests/data/cad_json, hand-designed parts with analytic values: see its
// README.md) and on small JSON strings written here. The *External suites repeat the checks on the
// real third-party samples and run only when PRISMCAD_EXTERNAL_DATA names a folder holding them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/data/import_cad_json.h"
#include "core/data/import_loops.h"
#include "tests/common/external_data.h"

using namespace prismcad;

namespace {

const double kPi = 3.14159265358979323846;
using prismcad::testing::external_data_file;
using prismcad::testing::external_data_missing;

std::string fixture(const char* n) { return std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/" + n; }

// The third-party sample `rel` (under PRISMCAD_EXTERNAL_DATA), or GTEST_SKIP with the reason.
#define EXTERNAL_SAMPLE(var, rel)                                          \
  const std::string var = external_data_file(rel);                        \
  if (var.empty()) GTEST_SKIP() << external_data_missing(rel)

const SequenceProfile* find_profile(const CadSequence& s, const std::string& id) {
  for (const auto& e : s.extrudes)
    for (const auto& p : e.profiles)
      if (p.profile_id == id) return &p;
  return nullptr;
}

bool has_warning(const CadSequence& s, const std::string& text) {
  for (const auto& w : s.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

// A DeepCAD file with one sketch (XY) holding `curves_json` as its single loop and one extrude.
std::string deepcad_one(const std::string& curves_json, const std::string& extent_type = "OneSideFeatureExtentType",
                        double d1 = 0.01, double d2 = 0.0, double taper = 0.0) {
  return R"({"entities": {"S": {"type": "Sketch", "name": "Sketch 1",
      "transform": {"origin": {"x":0,"y":0,"z":0}, "x_axis": {"x":1,"y":0,"z":0}, "y_axis": {"x":0,"y":1,"z":0}, "z_axis": {"x":0,"y":0,"z":1}},
      "reference_plane": {}, "profiles": {"P": {"loops": [{"is_outer": true, "profile_curves": [)" + curves_json + R"(]}], "properties": {}}}},
    "E": {"type": "ExtrudeFeature", "name": "Extrude 1", "profiles": [{"sketch": "S", "profile": "P"}],
      "operation": "NewBodyFeatureOperation", "extent_type": ")" + extent_type + R"(",
      "start_extent": {"type": "ProfilePlaneStartDefinition"},
      "extent_one": {"type": "DistanceExtentDefinition", "distance": {"value": )" + std::to_string(d1) + R"(}, "taper_angle": {"value": )" +
         std::to_string(taper) + R"(}},
      "extent_two": {"type": "DistanceExtentDefinition", "distance": {"value": )" + std::to_string(d2) + R"(}, "taper_angle": {"value": 0.0}}}},
  "properties": {}, "sequence": [{"index": 0, "type": "Sketch", "entity": "S"}, {"index": 1, "type": "ExtrudeFeature", "entity": "E"}]})";
}

std::string pt(double x, double y) { return "{\"x\":" + std::to_string(x) + ",\"y\":" + std::to_string(y) + ",\"z\":0}"; }
std::string line(double x0, double y0, double x1, double y1) {
  return R"({"type":"Line3D","start_point":)" + pt(x0, y0) + R"(,"end_point":)" + pt(x1, y1) + R"(,"curve":"L"})";
}

}  // namespace

TEST(ImportParse, DeepCadBushingRingsAndOps) {
  auto s = read_cad_json(fixture("deepcad_bushing.json"), CadJsonFormat::DeepCad);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->length_unit, "m");
  EXPECT_DOUBLE_EQ(s->mm_per_unit, 1000.0);
  ASSERT_EQ(s->extrudes.size(), 3u);
  EXPECT_EQ(s->extrudes[0].name, "Extrude 1");  // "sequence" order, not the order of "entities"
  EXPECT_EQ(s->extrudes[0].operation, ExtrudeOperation::NewBody);
  EXPECT_EQ(s->extrudes[1].operation, ExtrudeOperation::Join);
  EXPECT_EQ(s->extrudes[2].operation, ExtrudeOperation::Cut);
  EXPECT_EQ(s->extrudes[0].profiles.size(), 2u);  // the bore disk and the wall ring, separate profiles
  // Ring "wall": outer circle r = 0.014 (listed second in the file, every loop is_outer), hole r = 0.010.
  const SequenceProfile* ring = find_profile(*s, "wall");
  ASSERT_NE(ring, nullptr);
  ASSERT_EQ(ring->loops.size(), 2u);
  EXPECT_NEAR(ring->loops[0].curves[0].radius, 0.014, 1e-12);
  EXPECT_NEAR(ring->loops[1].curves[0].radius, 0.010, 1e-12);
  EXPECT_GT(ring->loops[0].signed_area, 0);
  EXPECT_LT(ring->loops[1].signed_area, 0);
  EXPECT_NEAR(ring->loops[0].signed_area + ring->loops[1].signed_area, kPi * (0.014 * 0.014 - 0.010 * 0.010), 1e-12);
  // Ring "flange" lists its outer circle first: the same result.
  const SequenceProfile* flange = find_profile(*s, "flange");
  ASSERT_NE(flange, nullptr);
  ASSERT_EQ(flange->loops.size(), 2u);
  EXPECT_NEAR(flange->loops[0].curves[0].radius, 0.020, 1e-12);
  EXPECT_NEAR(flange->loops[0].signed_area + flange->loops[1].signed_area, kPi * (0.020 * 0.020 - 0.014 * 0.014), 1e-12);
  EXPECT_DOUBLE_EQ(s->extrudes[2].distance_one, 0.024);
  ASSERT_TRUE(s->reference.bounding_box);
  EXPECT_NEAR(s->reference.bounding_box->hi.z, 0.03, 1e-12);
  EXPECT_TRUE(s->axis_aligned());
  EXPECT_TRUE(s->warnings.empty());
}

TEST(ImportParse, DeepCadEmptyExtrudeIsSkippedWithWarningOrRejectedWhenStrict) {
  auto s = read_cad_json(fixture("deepcad_keyhole.json"), CadJsonFormat::DeepCad);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->extrudes.size(), 1u);
  EXPECT_EQ(s->extrudes[0].name, "Extrude 2");
  EXPECT_TRUE(has_warning(*s, "extrude 'Extrude 1' (FkeyExtEmpty_0): no profiles, skipped"));
  EXPECT_TRUE(has_warning(*s, "sketch 'Sketch 3' (FkeySkEmpty_0): no profiles, skipped"));
  // The keyhole: circle r = 0.01 united with the tab [-0.006, 0.006] x [-0.02, -0.008] (its arc goes
  // the long way round, 2 pi - 2 atan(0.75) rad), extruded on two sides (d1 = 0.003, d2 = 0.002).
  const auto& e = s->extrudes[0];
  EXPECT_EQ(e.extent, ExtentType::TwoSides);
  const auto span = extrude_span(e);
  EXPECT_DOUBLE_EQ(span.first, -0.002);
  EXPECT_DOUBLE_EQ(span.second, 0.003);
  ASSERT_EQ(e.profiles.size(), 1u);
  ASSERT_EQ(e.profiles[0].loops.size(), 1u);
  const double area = kPi * 1e-4 - (1e-4 * std::acos(0.8) - 0.008 * 0.006) + 0.012 * 0.012;
  EXPECT_NEAR(e.profiles[0].loops[0].signed_area, area, 1e-12);
  for (const auto& c : e.profiles[0].loops[0].curves)
    if (c.kind == SequenceCurveKind::Arc) {
      EXPECT_NEAR(arc_sweep(c), 2 * kPi - 2 * std::atan(0.75), 1e-9);
      EXPECT_NEAR(c.mid.y, 0.01, 1e-12);  // the middle of the long way is the top of the circle
    }

  CadImportOptions strict;
  strict.skip_empty_features = false;
  auto err = read_cad_json(fixture("deepcad_keyhole.json"), CadJsonFormat::DeepCad, strict);
  ASSERT_FALSE(err);
  EXPECT_NE(err.error().message.find("deepcad_keyhole.json: extrude 'Extrude 1' (FkeyExtEmpty_0): no profiles (an empty extrude)"),
            std::string::npos)
      << err.error().message;
}

TEST(ImportParse, DeepCadLugArcsBulgeInwardAndSymmetricExtents) {
  auto s = read_cad_json(fixture("deepcad_lug.json"), CadJsonFormat::DeepCad);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->extrudes.size(), 3u);
  EXPECT_EQ(s->extrudes[0].name, "Extrude 1");
  EXPECT_EQ(s->extrudes[0].extent, ExtentType::Symmetric);
  const auto span0 = extrude_span(s->extrudes[0]);
  EXPECT_DOUBLE_EQ(span0.first, -0.005);  // d1 = 0.005 is the half length
  EXPECT_DOUBLE_EQ(span0.second, 0.005);
  EXPECT_EQ(s->extrudes[2].operation, ExtrudeOperation::Cut);
  EXPECT_EQ(s->extrudes[2].extent, ExtentType::Symmetric);
  const auto span2 = extrude_span(s->extrudes[2]);  // symmetric cut with d1 = -0.002
  EXPECT_DOUBLE_EQ(span2.first, -0.002);
  EXPECT_DOUBLE_EQ(span2.second, 0.002);
  // The plate: its two half-circle notch arcs (normal (0, 0, -1)) bulge towards the centre, so its
  // area is the rectangle minus two half disks; the opposite direction would add them.
  const SequenceProfile* mid = find_profile(*s, "plate");
  ASSERT_NE(mid, nullptr);
  ASSERT_EQ(mid->loops.size(), 1u);
  EXPECT_NEAR(mid->loops[0].signed_area, 0.04 * 0.04 - kPi * 0.01 * 0.01, 1e-12);
  int arcs = 0;
  for (const auto& c : mid->loops[0].curves) {
    if (c.kind != SequenceCurveKind::Arc) continue;
    ++arcs;
    EXPECT_NEAR(std::abs(c.mid.x), 0.01, 1e-12);  // notch centres x = +-0.02, r = 0.01: bulging in
    EXPECT_NEAR(c.mid.y, 0.0, 1e-12);
  }
  EXPECT_EQ(arcs, 2);
  // Head to tail with the outer loop counter-clockwise, although the file flips half the curves.
  const auto& cs = mid->loops[0].curves;
  EXPECT_EQ(cs.size(), 8u);
  for (size_t i = 0; i < cs.size(); ++i) EXPECT_EQ(cs[i].end, cs[(i + 1) % cs.size()].start);
  // The rings around the notches: hole r = 0.005 (the disk inside is a profile of its own, not extruded).
  for (const char* id : {"ring_right", "ring_left"}) {
    const SequenceProfile* ring = find_profile(*s, id);
    ASSERT_NE(ring, nullptr) << id;
    ASSERT_EQ(ring->loops.size(), 2u) << id;
    EXPECT_NEAR(ring->loops[0].curves[0].radius, 0.01, 1e-12) << id;
    EXPECT_NEAR(ring->loops[1].curves[0].radius, 0.005, 1e-12) << id;
  }
  EXPECT_EQ(find_profile(*s, "disk_right"), nullptr);
  // The Front sketch: normal (0, -1, 0); the Right sketch of the cut: normal (1, 0, 0).
  EXPECT_NEAR(s->extrudes[0].profiles[0].frame.z_axis.y, -1.0, 1e-12);
  EXPECT_NEAR(s->extrudes[2].profiles[0].frame.z_axis.x, 1.0, 1e-12);
  EXPECT_TRUE(s->axis_aligned());
}

TEST(ImportParse, FusionInvalidFileHasNoReferencePlane) {
  auto e = read_cad_json(fixture("fusion_block_invalid.json"), CadJsonFormat::Fusion360);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("fusion_block_invalid.json: sketch 'Sketch1' (c0ad0b20-0000-4000-8000-000000000b20) has no reference_plane"),
            std::string::npos)
      << e.error().message;
  CadImportOptions lax;
  lax.require_reference_plane = false;
  auto s = read_cad_json(fixture("fusion_block_invalid.json"), CadJsonFormat::Fusion360, lax);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->extrudes.size(), 1u);
  EXPECT_DOUBLE_EQ(s->extrudes[0].distance_one, 1.0);
  EXPECT_NEAR(s->extrudes[0].profiles[0].loops[0].signed_area, 8.0, 1e-12);
}

TEST(ImportParse, FusionBracketTimelineUnitsAndHoles) {
  auto s = read_cad_json(fixture("fusion_bracket.json"), CadJsonFormat::Fusion360);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->length_unit, "cm");
  EXPECT_DOUBLE_EQ(s->mm_per_unit, 10.0);
  // Timeline order (the entities are keyed Extrude2, Sketch3, Extrude1, ...).
  ASSERT_EQ(s->extrudes.size(), 3u);
  EXPECT_EQ(s->extrudes[0].name, "Extrude1");
  EXPECT_EQ(s->extrudes[0].operation, ExtrudeOperation::NewBody);
  EXPECT_DOUBLE_EQ(s->extrudes[0].distance_one, 2.0);
  EXPECT_EQ(s->extrudes[1].name, "Extrude2");
  EXPECT_EQ(s->extrudes[1].operation, ExtrudeOperation::Cut);
  EXPECT_DOUBLE_EQ(s->extrudes[1].distance_one, -1.0);
  EXPECT_EQ(s->extrudes[2].name, "Extrude3");
  EXPECT_EQ(s->extrudes[2].operation, ExtrudeOperation::Join);
  EXPECT_DOUBLE_EQ(s->extrudes[2].distance_one, 0.5);
  ASSERT_TRUE(s->reference.volume && s->reference.area && s->reference.face_count);
  EXPECT_NEAR(*s->reference.volume, 42 - 2 * kPi, 1e-12);
  EXPECT_NEAR(*s->reference.area, 92 + 2 * kPi, 1e-12);
  EXPECT_EQ(*s->reference.face_count, 17);
  // The plate: the bore (is_outer false, listed first) becomes the hole, the 5.5 x 4 rectangle the outer loop.
  const auto& plate = s->extrudes[0].profiles[0];
  ASSERT_EQ(plate.loops.size(), 2u);
  EXPECT_NEAR(plate.loops[0].signed_area, 22.0, 1e-9);
  EXPECT_NEAR(plate.loops[1].signed_area, -kPi, 1e-9);
  EXPECT_EQ(plate.loops[1].curves[0].kind, SequenceCurveKind::Circle);
  // The pocket's sketch: x axis (-1, 0, 0) on the top face z = 2.
  const auto& pocket = s->extrudes[1].profiles[0];
  EXPECT_NEAR(pocket.frame.x_axis.x, -1.0, 1e-12);
  EXPECT_NEAR(pocket.frame.origin.z, 2.0, 1e-12);
  EXPECT_NEAR(pocket.loops[0].signed_area, 3.0, 1e-12);
}

TEST(ImportParse, DeepCadArcDirectionFromReferenceVector) {
  // A three-quarter disk: arc from (1, 0) counter-clockwise by 3 pi / 2 to (0, -1), closed through the
  // centre. Area 3/4 pi r²; the opposite direction would give pi r² / 4. The file lists the curves
  // out of order and flipped, and the arc's normal is -z (which must not flip it).
  const std::string arc =
      R"({"type":"Arc3D","start_point":)" + pt(0, -1) + R"(,"end_point":)" + pt(1, 0) + R"(,"center_point":)" + pt(0, 0) +
      R"(,"radius":1.0,"start_angle":0.0,"end_angle":4.71238898038469,"reference_vector":{"x":1,"y":0,"z":0},"normal":{"x":0,"y":0,"z":-1},"curve":"A"})";
  auto s = parse_cad_json(deepcad_one(line(0, 0, 1, 0) + "," + arc + "," + line(0, 0, 0, -1)), CadJsonFormat::DeepCad, "pac.json");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_NEAR(s->extrudes[0].profiles[0].loops[0].signed_area, 0.75 * kPi, 1e-9);
  // Inconsistent reference vector: rejected.
  const std::string bad =
      R"({"type":"Arc3D","start_point":)" + pt(0, -1) + R"(,"end_point":)" + pt(1, 0) + R"(,"center_point":)" + pt(0, 0) +
      R"(,"radius":1.0,"start_angle":0.0,"end_angle":4.71238898038469,"reference_vector":{"x":-1,"y":0,"z":0},"curve":"A"})";
  auto e = parse_cad_json(deepcad_one(line(0, 0, 1, 0) + "," + bad + "," + line(0, 0, 0, -1)), CadJsonFormat::DeepCad, "bad.json");
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("does not meet its start_point and end_point"), std::string::npos) << e.error().message;
}

TEST(ImportParse, ExtentsTaperZeroLengthAndBrokenLoops) {
  const std::string square = line(0, 0, 1, 0) + "," + line(1, 1, 1, 0) + "," + line(1, 1, 0, 1) + "," + line(0, 0, 0, 1);
  auto two = parse_cad_json(deepcad_one(square, "TwoSidesFeatureExtentType", 0.02, 0.03), CadJsonFormat::DeepCad, "two.json");
  ASSERT_TRUE(two) << two.error().message;
  const auto span = extrude_span(two->extrudes[0]);
  EXPECT_DOUBLE_EQ(span.first, -0.03);
  EXPECT_DOUBLE_EQ(span.second, 0.02);
  EXPECT_NEAR(two->extrudes[0].profiles[0].loops[0].signed_area, 1.0, 1e-12);

  auto zero = parse_cad_json(deepcad_one(square, "OneSideFeatureExtentType", 0.0), CadJsonFormat::DeepCad, "zero.json");
  ASSERT_FALSE(zero);
  EXPECT_NE(zero.error().message.find("zero.json: extrude 'Extrude 1' (E) has zero length"), std::string::npos) << zero.error().message;

  auto taper = parse_cad_json(deepcad_one(square, "OneSideFeatureExtentType", 0.01, 0, 0.1), CadJsonFormat::DeepCad, "t.json");
  ASSERT_FALSE(taper);
  EXPECT_EQ(taper.error().kind, ErrorKind::Unsupported);
  EXPECT_NE(taper.error().message.find("taper angles"), std::string::npos);

  const std::string open = line(0, 0, 1, 0) + "," + line(1, 1, 1, 0) + "," + line(1, 1, 0, 1);
  auto broken = parse_cad_json(deepcad_one(open), CadJsonFormat::DeepCad, "open.json");
  ASSERT_FALSE(broken);
  EXPECT_NE(broken.error().message.find("does not close"), std::string::npos) << broken.error().message;

  auto empty_loop = parse_cad_json(deepcad_one(""), CadJsonFormat::DeepCad, "empty.json");
  ASSERT_FALSE(empty_loop);
  EXPECT_NE(empty_loop.error().message.find("the loop has no curves (empty profile)"), std::string::npos) << empty_loop.error().message;

  auto junk = parse_cad_json("{\"entities\": ", CadJsonFormat::DeepCad, "junk.json");
  ASSERT_FALSE(junk);
  EXPECT_NE(junk.error().message.find("junk.json: not valid JSON"), std::string::npos);
}

TEST(ImportParse, FusionSymmetricFullLengthIsHalved) {
  {
    // The block fixture: is_full_length with 3 cm in total, 1.5 cm each side of the XZ plane.
    auto block = read_cad_json(fixture("fusion_block_symmetric.json"), CadJsonFormat::Fusion360);
    ASSERT_TRUE(block) << block.error().message;
    ASSERT_EQ(block->extrudes.size(), 1u);
    EXPECT_EQ(block->extrudes[0].extent, ExtentType::Symmetric);
    EXPECT_DOUBLE_EQ(block->extrudes[0].distance_one, 1.5);
    const auto span = extrude_span(block->extrudes[0]);
    EXPECT_DOUBLE_EQ(span.first, -1.5);
    EXPECT_DOUBLE_EQ(span.second, 1.5);
    EXPECT_NEAR(block->extrudes[0].profiles[0].frame.z_axis.y, 1.0, 1e-12);  // Fusion's XZ plane: normal +y
    EXPECT_NEAR(block->extrudes[0].profiles[0].frame.y_axis.z, -1.0, 1e-12);
  }
  const std::string j = R"({"timeline": [{"index": 0, "entity": "S"}, {"index": 1, "entity": "E"}], "entities": {
    "S": {"type": "Sketch", "name": "Sketch1", "reference_plane": {"type": "ConstructionPlane", "name": "XY"},
      "transform": {"origin": {"x":0,"y":0,"z":0}, "x_axis": {"x":1,"y":0,"z":0}, "y_axis": {"x":0,"y":1,"z":0}, "z_axis": {"x":0,"y":0,"z":1}},
      "profiles": {"P": {"loops": [{"is_outer": true, "profile_curves": [
         {"type":"Arc3D","start_point":)" + pt(2, 0) + R"(,"end_point":)" + pt(-2, 0) + R"(,"center_point":)" + pt(0, 0) +
                        R"(,"radius":2.0,"start_angle":0.0,"end_angle":3.141592653589793,"normal":{"x":0,"y":0,"z":1},"curve":"A"},)" +
                        line(-2, 0, 2, 0) + R"(]}]}}},
    "E": {"type": "ExtrudeFeature", "name": "Extrude1", "profiles": [{"sketch": "S", "profile": "P"}],
      "operation": "NewBodyFeatureOperation", "extent_type": "SymmetricFeatureExtentType",
      "start_extent": {"type": "OffsetStartDefinition", "offset": {"value": 0.5}},
      "extent_one": {"type": "DistanceExtentDefinition", "distance": {"value": 3.0, "is_full_length": true}}}}})";
  auto s = parse_cad_json(j, CadJsonFormat::Fusion360, "sym.json");
  ASSERT_TRUE(s) << s.error().message;
  const auto span = extrude_span(s->extrudes[0]);
  EXPECT_DOUBLE_EQ(span.first, -1.0);  // 3 full -> 1.5 per side, shifted by the 0.5 offset
  EXPECT_DOUBLE_EQ(span.second, 2.0);
  // Upper half disk (counter-clockwise from (2, 0) over +y): area 2 pi.
  EXPECT_NEAR(s->extrudes[0].profiles[0].loops[0].signed_area, 2 * kPi, 1e-9);
  for (const auto& c : s->extrudes[0].profiles[0].loops[0].curves)
    if (c.kind == SequenceCurveKind::Arc) { EXPECT_NEAR(c.mid.y, 2.0, 1e-9); }
}

TEST(ImportParse, HoleOutsideTheOuterLoopIsRejected) {
  const std::string two_loops = R"({"entities": {"S": {"type": "Sketch", "name": "Sketch 1",
      "transform": {"origin": {"x":0,"y":0,"z":0}, "x_axis": {"x":1,"y":0,"z":0}, "y_axis": {"x":0,"y":1,"z":0}, "z_axis": {"x":0,"y":0,"z":1}},
      "profiles": {"P": {"loops": [
        {"is_outer": true, "profile_curves": [{"type":"Circle3D","center_point":)" + pt(0, 0) + R"(,"radius":1.0,"curve":"C1"}]},
        {"is_outer": true, "profile_curves": [{"type":"Circle3D","center_point":)" + pt(5, 0) + R"(,"radius":0.5,"curve":"C2"}]}]}}},
    "E": {"type": "ExtrudeFeature", "name": "Extrude 1", "profiles": [{"sketch": "S", "profile": "P"}],
      "operation": "NewBodyFeatureOperation", "extent_type": "OneSideFeatureExtentType",
      "extent_one": {"type": "DistanceExtentDefinition", "distance": {"value": 1.0}}}},
    "sequence": [{"index": 0, "type": "Sketch", "entity": "S"}, {"index": 1, "type": "ExtrudeFeature", "entity": "E"}]})";
  auto e = parse_cad_json(two_loops, CadJsonFormat::DeepCad, "holes.json");
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("holes.json: profile 'P' of sketch 'S': loop 1"), std::string::npos) << e.error().message;
  EXPECT_NE(e.error().message.find("is not inside the outer loop"), std::string::npos) << e.error().message;
}

TEST(ImportParse, FormatNames) {
  EXPECT_EQ(*cad_json_format_from_name("deepcad"), CadJsonFormat::DeepCad);
  EXPECT_EQ(*cad_json_format_from_name("fusion"), CadJsonFormat::Fusion360);
  EXPECT_FALSE(cad_json_format_from_name("onshape"));
}

// --- Optional: the real third-party samples (PRISMCAD_EXTERNAL_DATA) -------------------------------------

TEST(ImportParseExternal, DeepCad00500129BushingRingsAndOps) {
  EXTERNAL_SAMPLE(path, "deepcad/00500129.json");
  auto s = read_cad_json(path, CadJsonFormat::DeepCad);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->length_unit, "m");
  EXPECT_DOUBLE_EQ(s->mm_per_unit, 1000.0);
  ASSERT_EQ(s->extrudes.size(), 3u);
  EXPECT_EQ(s->extrudes[0].operation, ExtrudeOperation::NewBody);
  EXPECT_EQ(s->extrudes[1].operation, ExtrudeOperation::Join);
  EXPECT_EQ(s->extrudes[2].operation, ExtrudeOperation::Cut);
  EXPECT_EQ(s->extrudes[0].profiles.size(), 2u);
  // Ring JGK: outer circle r = 0.0131 (listed second in the file), hole r = 0.0115, oriented.
  const SequenceProfile* ring = find_profile(*s, "JGK");
  ASSERT_NE(ring, nullptr);
  ASSERT_EQ(ring->loops.size(), 2u);
  EXPECT_NEAR(ring->loops[0].curves[0].radius, 0.0131, 1e-12);
  EXPECT_NEAR(ring->loops[1].curves[0].radius, 0.0115, 1e-12);
  EXPECT_GT(ring->loops[0].signed_area, 0);
  EXPECT_LT(ring->loops[1].signed_area, 0);
  EXPECT_NEAR(ring->loops[0].signed_area + ring->loops[1].signed_area, kPi * (0.0131 * 0.0131 - 0.0115 * 0.0115), 1e-12);
  ASSERT_TRUE(s->reference.bounding_box);
  EXPECT_NEAR(s->reference.bounding_box->hi.z, 0.025, 1e-12);
  EXPECT_TRUE(s->axis_aligned());
}

TEST(ImportParseExternal, DeepCad00100029EmptyExtrudeIsSkippedWithWarningOrRejectedWhenStrict) {
  EXTERNAL_SAMPLE(path, "deepcad/00100029.json");
  auto s = read_cad_json(path, CadJsonFormat::DeepCad);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->extrudes.size(), 1u);
  EXPECT_EQ(s->extrudes[0].name, "Extrude 3");
  EXPECT_TRUE(has_warning(*s, "extrude 'Extrude 2' (FTioXhXmcG8n5AH_0): no profiles, skipped"));
  EXPECT_TRUE(has_warning(*s, "sketch 'Sketch 3' (F4wILq8QZOBwenW_0): no profiles, skipped"));

  CadImportOptions strict;
  strict.skip_empty_features = false;
  auto e = read_cad_json(path, CadJsonFormat::DeepCad, strict);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("00100029.json: extrude 'Extrude 2' (FTioXhXmcG8n5AH_0): no profiles (an empty extrude)"),
            std::string::npos)
      << e.error().message;
}

TEST(ImportParseExternal, DeepCad00100030LugArcsBulgeInwardAndSymmetricExtents) {
  EXTERNAL_SAMPLE(path, "deepcad/00100030.json");
  auto s = read_cad_json(path, CadJsonFormat::DeepCad);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->extrudes.size(), 3u);
  EXPECT_EQ(s->extrudes[0].extent, ExtentType::Symmetric);
  const auto span0 = extrude_span(s->extrudes[0]);
  EXPECT_DOUBLE_EQ(span0.first, -0.04);  // d1 = 0.04 is the half length
  EXPECT_DOUBLE_EQ(span0.second, 0.04);
  const auto span2 = extrude_span(s->extrudes[2]);  // symmetric cut with d1 = -0.03
  EXPECT_DOUBLE_EQ(span2.first, -0.03);
  EXPECT_DOUBLE_EQ(span2.second, 0.03);
  // The middle region JGa: its two half-circle arcs bulge towards the centre, so its area is the
  // rectangle minus two half disks; the opposite direction would add them.
  const SequenceProfile* mid = find_profile(*s, "JGa");
  ASSERT_NE(mid, nullptr);
  ASSERT_EQ(mid->loops.size(), 1u);
  EXPECT_NEAR(mid->loops[0].signed_area, 0.11 * 0.05 - kPi * 0.025 * 0.025, 1e-12);
  int arcs = 0;
  for (const auto& c : mid->loops[0].curves) {
    if (c.kind != SequenceCurveKind::Arc) continue;
    ++arcs;
    EXPECT_NEAR(std::abs(c.mid.x), 0.03, 1e-12);
    EXPECT_NEAR(c.mid.y, 0.0, 1e-12);
  }
  EXPECT_EQ(arcs, 2);
  const auto& cs = mid->loops[0].curves;
  for (size_t i = 0; i < cs.size(); ++i) EXPECT_EQ(cs[i].end, cs[(i + 1) % cs.size()].start);
  EXPECT_NEAR(s->extrudes[0].profiles[0].frame.z_axis.y, -1.0, 1e-12);
}

TEST(ImportParseExternal, FusionSingleSketchExtrudeInvalidHasNoReferencePlane) {
  EXTERNAL_SAMPLE(path, "fusion360/SingleSketchExtrude_Invalid.json");
  auto e = read_cad_json(path, CadJsonFormat::Fusion360);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("SingleSketchExtrude_Invalid.json: sketch 'Sketch1' (2e22d546-79c4-11ea-b17a-acde48001122) has no reference_plane"),
            std::string::npos)
      << e.error().message;
  CadImportOptions lax;
  lax.require_reference_plane = false;
  auto s = read_cad_json(path, CadJsonFormat::Fusion360, lax);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->extrudes.size(), 1u);
}

TEST(ImportParseExternal, FusionHexagonTimelineUnitsAndHoles) {
  EXTERNAL_SAMPLE(path, "fusion360/Hexagon.json");
  auto s = read_cad_json(path, CadJsonFormat::Fusion360);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->length_unit, "cm");
  EXPECT_DOUBLE_EQ(s->mm_per_unit, 10.0);
  ASSERT_EQ(s->extrudes.size(), 3u);
  EXPECT_EQ(s->extrudes[0].name, "Extrude1");
  EXPECT_EQ(s->extrudes[1].operation, ExtrudeOperation::Cut);
  EXPECT_DOUBLE_EQ(s->extrudes[1].distance_one, -2.0);
  EXPECT_EQ(s->extrudes[2].operation, ExtrudeOperation::Join);
  ASSERT_TRUE(s->reference.volume);
  EXPECT_NEAR(*s->reference.volume, 20.648, 1e-6);
  EXPECT_EQ(*s->reference.face_count, 19);
  // Octagon area 14 cm².
  EXPECT_NEAR(s->extrudes[0].profiles[0].loops[0].signed_area, 14.0, 1e-9);
}

TEST(ImportParseExternal, FusionSingleSketchExtrudeDistance) {
  EXTERNAL_SAMPLE(path, "fusion360/SingleSketchExtrude.json");
  auto s = read_cad_json(path, CadJsonFormat::Fusion360);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_DOUBLE_EQ(s->extrudes[0].distance_one, 1.0);
}
