// The renderer against known answers: a sphere's perspective silhouette, overlay values
// to colour-map colours, and identical framing of a rig's expressions.
#include <gtest/gtest.h>

#include <cmath>

#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/render/face_renderer.h"
#include "blendmetric/render/gl_context.h"
#include "blendmetric/render/mesh_renderer.h"
#include "blendmetric/render/render_target.h"
#include "blendmetric/report/colormap.h"
#include "blendmetric/rig/sample_face.h"
#include "support/analytic_meshes.h"

namespace blendmetric::render {
namespace {

struct Mask {
  long area = 0;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};

Mask foreground(const Image& img) {
  Mask m;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.pixel(x, y)[3] < 128) continue;
      ++m.area;
      m.x0 = std::min(m.x0, x);
      m.y0 = std::min(m.y0, y);
      m.x1 = std::max(m.x1, x);
      m.y1 = std::max(m.y1, y);
    }
  }
  return m;
}

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override { context_ = create_offscreen_context(); }
  std::unique_ptr<GlContext> context_;
};

TEST_F(RendererTest, SphereSilhouetteMatchesPerspectiveProjection) {
  const double r = 1.0;
  Mesh sphere = testing::icosphere(r, 5);
  const int w = 400, h = 300;
  const float aspect = static_cast<float>(w) / h;
  const Camera cam = front_view(glm::vec3(-1), glm::vec3(1), aspect);
  MeshRenderer renderer;
  renderer.set_mesh(sphere);
  RenderTarget target(4);
  target.begin(w, h, {0, 0, 0, 0});
  renderer.draw(cam, aspect, DrawStyle{});
  target.resolve();
  const Mask m = foreground(target.read_pixels());

  // The cone tangent to a sphere at distance d has half-angle asin(r/d); its image is a
  // disc of radius tan(asin(r/d)) / tan(fov/2) half-heights.
  const double d = cam.distance;
  const double radius_px = std::tan(std::asin(r / d)) / std::tan(0.5 * cam.fov_y) * (h / 2.0);
  const double expected_area = M_PI * radius_px * radius_px;
  // The level-5 icosphere's outline is inscribed in the sphere's (edges of ~0.035 rad:
  // < 0.1% less area); pixel coverage along the rim adds the rest of the tolerance.
  EXPECT_NEAR(static_cast<double>(m.area), expected_area, 0.02 * expected_area);
  EXPECT_NEAR((m.x0 + m.x1 + 1) / 2.0, w / 2.0, 1.0);
  EXPECT_NEAR((m.y0 + m.y1 + 1) / 2.0, h / 2.0, 1.0);
  EXPECT_NEAR(m.x1 - m.x0 + 1, 2 * radius_px, 2.0);
  EXPECT_NEAR(m.y1 - m.y0 + 1, 2 * radius_px, 2.0);
}

// A square facing the camera, filling the view, every vertex carrying `value`.
Image flat_overlay(double value, const ScalarRange& range, ColorMapKind map) {
  Mesh quad;
  quad.vertices.resize(4, 3);
  quad.vertices << -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0;
  quad.polygon_offsets = {0, 4};
  quad.polygon_indices = {0, 1, 2, 3};
  triangulate_polygons(quad);
  MeshRenderer renderer;
  renderer.set_mesh(quad);
  renderer.set_scalars(Eigen::VectorXd::Constant(4, value));
  const Camera cam = front_view(glm::vec3(-0.5f, -0.5f, 0), glm::vec3(0.5f, 0.5f, 0), 1.0f);
  DrawStyle style;
  style.overlay = true;
  style.lit = false;
  style.range = range;
  style.colormap = map;
  RenderTarget target(1);
  target.begin(32, 32, {0, 0, 0, 1});
  renderer.draw(cam, 1.0f, style);
  target.resolve();
  return target.read_pixels();
}

void expect_colour(const Image& img, const Rgb& c, int tolerance) {
  const std::uint8_t* p = img.pixel(16, 16);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(p[k], c[static_cast<size_t>(k)], tolerance) << "channel " << k;
}

TEST_F(RendererTest, OverlayMapsValuesToColourMapColours) {
  const ScalarRange range{10.0, 20.0};
  // 256 texels, linearly filtered: within 2 levels of the analytic map.
  expect_colour(flat_overlay(10.0, range, ColorMapKind::kViridis), viridis(0.0), 2);
  expect_colour(flat_overlay(12.5, range, ColorMapKind::kViridis), viridis(0.25), 2);
  expect_colour(flat_overlay(20.0, range, ColorMapKind::kViridis), viridis(1.0), 2);
  expect_colour(flat_overlay(99.0, range, ColorMapKind::kViridis), viridis(1.0), 2);  // clamped
  expect_colour(flat_overlay(-5.0, range, ColorMapKind::kViridis), viridis(0.0), 2);
  // Signed fields: zero at the middle of a symmetric range takes the map's neutral centre.
  expect_colour(flat_overlay(0.0, {-3, 3}, ColorMapKind::kDiverging), diverging(0.5), 2);
  expect_colour(flat_overlay(-3.0, {-3, 3}, ColorMapKind::kDiverging), diverging(0.0), 2);
}

