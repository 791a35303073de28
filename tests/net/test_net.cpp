// Extrusion network: output shapes, torch assembly == CPU assembly, shared planes, BCE, training,
// checkpoints and weight files. Uses the light preset to stay fast on 2 cores.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "core/common/atomic_file.h"
#include "core/net/extrusion_net.h"
#include "core/net/trainer.h"
#include "net_fixtures.h"

using namespace prismcad;
using namespace prismcad::testing;
namespace fs = std::filesystem;

namespace {
std::string temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("prismcad_test_net_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}
}  // namespace

TEST(ExtrusionNet, OutputShapesEveryHead) {
  auto net = ExtrusionNet::create(ExtrusionNetOptions::light(), 7);
  ASSERT_TRUE(net) << net.error().message;
  Sample s = tiny_batch()[1];
  std::vector<Orientation> orients = {all_orientations()[0], paper_orientations()[2]};
  auto res = net->evaluate(s.input_sdf, orients);
  ASSERT_TRUE(res) << res.error().message;
  ASSERT_EQ(res->size(), size_t(2 * 18));
  for (size_t i = 0; i < res->size(); ++i) {
    const HeadResult& h = (*res)[i];
    EXPECT_EQ(h.orientation, int(i / 18));
    EXPECT_EQ(h.recipe, int(i % 18));
    const int n = recipe_at(h.recipe).num_extrusions();
    EXPECT_EQ(h.phi.dims(), (std::array<int, 3>{64, 64, 64}));
    ASSERT_EQ(int(h.profiles.size()), n);
    ASSERT_EQ(int(h.starts.size()), n);
    ASSERT_EQ(int(h.ends.size()), n);
    for (int e = 0; e < n; ++e) {
      EXPECT_EQ(h.profiles[e].nu(), 128);
      EXPECT_EQ(h.profiles[e].nv(), 128);
      EXPECT_EQ(h.starts[e].size(), 64u);
      EXPECT_EQ(h.ends[e].size(), 64u);
    }
    EXPECT_GT(h.bce, 0.0f);
    EXPECT_GE(h.iou, 0.0f);
    EXPECT_LE(h.iou, 1.0f);
    // φ is the assembly of the returned profiles and arrays; bce and iou are those of φ vs the input
    if (i == 19 || i == 3) {
      Grid3f in = to_recipe_frame(s.input_sdf, orients[size_t(h.orientation)]);
      std::vector<float> t(in.size());
      size_t inter = 0, uni = 0;
      for (size_t k = 0; k < in.size(); ++k) {
        t[k] = in[k] < 0 ? 0.0f : 1.0f;
        inter += (in[k] < 0) && (h.phi[k] < 0);
        uni += (in[k] < 0) || (h.phi[k] < 0);
      }
      auto want = bce_with_logits(h.phi.values(), t);
      ASSERT_TRUE(want);
      EXPECT_NEAR(h.bce, *want, 1e-4 * *want);
      EXPECT_NEAR(h.iou, double(inter) / double(uni), 1e-6);
      auto cpu = assemble_phi(recipe_at(h.recipe), h.profiles, h.starts, h.ends);
      ASSERT_TRUE(cpu);
      float md = 0;
      for (size_t k = 0; k < cpu->size(); ++k) md = std::max(md, std::abs((*cpu)[k] - h.phi[k]));
      EXPECT_LT(md, 1e-4f);
    }
  }
  auto z = net->encode(s.input_sdf);
  ASSERT_TRUE(z);
  EXPECT_EQ(z->size(), 128u);
  EXPECT_FALSE(net->evaluate(Grid3f(32, 32, 32), orients));
}

TEST(ExtrusionNet, PaperConfigurationShapes) {
  auto net = ExtrusionNet::create(ExtrusionNetOptions::paper(), 1);
  ASSERT_TRUE(net) << net.error().message;
  EvaluateOptions eo;
  eo.heads = {6};  // G, three extrusions
  auto res = net->evaluate(tiny_batch()[0].input_sdf, {all_orientations()[0]}, eo);
  ASSERT_TRUE(res) << res.error().message;
  ASSERT_EQ(res->size(), 1u);
  EXPECT_EQ((*res)[0].profiles.size(), 3u);
  EXPECT_GT(net->parameter_count(), 10'000'000);
  auto light = ExtrusionNet::create(ExtrusionNetOptions::light(), 1);
  EXPECT_LT(light->parameter_count(), net->parameter_count() / 3);
}

TEST(ExtrusionNet, TorchAssemblyEqualsCpuAssembly) {
  std::mt19937 rng(3);
  std::normal_distribution<float> nd(0.0f, 2.0f);
  for (const Recipe& r : all_recipes()) {
    std::vector<Grid2f> prof;
    std::vector<std::vector<float>> s, e;
    for (int i = 0; i < r.num_extrusions(); ++i) {
      Grid2f g(128, 128);
      for (auto& v : g.values()) v = nd(rng);
      prof.push_back(g);
      std::vector<float> a(64), b(64);
      for (auto& v : a) v = nd(rng);
      for (auto& v : b) v = nd(rng);
      s.push_back(a);
      e.push_back(b);
    }
    for (float w : {1.0f / 9, 1.0f / 3}) {
      AssemblyOptions ao;
      ao.downsample_weight = w;
      auto cpu = assemble_phi(r, prof, s, e, ao);
      auto tor = assemble_phi_torch(r, prof, s, e, w);
      ASSERT_TRUE(cpu && tor) << r.id;
      float md = 0;
      for (size_t k = 0; k < cpu->size(); ++k) md = std::max(md, std::abs((*cpu)[k] - (*tor)[k]));
      EXPECT_LT(md, 1e-5f) << r.id;
    }
  }
}

TEST(ExtrusionNet, SharedPlanesCoincide) {
  auto net = ExtrusionNet::create(ExtrusionNetOptions::light(), 11);
  ASSERT_TRUE(net);
  EvaluateOptions eo;
  eo.keep_phi = false;
  eo.keep_profiles = false;
  auto res = net->evaluate(tiny_batch()[2].input_sdf, {all_orientations()[0]}, eo);
  ASSERT_TRUE(res);
  int checked = 0;
  for (const HeadResult& h : *res) {
    const Recipe& r = recipe_at(h.recipe);
    for (int i = 0; i < r.num_extrusions(); ++i) {
      for (int side = 0; side < 2; ++side) {
        const PlaneRef& ref = side == 0 ? r.extrusions[i].start : r.extrusions[i].end;
        const EnvelopeArraySpec& own = r.arrays[size_t(ref.array)];
        if (own.extrusion == i) continue;
        const auto& mine = side == 0 ? h.starts[i] : h.ends[i];
        const auto& theirs = own.side == PlaneSide::Start ? h.starts[own.extrusion] : h.ends[own.extrusion];
        for (int k = 0; k < 64; ++k) ASSERT_EQ(mine[k], ref.sign * theirs[k]) << r.id;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 18);
  // B: S1 = -E0, so both planes sit at the same zero crossing.
  const HeadResult& b = (*res)[1];
  for (int k = 0; k < 64; ++k) EXPECT_EQ(b.starts[1][k], -b.ends[0][k]);
}

TEST(ExtrusionNet, BceWithLogitsMatchesHandComputation) {
  std::vector<float> x = {0.0f, 2.0f, -1.0f, 3.5f};
  std::vector<float> y = {1.0f, 0.0f, 1.0f, 1.0f};
  double want = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    double s = 1.0 / (1.0 + std::exp(-double(x[i])));
    want += -(y[i] * std::log(s) + (1 - y[i]) * std::log(1 - s));
  }
  want /= double(x.size());
  auto got = bce_with_logits(x, y);
  ASSERT_TRUE(got);
  EXPECT_NEAR(*got, want, 1e-6);
  EXPECT_NEAR(*got, (std::log(2.0) + 2.126928 + 1.313262 + 0.029750) / 4, 1e-5);
  EXPECT_FALSE(bce_with_logits({1.0f}, {}));
}

TEST(ExtrusionTrainer, FewStepsLowerTheLoss) {
  TrainerOptions to;
  to.learning_rate = 1e-3;
  auto tr = ExtrusionTrainer::create(ExtrusionNetOptions::light(), to);
  ASSERT_TRUE(tr) << tr.error().message;
  auto batch = tiny_batch();
  auto before = tr->evaluate(batch);
  ASSERT_TRUE(before) << before.error().message;
  EXPECT_NEAR(before->total, before->vox + before->profile + before->start + before->end, 1e-5);
  for (int i = 0; i < 12; ++i) {
    ASSERT_TRUE(tr->train_step(batch));
  }
  auto after = tr->evaluate(batch);
  ASSERT_TRUE(after);
  EXPECT_LT(after->total, 0.9 * before->total) << before->total << " -> " << after->total;
  EXPECT_EQ(tr->step(), 12);
}

TEST(ExtrusionTrainer, LearningRateScheduleAndSetter) {
  // Constant without a decay start (or with one outside the run); a cosine from the start to the end.
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(500, 2e-4, 2e-5, 0, 1000), 2e-4);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(500, 2e-4, 2e-5, 1000, 1000), 2e-4);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(599, 2e-4, 2e-5, 600, 1000), 2e-4);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(600, 2e-4, 2e-5, 600, 1000), 2e-4);
  EXPECT_NEAR(scheduled_learning_rate(800, 2e-4, 2e-5, 600, 1000), 1.1e-4, 1e-12);  // half way
  EXPECT_NEAR(scheduled_learning_rate(700, 2e-4, 2e-5, 600, 1000), 2e-5 + 1.8e-4 * (0.5 + 0.5 * std::sqrt(0.5)), 1e-12);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(1000, 2e-4, 2e-5, 600, 1000), 2e-5);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(1200, 2e-4, 2e-5, 600, 1000), 2e-5);
  for (int64_t s = 600; s < 1000; ++s)
    EXPECT_LE(scheduled_learning_rate(s + 1, 2e-4, 2e-5, 600, 1000), scheduled_learning_rate(s, 2e-4, 2e-5, 600, 1000));

  // The setter reaches Adam: at rate 0 a step leaves the loss where it was, at 1e-3 it moves it.
  TrainerOptions to;
  to.learning_rate = 1e-3;
  auto tr = ExtrusionTrainer::create(ExtrusionNetOptions::light(), to);
  ASSERT_TRUE(tr) << tr.error().message;
  auto batch = tiny_batch();
  ASSERT_TRUE(tr->train_step(batch));
  auto before = tr->evaluate(batch);
  ASSERT_TRUE(before);
  tr->set_learning_rate(0.0);
  ASSERT_TRUE(tr->train_step(batch));
  auto frozen = tr->evaluate(batch);
  ASSERT_TRUE(frozen);
  EXPECT_NEAR(frozen->total, before->total, 1e-6 * before->total);
  tr->set_learning_rate(1e-3);
  ASSERT_TRUE(tr->train_step(batch));
  auto moved = tr->evaluate(batch);
  ASSERT_TRUE(moved);
  EXPECT_GT(std::abs(moved->total - before->total), 1e-4 * before->total);
}

