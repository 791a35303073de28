// The variation flood: counts, uniqueness after normalising position and scale, validity of every
// variation (no self-intersection, no touching loops, parameters within range, constraints held), and
// the asset round trip.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/sketch/intersect.h"
#include "core/sketch/solver.h"
#include "core/sketch/variations.h"
#include "sketch_test_util.h"

using namespace prismcad;
using namespace prismcad::test;

namespace {
const TemplateLibrary& library() {
  static TemplateLibrary lib = *load_template_library(templates_dir());
  return lib;
}
double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 1e300;
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}
}  // namespace

TEST(Variations, FloodGivesUniqueValidVariationsWithinRange) {
  VariationOptions opt;
  for (const auto& tmpl : library().templates) {
    SCOPED_TRACE(tmpl.name);
    auto vars = generate_variations(tmpl, 12, opt);
    ASSERT_TRUE(vars.has_value()) << vars.error().message;
    ASSERT_FALSE(vars->empty());
    // Variation 0 is the template at its defaults.
    for (size_t i = 0; i < tmpl.dimensions.size(); ++i) EXPECT_DOUBLE_EQ((*vars)[0].parameters[i], tmpl.dimensions[i].value);
    std::vector<std::vector<double>> seen;
    for (const auto& v : *vars) {
      ASSERT_EQ(v.parameters.size(), tmpl.dimensions.size());
      for (size_t i = 0; i < v.parameters.size(); ++i) {
        EXPECT_GE(v.parameters[i], tmpl.dimensions[i].min);
        EXPECT_LE(v.parameters[i], tmpl.dimensions[i].max);
      }
      EXPECT_TRUE(check_profile(v.profile).has_value());
      for (const auto& loop : v.profile.loops) EXPECT_FALSE(loop_self_intersects(loop, 1e-9));
      auto d = normalized_descriptor(v.profile);
      for (const auto& o : seen) EXPECT_GT(max_diff(o, d), opt.duplicate_tolerance) << "duplicate of an earlier variation";
      seen.push_back(d);
      EXPECT_EQ(junction_signature(v.profile), junction_signature((*vars)[0].profile));
      // The stored geometry is the solve of the stored parameters.
      std::vector<std::pair<std::string, double>> values;
      for (size_t i = 0; i < v.parameters.size(); ++i) values.push_back({tmpl.dimensions[i].name, v.parameters[i]});
      auto s = instantiate_template(tmpl, values);
      ASSERT_TRUE(s.has_value()) << s.error().message;
      auto p = sketch_profile(*s);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(profile_area(*p), profile_area(v.profile), 1e-6 * std::max(1.0, profile_area(*p)));
    }
  }
}

TEST(Variations, CircleHasOneVariationAndRectangleMany) {
  const Sketch* circle = library().find("circle");
  const Sketch* rect = library().find("rectangle");
  ASSERT_TRUE(circle && rect);
  auto c = generate_variations(*circle, 30);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->size(), 1u);  // every diameter is the same shape up to scale
  auto r = generate_variations(*rect, 200);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->size(), 200u);
  // Two rectangles of one aspect ratio are duplicates: all aspect ratios differ.
  std::vector<double> ratios;
  for (const auto& v : *r) ratios.push_back(v.parameters[0] / v.parameters[1]);
  for (size_t i = 0; i < ratios.size(); ++i)
    for (size_t j = i + 1; j < ratios.size(); ++j) EXPECT_GT(std::fabs(ratios[i] - ratios[j]), 1e-9);
}

TEST(Variations, CountsFollowOptions) {
  VariationOptions opt;
  opt.default_count = 3;
  opt.counts["rectangle"] = 5;
  const auto& lib = library();
  for (size_t i = 0; i < lib.templates.size(); ++i) {
    int n = variation_count_for(lib, i, opt);
    if (lib.templates[i].name == "rectangle") EXPECT_EQ(n, 5);
    else if (lib.templates[i].name == "circle") EXPECT_EQ(n, 1);
    else EXPECT_EQ(n, 3);
  }
}

TEST(Variations, AssetRoundTrip) {
  const Sketch* t = library().find("keyhole");
  ASSERT_NE(t, nullptr);
  auto vars = generate_variations(*t, 5);
  ASSERT_TRUE(vars.has_value());
  VariationSet set;
  set.templates.push_back({t->name, t->family, {"diameter", "slot_width", "slot_length"}, {}, int(vars->size())});
  set.variations = *vars;
  std::string text = variations_to_text(set);
  auto back = variations_from_text(text, "memory");
  ASSERT_TRUE(back.has_value()) << back.error().message;
  ASSERT_EQ(back->variations.size(), vars->size());
  EXPECT_EQ(variations_to_text(*back), text);  // stable: values are stored rounded
  for (size_t i = 0; i < vars->size(); ++i)
    EXPECT_NEAR(profile_area(back->variations[i].profile), profile_area((*vars)[i].profile), 1e-4);
  const std::string path = ::testing::TempDir() + "/variations_test.json";
  ASSERT_TRUE(write_variations(path, set).has_value());
  auto f = read_variations(path);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->variations.size(), vars->size());
  std::remove(path.c_str());
}

TEST(Variations, BundledAssetIsValid) {
  auto set = read_variations(templates_dir() + "/variations.json");
  ASSERT_TRUE(set.has_value()) << set.error().message;
  const auto& lib = library();
  ASSERT_EQ(set->templates.size(), lib.templates.size());
  size_t total = 0;
  for (size_t i = 0; i < lib.templates.size(); ++i) {
    EXPECT_EQ(set->templates[i].name, lib.templates[i].name);
    EXPECT_LE(set->templates[i].count, variation_count_for(lib, i, {}));
    total += size_t(set->templates[i].count);
  }
  EXPECT_EQ(total, set->variations.size());
  for (const auto& v : set->variations) {
    const Sketch* t = lib.find(v.template_name);
    ASSERT_NE(t, nullptr);
    ASSERT_EQ(v.parameters.size(), t->dimensions.size());
    for (size_t i = 0; i < v.parameters.size(); ++i) {
      EXPECT_GE(v.parameters[i], t->dimensions[i].min - 1e-6);
      EXPECT_LE(v.parameters[i], t->dimensions[i].max + 1e-6);
    }
    EXPECT_TRUE(check_profile(v.profile).has_value()) << v.template_name << " " << v.index;
  }
}
