// Render tests: PNG io and image compare (no GL), and with a headless context (the flavour this test
// binary links: EGL in test_render, OSMesa in test_render_osmesa) FBO clear, mesh drawing and readback.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "render/axes.h"
#include "render/camera.h"
#include "render/framebuffer.h"
#include "render/gl.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/mesh_renderer.h"
#include "render/thumbnail.h"

using namespace prismcad;
using namespace prismcad::render;

namespace {

Image gradient(int w, int h) {
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &img.rgba[(size_t(y) * w + x) * 4];
      p[0] = uint8_t(x * 255 / (w - 1)); p[1] = uint8_t(y * 255 / (h - 1)); p[2] = 77; p[3] = 255;
    }
  return img;
}

std::string tmp_png(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string("pc_render_") + name + ".png")).string();
}

std::unique_ptr<GlContext> headless_context(int w, int h) {
  for (const auto& b : compiled_backends()) {
    if (b == "glfw") continue;
    ContextOptions o;
    o.width = w;
    o.height = h;
    auto c = create_context(b, o);
    if (c) return std::move(*c);
  }
  return nullptr;
}

}  // namespace

TEST(Image, PngRoundTripIsExact) {
  Image a = gradient(37, 21);
  std::string p = tmp_png("roundtrip");
  ASSERT_TRUE(write_png(p, a));
  auto b = read_png(p);
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->width, 37);
  EXPECT_EQ(b->height, 21);
  EXPECT_EQ(b->rgba, a.rgba);
  std::filesystem::remove(p);
}

TEST(Image, ReadPngErrorsNameTheFile) {
  std::string p = tmp_png("garbage");
  {
    FILE* f = std::fopen(p.c_str(), "wb");
    std::fputs("not a png at all", f);
    std::fclose(f);
  }
  auto r = read_png(p);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(p), std::string::npos);
  EXPECT_FALSE(read_png(p + ".missing"));
  std::filesystem::remove(p);
}

TEST(Image, CompareHonoursToleranceAndMarksDiff) {
  Image a = gradient(20, 10), b = a;
  auto same = compare_images(a, b);
  EXPECT_TRUE(same.match);
  EXPECT_EQ(same.bad_pixels, 0u);
  b.rgba[(3 * 20 + 4) * 4 + 1] += 2;  // within tolerance 2
  EXPECT_TRUE(compare_images(b, a).match);
  b.rgba[(5 * 20 + 7) * 4 + 0] = uint8_t(a.rgba[(5 * 20 + 7) * 4] + 40);
  CompareOptions strict;
  strict.max_bad_fraction = 0;
  auto r = compare_images(b, a, strict);
  EXPECT_FALSE(r.match);
  EXPECT_EQ(r.bad_pixels, 1u);
  EXPECT_EQ(r.max_channel_delta, 40);
  const uint8_t* d = &r.diff.rgba[(5 * 20 + 7) * 4];
  EXPECT_EQ(d[0], 255);
  EXPECT_EQ(d[1], 0);
  EXPECT_FALSE(compare_images(gradient(20, 11), a).same_size);
}

TEST(Image, FlipRows) {
  Image a = gradient(3, 4), b = a;
  flip_rows(b);
  EXPECT_EQ(b.rgba[0 * 4 + 1], a.rgba[(3 * 3) * 4 + 1]);
  flip_rows(b);
  EXPECT_EQ(a.rgba, b.rgba);
}

TEST(Axes, IsoViewShowsZUp) {
  OrbitCamera cam;
  cam.set_view(-0.785398, 0.6155);
  auto g = axes_gizmo(cam.view());
  for (const auto& a : g)
    if (a.axis == 2) {
      EXPECT_NEAR(a.dx, 0.0, 1e-5);
      EXPECT_LT(a.dy, -0.5);  // up on screen
    }
}

TEST(Context, UnknownBackendIsAnError) {
  auto c = create_context("vulkan");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("vulkan"), std::string::npos);
}