TEST(ExtrusionTrainer, CheckpointResumeReproducesNextLoss) {
  std::string dir = temp_dir("ckpt");
  auto batch = tiny_batch();
  std::vector<Sample> b1(batch.begin(), batch.begin() + 2), b2(batch.begin() + 2, batch.end());
  auto tr = ExtrusionTrainer::create(ExtrusionNetOptions::light(), TrainerOptions{});
  ASSERT_TRUE(tr);
  ASSERT_TRUE(tr->train_step(b1));
  ASSERT_TRUE(tr->train_step(b2));
  const std::string ck = dir + "/ck.pt";
  ASSERT_TRUE(tr->save_checkpoint(ck, "3 17"));
  ASSERT_TRUE(tr->train_step(b1));
  auto next = tr->train_step(b2);
  ASSERT_TRUE(next);

  std::string state;
  auto re = ExtrusionTrainer::resume(ck, TrainerOptions{}, &state);
  ASSERT_TRUE(re) << re.error().message;
  EXPECT_EQ(state, "3 17");
  EXPECT_EQ(re->step(), 2);
  ASSERT_TRUE(re->train_step(b1));
  auto again = re->train_step(b2);
  ASSERT_TRUE(again);
  EXPECT_NEAR(again->total, next->total, 1e-5 * next->total);  // threaded reductions: not bitwise
  EXPECT_EQ(re->step(), 4);

  // Compact weights: fp16, no optimiser, load without it; outputs stay close.
  const std::string w = dir + "/w.pt";
  ASSERT_TRUE(re->net().save(w, true));
  auto loaded = ExtrusionNet::load(w);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_LT(fs::file_size(w), fs::file_size(ck) / 3);
  auto z0 = re->net().encode(batch[0].input_sdf);
  auto z1 = loaded->encode(batch[0].input_sdf);
  ASSERT_TRUE(z0 && z1);
  for (size_t i = 0; i < z0->size(); ++i) EXPECT_NEAR((*z0)[i], (*z1)[i], 2e-2 + 2e-2 * std::abs((*z0)[i]));
  std::string dummy;
  EXPECT_FALSE(ExtrusionTrainer::resume(w, TrainerOptions{}, &dummy));  // weights are not a checkpoint
  EXPECT_FALSE(ExtrusionNet::load(dir + "/missing.pt"));
  fs::remove_all(dir);
}

