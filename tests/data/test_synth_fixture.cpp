// Loop libraries shared by the synthetic-data tests: one from exact geometry, and the shipped asset.
#include <gtest/gtest.h>

#include <cmath>

#include "core/data/synth_loops.h"

namespace prismcad::test {

// Loops from exact geometry: rectangles of three aspects, a circle, an L and a slot.
std::shared_ptr<const LoopLibrary> exact_library() {
  auto rect = [](double w, double h) {
    Loop2 l = {Curve2::line({0, 0}, {w, 0}), Curve2::line({w, 0}, {w, h}), Curve2::line({w, h}, {0, h}),
               Curve2::line({0, h}, {0, 0})};
    return l;
  };
  Loop2 lshape = {Curve2::line({0, 0}, {30, 0}), Curve2::line({30, 0}, {30, 10}), Curve2::line({30, 10}, {10, 10}),
                  Curve2::line({10, 10}, {10, 30}), Curve2::line({10, 30}, {0, 30}), Curve2::line({0, 30}, {0, 0})};
  const double a = 10, r = 5;
  Loop2 slot = {Curve2::line({-a, -r}, {a, -r}), Curve2::arc({a, 0}, r, -M_PI / 2, M_PI),
                Curve2::line({a, r}, {-a, r}), Curve2::arc({-a, 0}, r, M_PI / 2, M_PI)};
  VariationSet set;
  set.templates = {{"rectangle", "rectangle", {}, {}, 3}, {"circle", "circle", {}, {}, 1},
                   {"l_shape", "l_shape", {}, {}, 1},     {"slot", "slot", {}, {}, 1}};
  auto add = [&](const std::string& t, int i, Loop2 l) {
    SketchVariation v;
    v.template_name = t;
    v.index = i;
    v.profile.loops.push_back(std::move(l));
    set.variations.push_back(v);
  };
  add("rectangle", 0, rect(40, 20));
  add("rectangle", 1, rect(30, 30));
  add("rectangle", 2, rect(50, 12));
  add("circle", 0, {Curve2::circle({0, 0}, 10)});
  add("l_shape", 0, lshape);
  add("slot", 0, slot);
  auto lib = LoopLibrary::from_variations(set);
  EXPECT_TRUE(bool(lib)) << (lib ? "" : lib.error().message);
  return *lib;
}

std::shared_ptr<const LoopLibrary> asset_library() {
  static auto lib = [] {
    auto l = LoopLibrary::load(PRISMCAD_ASSETS_DIR);
    EXPECT_TRUE(bool(l)) << (l ? "" : l.error().message);
    return l ? *l : exact_library();
  }();
  return lib;
}

}  // namespace prismcad::test
