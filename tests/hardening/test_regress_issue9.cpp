// Regression inputs of issue 9: every crash, hang, leak or sanitizer report that fuzzing found
// (scripts/fuzz, tests/fuzz/) is checked in under tests/data/regress_issue9/ unchanged and read back
// here through the reader that failed on it. Each must now give a clean error naming the file (or,
// where the input is valid after all, a clean result); the sanitizer build (scripts/test --sanitize)
// runs these too, so a reintroduced out-of-bounds read or overflow is reported there.
// The DeepCAD / Fusion importers' findings are in test_regress_issue9_import.cpp, a separate
// executable: core/data/cad_sequence.h and core/sketch/geometry.h both define prismcad::CurveKind and
// prismcad::Profile, so their users must not share a program.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/cad/step_read.h"
#include "core/common/atomic_file.h"
#include "core/document/command_json.h"
#include "core/mesh/mesh_io.h"
#include "core/mesh/vti_io.h"
#include "core/model/model_json.h"
#include "core/sketch/sketch_json.h"
#include "core/voxel/binvox_io.h"
#include "core/voxel/npy_io.h"

using namespace prismcad;

namespace {

const std::string kDir = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/regress_issue9/";

template <typename T>
std::string error_of(const Expected<T>& r) {
  return r ? std::string() : r.error().message;
}

std::string bytes_of(const std::string& file) {
  Expected<std::string> b = read_file_bytes(kDir + file);
  return b ? *b : std::string();
}

/// Readers by fuzz target name; each returns the error message ("" when the input was accepted).
std::string read_with(const std::string& reader, const std::string& file) {
  const std::string path = kDir + file;
  if (reader == "npy") {
    NpyReadOptions o;
    o.read_sidecar = false;
    return error_of(read_npy_grid3(path, o));
  }
  if (reader == "binvox") return error_of(read_binvox(path));
  if (reader == "vti") return error_of(read_vti(path));
  if (reader == "stl") return error_of(parse_stl(bytes_of(file), path));
  if (reader == "obj") return error_of(parse_obj(bytes_of(file), path));
  if (reader == "ply") return error_of(parse_ply(bytes_of(file), path));
  if (reader == "step") {
    StepReadOptions o;
    o.parallel = false;
    return error_of(read_step(path, o));
  }
  if (reader == "model_json") return error_of(model_from_json_text(bytes_of(file), path));
  if (reader == "sketch_json") return error_of(sketch_from_json_text(bytes_of(file), path));
  if (reader == "script_json") {
    auto r = parse_script(bytes_of(file));
    return r ? std::string() : path + ": " + r.error().message;
  }
  ADD_FAILURE() << "unknown reader " << reader;
  return "";
}

struct Case {
  const char* reader;
  const char* file;
  const char* needle;  ///< part of the expected error message
};

// One line per finding: the reader, the input, what the error now says (and, in the comment, what
// the reader did before the fix).
const Case kCases[] = {
    // Found by review while adding the bound checks: int overflow computing the extent's length.
    {"vti", "bound_vti_extent_overflow.vti", "grid too large"},
    // fuzz_step: "#62 = VECTOR('',#64,1.)" points at a CARTESIAN_POINT where a DIRECTION belongs; OCCT
    // loads it as a null handle and StepToGeom::MakeDirection dereferenced it (SIGSEGV in
    // StepGeom_Direction::NbDirectionRatios). Now refused after loading, before the transfer.
    {"step", "step_entity_of_wrong_type.step", "1 entity failed to load (entity #62"},
    // fuzz_step: a cut-down file with references to entities it lacks; OCCT resolved them so that
    // oriented edges lead back to themselves, and its checks inside ReadFile recursed in
    // StepShape_OrientedEdge::EdgeStart until the stack overflowed. Now refused before ReadFile.
    {"step", "step_oriented_edge_cycle.step", "to undefined entities (the first to #"},
    // fuzz_step: a malformed DIRECTION; OCCT leaks its ratio array while loading (tests/fuzz/lsan.supp).
    {"step", "step_direction_leak.step", "malformed STEP data"},
    // fuzz_step (seed presentation_illegal_type.step): "AX( IS2_PLACEMENT_3D" loads as an undefined
    // entity whose content OCCT leaks (tests/fuzz/lsan.supp); the file's syntax fail refuses it.
    {"step", "step_undefined_content_leak.step", "malformed STEP data: Undefined Parsing: Line 57: Incorrect syntax"},
    // Mutation sweep of the STEP seeds (plate.step, one reference changed): a DEFINITIONAL_REPRESENTATION
    // whose item is an ORIENTED_EDGE loads without a fail; OCCT took it as the PCURVE's 2D curve and
    // crashed (SIGSEGV in StepToGeom::MakeCurve2d). Now every PCURVE's curve is checked first.
    {"step", "step_pcurve_not_a_curve.step", "PCURVE #372 has in its DEFINITIONAL_REPRESENTATION #373 ORIENTED_EDGE #387"},
    // Mutation sweep (fusion_style_unset_rendering.step, a circle's radius 8 -> 1.E300): OCCT's shape
    // healing crashed (SIGSEGV in AppParCurves_MultiCurve::Degree; a radius of 1e150 still passed,
    // 1e200 crashed). Now the text scan refuses numbers beyond Precision::Infinite() (2e100).
    {"step", "step_huge_circle_radius.step", "1 number beyond OpenCASCADE's infinity (2e100; the first: 1.E300)"},
    // The same crash with the cycle written out (an ORIENTED_EDGE whose edge element is itself).
    {"step", "step_oriented_edge_self.step", "refers back to itself through its edge elements"},
    // fuzz_vti: a corrupt zlib block. VTK leaks its array iterator (tests/fuzz/lsan.supp); the reader
    // must still fail cleanly.
    {"vti", "vti_corrupt_zlib_leak.vti", "VTK failed to read the data"},
    // fuzz_vti: offset="1" makes the compressed header read "0 blocks, last block 1.9 GB"; VTK's
    // vtkXMLDataParser::ReadBlock read through a null buffer (SIGSEGV). Now the header is checked.
    {"vti", "vti_compressed_header_no_blocks.vti", "corrupt compressed data header"},
};

}  // namespace