TEST(SampleDir, RoundTripAndSource) {
  std::string dir = temp_dir("samples");
  auto batch = tiny_batch();
  for (size_t i = 0; i < batch.size(); ++i)
    ASSERT_TRUE(write_sample_dir(dir + "/s" + std::to_string(i), batch[i], R"({"seed": 5})"));
  auto back = read_sample_dir(dir + "/s1");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->recipe, 1);
  EXPECT_EQ(back->input_sdf.values(), batch[1].input_sdf.values());
  EXPECT_EQ(back->target.values(), batch[1].target.values());
  EXPECT_EQ(back->profiles[1].values(), batch[1].profiles[1].values());
  EXPECT_EQ(back->ends[1], batch[1].ends[1]);
  auto src = SampleDirSource::open(dir, 9, true);
  ASSERT_TRUE(src) << src.error().message;
  EXPECT_EQ((*src)->size(), 4u);
  auto a = (*src)->next(3);
  ASSERT_TRUE(a);
  std::string st = (*src)->state();
  auto b = (*src)->next(3);
  ASSERT_TRUE((*src)->restore(st));
  auto c = (*src)->next(3);
  ASSERT_TRUE(b && c);
  for (int i = 0; i < 3; ++i) EXPECT_EQ((*b)[i].recipe, (*c)[i].recipe);
  EXPECT_FALSE(SampleDirSource::open(dir + "/none", 1, true));
  fs::remove_all(dir);
}