TEST_F(RendererTest, ExpressionsOfOneRigAreFramedIdentically) {
  const Rig rig = make_sample_face();
  FaceRenderOptions o;
  o.width = 256;
  o.height = 256;
  o.background = {0, 0, 0, 0};
  FaceRenderer renderer(rig, o, context_.get());
  const Image neutral = renderer.render(Eigen::VectorXd::Zero(rig.num_targets()));
  const glm::mat4 view_neutral = renderer.camera().view();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  w[rig.target_index("surprised")] = 1.0;  // the jaw drops: the silhouette changes below
  const Image surprised = renderer.render(w);
  EXPECT_EQ(view_neutral, renderer.camera().view());
  const Mask a = foreground(neutral), b = foreground(surprised);
  EXPECT_GT(a.area, 256 * 256 / 5);  // the head fills the frame
  EXPECT_EQ(a.y0, b.y0);             // the skull does not move
  EXPECT_NEAR(a.x0, b.x0, 1);
  EXPECT_NEAR(a.x1, b.x1, 1);
  EXPECT_NE(neutral.rgba, surprised.rgba);  // but the face does
  // The rig's extreme expressions stay inside the frame.
  EXPECT_GT(b.y0, 0);
  EXPECT_LT(b.y1, 255);
}

}  // namespace
}  // namespace blendmetric::render

namespace blendmetric::render {
namespace {

// Two squares side by side, left "skin" (2 triangles + a third polygon), right "paint".
Mesh two_materials(double paint_opacity) {
  Mesh m = parse_obj(
      "v -2 -1 0\nv 0 -1 0\nv 0 1 0\nv -2 1 0\nv 0.1 -1 0\nv 2 -1 0\nv 2 1 0\nv 0.1 1 0\nv -2 -2 "
      "0\n"
      "usemtl skin\nf 1 2 3 4\nf 9 2 1\nusemtl paint\nf 5 6 7 8\n",
      "two.obj");
  m.materials[1].color = std::array<double, 3>{0.9, 0.1, 0.1};
  m.materials[1].opacity = paint_opacity;
  return m;
}

TEST(MaterialLook, SkinTakesTheClayOthersTheirColourTransparentOnesAreNotDrawn) {
  const Mesh m = two_materials(1.0);
  MaterialLook look = material_look(m);
  ASSERT_EQ(look.vertex_color.size(), 27u);
  EXPECT_EQ(look.vertex_color[0], -1.0f);           // vertex 1: skin
  EXPECT_FLOAT_EQ(look.vertex_color[3 * 4], 0.9f);  // vertex 5: paint's red
  EXPECT_EQ(look.triangle_drawn, (std::vector<char>{1, 1, 1, 1, 1}));
  look = material_look(two_materials(0.2));
  EXPECT_EQ(look.triangle_drawn, (std::vector<char>{1, 1, 1, 0, 0}));
  EXPECT_EQ(look.polygon_drawn, (std::vector<char>{1, 1, 0}));
  Mesh plain = two_materials(1.0);
  plain.materials.clear();
  EXPECT_TRUE(material_look(plain).vertex_color.empty());
}

TEST_F(RendererTest, MaterialColoursAreDrawnAndTransparentOverlaysAreNot) {
  for (double opacity : {1.0, 0.0}) {
    MeshRenderer renderer;
    renderer.set_mesh(two_materials(opacity));
    const Camera cam = front_view(glm::vec3(-2, -1, 0), glm::vec3(2, 1, 0), 2.0f);
    RenderTarget target(1);
    target.begin(64, 32, {0, 0, 0, 0});
    renderer.draw(cam, 2.0f, DrawStyle{});
    target.resolve();
    const Image img = target.read_pixels();
    const std::uint8_t* skin = img.pixel(12, 16);
    const std::uint8_t* paint = img.pixel(52, 16);
    EXPECT_EQ(skin[3], 255);
    EXPECT_NEAR(skin[0] - skin[2], 0, 60);  // the clay: a warm grey, not red
    if (opacity > 0) {
      EXPECT_EQ(paint[3], 255);
      EXPECT_GT(paint[0], 2 * paint[1]);  // red
    } else {
      EXPECT_EQ(paint[3], 0);  // not drawn: the background shows
    }
  }
}

}  // namespace
}  // namespace blendmetric::render