// The STEP seeds of the fuzzer (tests/fuzz/corpus/step/: OCCT-written parts, the CAx-IF plate, and
// the Fusion-style, illegal-presentation and assembly fixtures of tests/data/step, whose failed
// styling entities are skipped) all read as closed solids, single-threaded as fuzz_step reads them.
TEST(RegressIssue9, StepCorpusSeedsReadAsClosedSolids) {
  const std::filesystem::path dir = std::filesystem::path(PRISMCAD_SOURCE_DIR) / "tests/fuzz/corpus/step";
  int files = 0, with_skipped = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    SCOPED_TRACE(e.path().filename().string());
    StepReadOptions o;
    o.parallel = false;
    Expected<StepModel> m = read_step(e.path().string(), o);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_GE(m->solid_count, 1);
    EXPECT_GT(m->volume, 0);
    EXPECT_TRUE(m->edges.closed()) << m->edges.summary();
    ++files;
    with_skipped += m->skipped.empty() ? 0 : 1;
  }
  EXPECT_GE(files, 6);
  EXPECT_GE(with_skipped, 2);
}

TEST(RegressIssue9, EveryFindingNowGivesACleanError) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.reader) + " " + c.file);
    ASSERT_TRUE(std::filesystem::exists(kDir + c.file)) << "missing input " << c.file;
    const std::string err = read_with(c.reader, c.file);
    ASSERT_FALSE(err.empty()) << c.file << " was accepted";
    EXPECT_NE(err.find(c.file), std::string::npos) << "the message must name the file: " << err;
    EXPECT_NE(err.find(c.needle), std::string::npos) << err;
  }
}