TEST(Context, HeadlessFramebufferDrawAndReadBack) {
  auto ctx = headless_context(64, 48);
  if (!ctx) GTEST_SKIP() << "no headless GL backend works here";
  Framebuffer fb;
  ASSERT_TRUE(fb.resize(64, 48));
  fb.bind();
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // A triangle in front of the camera covers the centre.
  TriMesh m;
  m.vertices = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  MeshRenderer r;
  ASSERT_TRUE(r.init());
  r.upload(m);
  glEnable(GL_DEPTH_TEST);
  Mat4 view = look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0});
  r.draw(view, perspective(0.8, 64.0 / 48.0, 0.1, 10), DrawStyle{});
  Image img = fb.read_rgba();
  Framebuffer::unbind();
  ASSERT_EQ(img.width, 64);
  const uint8_t* corner = &img.rgba[0];
  EXPECT_EQ(corner[0], 255);
  EXPECT_EQ(corner[1], 0);
  const uint8_t* centre = &img.rgba[(size_t(24) * 64 + 32) * 4];
  EXPECT_LT(centre[0], 255);
  EXPECT_GT(centre[2], 50);  // shaded blue-grey
  // Repeatable: a second draw gives the same pixels.
  fb.bind();
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  r.draw(view, perspective(0.8, 64.0 / 48.0, 0.1, 10), DrawStyle{});
  EXPECT_EQ(fb.read_rgba().rgba, img.rgba);
  Framebuffer::unbind();
}

TEST(Context, ThumbnailFramesTheMeshAndRestoresBinding) {
  auto ctx = headless_context(32, 32);
  if (!ctx) GTEST_SKIP() << "no headless GL backend works here";
  // A unit cube far from the origin: fitting must bring it into view.
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({100.0 + (i & 1), 50.0 + ((i >> 1) & 1), 7.0 + ((i >> 2) & 1)});
  int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  MeshRenderer r;
  ASSERT_TRUE(r.init());
  Framebuffer outer;
  ASSERT_TRUE(outer.resize(16, 16));
  outer.bind();
  Thumbnail th;
  ThumbnailOptions o;
  o.size = 64;
  ASSERT_TRUE(th.render(r, m, o));
  GLint bound = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &bound);
  EXPECT_NE(bound, 0);  // the caller's framebuffer is bound again
  Image img = th.read();
  ASSERT_EQ(img.width, 64);
  auto px = [&](int x, int y) { return &img.rgba[(size_t(y) * 64 + x) * 4]; };
  int bg = int(o.background[0] * 255 + 0.5f);
  EXPECT_NEAR(px(0, 0)[0], bg, 1);                // corner: background
  EXPECT_GT(std::abs(int(px(32, 32)[2]) - int(o.background[2] * 255)), 30);  // centre: the cube
  Thumbnail empty;
  ASSERT_TRUE(empty.render(r, TriMesh{}, o));
  EXPECT_NEAR(empty.read().rgba[(32 * 64 + 32) * 4], bg, 1);
  Framebuffer::unbind();
}

TEST(Context, VertexColorsReplaceTheStyleColour) {
  auto ctx = headless_context(32, 32);
  if (!ctx) GTEST_SKIP() << "no headless GL backend works here";
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (auto& t : f) m.triangles.push_back({t[0], t[1], t[2]});
  MeshRenderer r;
  ASSERT_TRUE(r.init());
  std::vector<std::array<float, 3>> red(m.vertices.size(), {1.0f, 0.0f, 0.0f});
  ThumbnailOptions o;
  o.size = 32;
  o.style.color = {0.0f, 0.0f, 1.0f, 1.0f};  // blue unless the vertex colours are used
  // Thumbnail uploads the mesh itself (without colours), so draw by hand.
  Framebuffer fb;
  ASSERT_TRUE(fb.resize(32, 32));
  OrbitCamera cam;
  cam.set_view(o.yaw, o.pitch);
  cam.fit(mesh_bounds(m));
  auto centre = [&](bool vc) {
    fb.bind();
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    DrawStyle s = o.style;
    s.vertex_colors = vc;
    r.draw(cam.view(), cam.projection(1.0), s);
    glDisable(GL_DEPTH_TEST);
    Image img = fb.read_rgba();
    Framebuffer::unbind();
    const uint8_t* p = &img.rgba[(16 * 32 + 16) * 4];
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  r.upload(m, &red);
  auto a = centre(true), b = centre(false);
  EXPECT_GT(a[0], a[2] + 40);  // red
  EXPECT_GT(b[2], b[0] + 40);  // blue
}