#ifdef PRISMCAD_TRAIN_BIN
TEST(TrainTool, TrainsValidatesCheckpointsAndResumes) {
  std::string dir = temp_dir("tool");
  auto batch = tiny_batch();
  for (size_t i = 0; i < batch.size(); ++i) ASSERT_TRUE(write_sample_dir(dir + "/data/s" + std::to_string(i), batch[i]));
  ASSERT_TRUE(write_sample_dir(dir + "/val/v0", batch[1]));
  const std::string base = std::string(PRISMCAD_TRAIN_BIN) + " 3d --data " + dir + "/data --val " + dir +
                           "/val --batch 2 --val-every 2 --checkpoint-every 2 --checkpoint " + dir + "/ck.pt --weights-out " +
                           dir + "/w.pt --log " + dir + "/log.csv --device cpu";
  ASSERT_EQ(std::system((base + " --steps 2 2>/dev/null").c_str()), 0);
  ASSERT_TRUE(fs::exists(dir + "/ck.pt"));
  ASSERT_EQ(std::system((base + " --steps 4 --resume 2>/dev/null").c_str()), 0);
  auto log = read_file_bytes(dir + "/log.csv");
  ASSERT_TRUE(log);
  EXPECT_NE(log->find("\n2,"), std::string::npos) << *log;
  EXPECT_NE(log->find("\n4,"), std::string::npos) << *log;
  std::string state;
  auto re = ExtrusionTrainer::resume(dir + "/ck.pt", TrainerOptions{}, &state);
  ASSERT_TRUE(re);
  EXPECT_EQ(re->step(), 4);
  EXPECT_TRUE(ExtrusionNet::load(dir + "/w.pt"));
  EXPECT_NE(std::system((std::string(PRISMCAD_TRAIN_BIN) + " 3d --bogus 2>/dev/null").c_str()), 0);

  // Fine-tuning: --init starts from saved weights (with lr 0 they come out unchanged) and a fresh step count.
  const std::string tune = std::string(PRISMCAD_TRAIN_BIN) + " 3d --data " + dir + "/data --batch 2 --val-every 0 " +
                           "--checkpoint " + dir + "/ck2.pt --weights-out " + dir + "/w2.pt --log " + dir +
                           "/log2.csv --device cpu --lr 0 --steps 1";
  ASSERT_EQ(std::system((tune + " --init " + dir + "/w.pt 2>/dev/null").c_str()), 0);
  auto tuned = ExtrusionTrainer::resume(dir + "/ck2.pt", TrainerOptions{}, &state);
  ASSERT_TRUE(tuned);
  EXPECT_EQ(tuned->step(), 1);
  auto w = ExtrusionNet::load(dir + "/w.pt");
  auto w2 = ExtrusionNet::load(dir + "/w2.pt");
  ASSERT_TRUE(w && w2);
  auto z = w->encode(batch[0].input_sdf);
  auto z2 = w2->encode(batch[0].input_sdf);
  ASSERT_TRUE(z && z2);
  EXPECT_EQ(*z, *z2);
  EXPECT_NE(std::system((tune + " --init " + dir + "/missing.pt 2>/dev/null").c_str()), 0);
  fs::remove_all(dir);
}
#endif
