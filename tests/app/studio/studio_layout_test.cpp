// Blendmetric Studio's layout at 1280x720 and 1920x1080, on the sample face and on
// ICT-FaceKit when ../shared/ict-facekit is there: screenshots kept as PNGs in the test
// output (tests/screenshots/ of the build folder) and checked on measurable properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "blendmetric/render/image.h"
#include "blendmetric/studio/headless_host.h"

namespace fs = std::filesystem;

namespace blendmetric::studio {
namespace {

const fs::path kScreenshots = fs::path(BLENDMETRIC_TEST_OUTPUT_DIR) / "screenshots";
const fs::path kIct = fs::path(BLENDMETRIC_SOURCE_DIR) / ".." / "shared" / "ict-facekit";
const char* const kToolbar[] = {"overlay",   "auto range", "isolines", "wire", "landmarks",
                                "reference", "Front",      "Side",     "ortho"};

// The bounding box of the pixels inside `r` that differ from the views' background
// (0.16, 0.16, 0.18), below the caption line: the face's silhouette. Empty (x0 > x1)
// when there is none.
WidgetRect silhouette(const render::Image& image, const WidgetRect& r) {
  WidgetRect box{1e9f, 1e9f, -1e9f, -1e9f};
  for (int y = static_cast<int>(r.y0) + 24; y < static_cast<int>(r.y1); ++y) {
    for (int x = static_cast<int>(r.x0); x < static_cast<int>(r.x1); ++x) {
      const auto* p = image.pixel(x, y);
      if (std::abs(p[0] - 41) + std::abs(p[1] - 41) + std::abs(p[2] - 46) <= 30) continue;
      box = {std::min(box.x0, float(x)), std::min(box.y0, float(y)), std::max(box.x1, float(x + 1)),
             std::max(box.y1, float(y + 1))};
    }
  }
  return box;
}

bool overlap(const WidgetRect& a, const WidgetRect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

std::string describe(const WidgetRect& r) {
  return "[" + std::to_string(r.x0) + ", " + std::to_string(r.y0) + "]-[" + std::to_string(r.x1) +
         ", " + std::to_string(r.y1) + "]";
}

// A Studio on `rig` at w x h with the saliency overlay (so the colour bars show), the
// reference beside the current face, settled.
std::unique_ptr<HeadlessHost> settled(const std::string& rig, int w, int h) {
  StudioOptions o;
  o.rig = rig;
  o.overlay = "saliency";
  auto host = std::make_unique<HeadlessHost>(w, h, o);
  for (int i = 0; i < 3; ++i) host->frame();
  host->app().wait_for_work();
  host->frame();
  host->frame();
  return host;
}

void check_layout(const std::string& rig, const std::string& name, int w, int h) {
  SCOPED_TRACE(name + " at " + std::to_string(w) + "x" + std::to_string(h));
  auto host = settled(rig, w, h);
  fs::create_directories(kScreenshots);
  const render::Image shot = host->screenshot();
  render::write_png(
      (kScreenshots / (name + "-" + std::to_string(w) + "x" + std::to_string(h) + ".png")).string(),
      shot);
  StudioApp& app = host->app();
  const std::string reference = "reference: " + app.document().reference_label();
  const auto bar = app.widget("colorbar:" + reference);
  ASSERT_TRUE(bar);
  // Every toolbar widget inside the window and inside the viewport (left of its last strip).
  for (const char* item : kToolbar) {
    const auto r = app.widget(std::string("toolbar:") + item);
    ASSERT_TRUE(r) << item;
    EXPECT_GE(r->x0, 0) << item;
    EXPECT_GE(r->y0, 0) << item;
    EXPECT_LE(r->x1, bar->x1 + 1) << item << " " << describe(*r);
    EXPECT_LE(r->y1, h) << item;
  }
  for (const std::string& caption : {std::string("current"), reference}) {
    SCOPED_TRACE(caption);
    const auto view = app.widget("view:" + caption), colour_bar = app.widget("colorbar:" + caption);
    ASSERT_TRUE(view && colour_bar);
    const WidgetRect face = silhouette(shot, *view);
    ASSERT_LT(face.x0, face.x1) << "no face drawn";
    // The head whole across (ears) and at the top, with a margin; the colour bar off it.
    EXPECT_GE(face.x0, view->x0 + 3) << describe(face) << " in " << describe(*view);
    EXPECT_LE(face.x1, view->x1 - 3) << describe(face) << " in " << describe(*view);
    EXPECT_GE(face.y0, view->y0 + 25) << describe(face) << " in " << describe(*view);
    EXPECT_FALSE(overlap(face, *colour_bar))
        << describe(face) << " and bar " << describe(*colour_bar);
    EXPECT_LE(colour_bar->x1, w);
  }
}

TEST(StudioLayout, SampleFaceAt1280x720And1920x1080) {
  check_layout("sample-face", "sample-face", 1280, 720);
  check_layout("sample-face", "sample-face", 1920, 1080);
}

TEST(StudioLayout, IctFaceKitAt1280x720And1920x1080) {
  if (!fs::exists(kIct)) GTEST_SKIP() << kIct << " is not there";
  check_layout(kIct.string(), "ict-facekit", 1280, 720);
  check_layout(kIct.string(), "ict-facekit", 1920, 1080);
}

// The Metric and Expressions tabs at 1280x720, kept for looking at (the quality report,
// the non-zero feature weights, the matrix axes and the kept list).
TEST(StudioLayout, InspectorTabsAt1280x720) {
  auto host = settled("sample-face", 1280, 720);
  fs::create_directories(kScreenshots);
  const auto metric = host->app().widget("tab:Metric");
  ASSERT_TRUE(metric);
  host->click(metric->cx(), metric->cy());
  host->frame();
  render::write_png((kScreenshots / "metric-tab-1280x720.png").string(), host->screenshot());
  // Every weighted feature listed has its name in full before its bar (or above it).
  const LearnedMetric& m = host->app().metric();
  int listed = 0;
  for (int j = 0; j < m.num_features(); ++j) {
    const std::string& name = m.feature_names[static_cast<size_t>(j)];
    const auto text = host->app().widget("feature-name:" + name);
    const auto bar = host->app().widget("feature-bar:" + name);
    if (m.weights[j] == 0) {
      EXPECT_FALSE(text) << name << " has no weight and is not listed";
      continue;
    }
    if (!text) continue;  // beyond the top 20
    ++listed;
    ASSERT_TRUE(bar) << name;
    EXPECT_TRUE(text->x1 <= bar->x0 || text->y1 <= bar->y0) << name << " runs into its bar";
  }
  EXPECT_GT(listed, 0);
  const fs::path csv = kScreenshots / "layout-expressions.csv";
  {
    std::ofstream(csv)
        << "id,happy,angry,sad,surprised,bored\nneutral,0,0,0,0,0\nhappy,1,0,0,0,0\nsad,0,0,1,0,0\n"
           "surprised,0,0,0,1,0\nhalf-happy,0.5,0,0,0,0\n";
  }
  host->app().load_expressions(csv.string());
  host->app().wait_for_work();
  host->app().set_prune_threshold(0.5 * host->app().matrices().perceptual.maxCoeff());
  const auto tab = host->app().widget("tab:Expressions");
  ASSERT_TRUE(tab);
  host->click(tab->cx(), tab->cy());
  host->frame();
  host->frame();
  render::write_png((kScreenshots / "expressions-tab-1280x720.png").string(), host->screenshot());
  ASSERT_TRUE(host->app().prune());
  EXPECT_LT(host->app().prune()->kept.size(), 5u);
}

}  // namespace
}  // namespace blendmetric::studio
