// A DeepCAD part whose sketch planes are not axis aligned reconstructs in its own pose: the lug fixture
// (tests/data/cad_json/deepcad_lug.json: a plate, a rib and a cut on three axis-aligned planes) with
// every sketch frame turned by 30° about (1, 2, 0) and then 20° about z — the same part lying tilted,
// as an assembly export keeps it. Both go through the real pipeline (the built solid's tessellation
// aligned with AlignMode::Auto, to_canonical, input_transform, Reconstructor::run with the shipped
// weights) and are scored by exact IoU against their own ground truth, in their own pose: the tilted
// part must come within 0.02 of the axis-aligned one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/cad/sequence_build.h"
#include "core/cad/solid_metrics.h"
#include "core/common/atomic_file.h"
#include "core/data/import_cad_json.h"
#include "core/infer/reconstruct.h"
#include "core/input/load_input.h"
#include "core/voxel/normalize.h"

using namespace prismcad;

namespace {

std::string asset(const std::string& rel) { return std::string(PRISMCAD_ASSETS_DIR) + "/" + rel; }
const std::string kLug = std::string(PRISMCAD_SOURCE_DIR) + "/tests/data/cad_json/deepcad_lug.json";

/// The fixture with every sketch's frame (origin and axes) turned by `r`: curve points are local to
/// the frame, so the whole part turns.
std::string tilted(const std::string& text, const Mat3d& r) {
  auto j = nlohmann::json::parse(text);
  for (auto& [key, e] : j["entities"].items()) {
    if (e.value("type", "") != "Sketch") continue;
    for (const char* f : {"origin", "x_axis", "y_axis", "z_axis"}) {
      auto& v = e["transform"][f];
      const Vec3d p = r * Vec3d{v["x"].get<double>(), v["y"].get<double>(), v["z"].get<double>()};
      v = {{"x", p.x}, {"y", p.y}, {"z", p.z}};
    }
  }
  return j.dump();
}

struct Result {
  double iou = -1;
  InputAlignment alignment;
  bool axis_aligned_planes = false;
};

Result reconstruct_json(const Reconstructor& rec, const std::string& text) {
  Result out;
  auto seq = parse_cad_json(text, CadJsonFormat::DeepCad, "lug");
  EXPECT_TRUE(seq) << (seq ? "" : seq.error().message);
  if (!seq) return out;
  out.axis_aligned_planes = seq->axis_aligned();
  auto solid = build_sequence(*seq);
  EXPECT_TRUE(solid && solid->valid);
  if (!solid || !solid->valid) return out;
  auto truth = reference_solid(*solid);
  EXPECT_TRUE(truth);
  if (!truth) return out;
  LoadedInput in;
  in.path = "lug";
  in.kind = InputKind::Mesh;
  in.format = "deepcad";
  in.mesh = solid->mesh;
  InputOptions io;
  io.align = AlignMode::Auto;
  Status st = voxelize_surface(in, io);
  EXPECT_TRUE(st) << (st ? "" : st.error().message);
  if (!st) return out;
  out.alignment = in.alignment;
  auto c = to_canonical(in.sdf);
  EXPECT_TRUE(c);
  if (!c) return out;
  auto r = rec.run(c->sdf, input_transform(in, c->transform));
  EXPECT_TRUE(r && r->valid);
  if (!r || !r->valid) return out;
  auto ours = reference_solid(r->solid);  // already in the input's pose (the transform carries it back)
  auto iou = ours ? exact_iou(*ours, *truth) : Expected<ExactIouResult>(ours.error());
  EXPECT_TRUE(iou) << (iou ? "" : iou.error().message);
  if (iou) out.iou = iou->iou;
  return out;
}

}  // namespace

TEST(TiltedDeepCad, ReconstructsInItsOwnPoseAsWellAsAxisAligned) {
  for (const char* f : {"weights/extrusion_net.pt", "weights/profile_ae.pt", "templates/retrieval_index.bin"})
    if (!std::filesystem::exists(asset(f))) GTEST_SKIP() << "no " << f;
  auto rec = Reconstructor::load({asset("weights/extrusion_net.pt"), asset("weights/profile_ae.pt"),
                                  asset("templates/retrieval_index.bin"), asset("templates")});
  ASSERT_TRUE(rec) << rec.error().message;
  auto text = read_file_bytes(kLug);
  ASSERT_TRUE(text);
  constexpr double kDeg = 3.14159265358979323846 / 180;
  const Mat3d tilt = Mat3d::rotation({0, 0, 1}, 20 * kDeg) * Mat3d::rotation({1, 2, 0}, 30 * kDeg);

  const Result plain = reconstruct_json(*rec, *text);
  const Result turned = reconstruct_json(*rec, tilted(*text, tilt));
  std::printf("lug: axis aligned exact IoU %.4f; tilted %.4f (frame %.2f deg, %s, %.1f%% agrees)\n", plain.iou, turned.iou,
              turned.alignment.angle_degrees, turned.alignment.method.c_str(), 100 * turned.alignment.agreeing_share);
  EXPECT_TRUE(plain.axis_aligned_planes);
  EXPECT_FALSE(turned.axis_aligned_planes);  // the fixture really has tilted sketch planes
  EXPECT_FALSE(plain.alignment.rotated);     // an axis-aligned part is left as it is
  EXPECT_TRUE(turned.alignment.rotated);
  ASSERT_GT(plain.iou, 0.5);
  EXPECT_GT(turned.iou, plain.iou - 0.02);
}
