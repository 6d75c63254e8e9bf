// Blendmetric Studio driven headlessly: Dear ImGui over OSMesa with synthetic input, checked
// on the app's state and on rendered pixels.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "app/studio/studio_fixture.h"
#include "blendmetric/experiment/responses.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "blendmetric/studio/headless_host.h"
#include "blendmetric/studio/session.h"
#include "support/cli_runner.h"

namespace blendmetric::studio {
namespace {

using testing::TempDir;
constexpr auto options_in = testing::studio_options_in;

// A Studio on the sample face with four expressions (n, h, s, u) loaded and their
// matrices computed.
std::unique_ptr<HeadlessHost> studio_with_expressions(const TempDir& dir) {
  testing::write_text(
      dir / "e.csv",
      "id,happy,angry,sad,surprised,bored\nn,0,0,0,0,0\nh,1,0,0,0,0\ns,0,0,1,0,0\nu,0,0,0,1,0\n");
  StudioOptions o = options_in(dir);
  o.expressions = (dir / "e.csv").string();
  auto host = std::make_unique<HeadlessHost>(1280, 800, o);
  host->frame();
  host->app().wait_for_work();
  return host;
}

long differing_pixels(const render::Image& a, const render::Image& b, const WidgetRect& r) {
  long n = 0;
  for (int y = static_cast<int>(r.y0); y < static_cast<int>(r.y1); ++y) {
    for (int x = static_cast<int>(r.x0); x < static_cast<int>(r.x1); ++x) {
      const auto* p = a.pixel(x, y);
      const auto* q = b.pixel(x, y);
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 24) ++n;
    }
  }
  return n;
}

TEST(StudioUi, DraggingASliderChangesWeightsDistancesAndPixels) {
  TempDir dir;
  HeadlessHost host(1280, 800, options_in(dir));
  host.frame();
  host.frame();
  const auto slider = host.app().widget("slider:surprised");
  const auto view = host.app().widget("view:current");
  ASSERT_TRUE(slider && view);
  const render::Image before = host.screenshot();
  EXPECT_EQ(host.app().distances().perceptual, 0.0);
  // Drag from the left end to 70% of the slider.
  host.drag(slider->x0 + 2, slider->cy(), slider->x0 + 0.7f * (slider->x1 - slider->x0),
            slider->cy());
  host.frame();
  const double w = host.app().editor().values()[host.app().rig().target_index("surprised")];
  EXPECT_GT(w, 0.5);
  EXPECT_LT(w, 0.85);
  EXPECT_GT(host.app().distances().perceptual, 0.0);
  EXPECT_GT(host.app().distances().euclidean, 0.0);
  EXPECT_NEAR(host.app().distances().parametric, w, 1e-6);  // reference: neutral
  const render::Image after = host.screenshot();
  EXPECT_GT(differing_pixels(before, after, *view), 500);  // the jaw dropped on screen
  // The drag is one undo step.
  host.app().editor().undo();
  EXPECT_EQ(host.app().editor().values().sum(), 0.0);
}

TEST(StudioUi, PinReferenceButtonAndSensitivities) {
  TempDir dir;
  StudioOptions o = options_in(dir);
  o.weights = "0.5,0,0,0,0";
  HeadlessHost host(1280, 800, o);
  host.frame();
  host.frame();
  EXPECT_GT(host.app().distances().perceptual, 0.0);
  const auto pin = host.app().widget("button:pin");
  ASSERT_TRUE(pin);
  host.click(pin->cx(), pin->cy());
  host.frame();
  EXPECT_NEAR(host.app().distances().perceptual, 0.0, 1e-12);
  EXPECT_EQ(host.app().reference_weights()[0], 0.5);
  host.app().wait_for_work();
  const auto s = host.app().sensitivities();
  ASSERT_EQ(s.size(), 5u);
  for (double v : s) EXPECT_TRUE(std::isfinite(v));
  // At the reference the distance is at its minimum 0 and every weight is below 0.98, so
  // every (forward) difference quotient is >= 0; and some weight matters.
  for (double v : s) EXPECT_GE(v, 0.0);
  EXPECT_GT(*std::max_element(s.begin(), s.end(),
                              [](double a, double b) { return std::abs(a) < std::abs(b); }),
            0.0);
}

TEST(StudioUi, MatrixCellClickLoadsThePair) {
  TempDir dir;
  auto hosted = studio_with_expressions(dir);
  HeadlessHost& host = *hosted;
  ASSERT_EQ(host.app().matrices().perceptual.rows(), 4);
  // Checked below against the live distance, which computes each face's features anew.
  const Eigen::MatrixXd& P = host.app().matrices().perceptual;
  // Open the Expressions tab, then click cell (reference h = row 1, other u = column 3).
  host.frame();  // laid out without the progress bar
  const auto tab = host.app().widget("tab:Expressions");
  ASSERT_TRUE(tab);
  host.click(tab->cx(), tab->cy());
  host.frame();
  const auto m = host.app().widget("matrix");
  ASSERT_TRUE(m);
  const float cell = (m->x1 - m->x0) / 4;
  host.click(m->x0 + 3.5f * cell, m->y0 + 1.5f * cell);
  host.frame();
  EXPECT_EQ(host.app().reference_weights()[0], 1.0);  // h
  EXPECT_EQ(host.app().editor().values()[3], 1.0);    // u
  EXPECT_NEAR(host.app().distances().perceptual, P(1, 3), 1e-9);
  // Pruning shown on the matrix: a threshold at the largest distance keeps one face, a
  // threshold below the smallest off-diagonal one keeps all four.
  host.app().set_prune_threshold(P.maxCoeff());
  host.frame();
  ASSERT_TRUE(host.app().prune());
  EXPECT_EQ(host.app().prune()->kept.size(), 1u);
  double smallest = INFINITY;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (i != j) smallest = std::min(smallest, 0.5 * (P(i, j) + P(j, i)));
  host.app().set_prune_threshold(0.5 * smallest);
  host.frame();
  EXPECT_EQ(host.app().prune()->kept.size(), 4u);
}

TEST(StudioUi, JudgeModeAppendsDurableResponsesByKey) {
  TempDir dir;
  auto hosted = studio_with_expressions(dir);
  HeadlessHost& host = *hosted;
  const auto responses = dir / "responses.csv";
  host.app().start_judging("", responses.string(), 3);
  ASSERT_TRUE(host.app().judge_session());
  host.frame();
  host.key_press(GLFW_KEY_LEFT);
  host.frame();
  host.frame();
  // The first answer is on disk before the second question is answered.
  std::vector<Response> r = read_responses(responses);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].choice, 'a');
  EXPECT_EQ(r[0].worker, "local");
  EXPECT_TRUE(std::isfinite(r[0].rt_ms));
  host.key_press(GLFW_KEY_RIGHT);
  host.frame();
  host.frame();
  const auto c = host.app().widget("button:judge-c");
  ASSERT_TRUE(c);
  host.click(c->cx(), c->cy());
  r = read_responses(responses);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[1].choice, 'c');
  EXPECT_EQ(r[2].choice, 'c');
  EXPECT_EQ(host.app().judge_session()->current(), nullptr);
}

// A set loaded while judging (a file dropped on the window) changes neither the faces
// shown nor what the recorded ids mean: the answers name the set judging started with.
TEST(StudioUi, JudgingKeepsItsExpressionSetWhenAnotherIsLoaded) {
  TempDir dir;
  auto hosted = studio_with_expressions(dir);
  HeadlessHost& host = *hosted;
  const auto responses = dir / "responses.csv";
  host.app().start_judging("", responses.string(), 2);
  ASSERT_TRUE(host.app().judge_session());
  host.frame();
  testing::write_text(dir / "other.csv",
                      "id,happy,angry,sad,surprised,bored\nx,0,1,0,0,0\n"
                      "y,0,0,0,0,1\nz,0.5,0,0,0,0.5\n");
  host.app().open((dir / "other.csv").string());
  host.frame();
  ASSERT_EQ(host.app().document().expressions().set.size(), 3);
  for (int k : {GLFW_KEY_LEFT, GLFW_KEY_RIGHT}) {
    host.key_press(k);
    host.frame();
    host.frame();
  }
  const std::vector<Response> r = read_responses(responses);
  ASSERT_EQ(r.size(), 2u);
  const std::set<std::string> first = {"n", "h", "s", "u"};
  for (const Response& x : r) {
    EXPECT_TRUE(first.count(x.ref) && first.count(x.a) && first.count(x.c))
        << x.ref << " " << x.a << " " << x.c;
  }
}

TEST(StudioUi, SessionIsSavedAndRestored) {
  TempDir dir;
  {
    HeadlessHost host(1024, 700, options_in(dir));
    host.frame();
    host.app().editor().set(1, 0.4);
    host.app().overlay().field = OverlayField::kMeanCurvature;
    host.frame();
  }  // closing saves
  ASSERT_TRUE(std::filesystem::exists(dir / "session.json"));
  HeadlessHost again(1024, 700, options_in(dir));
  again.frame();
  EXPECT_DOUBLE_EQ(again.app().editor().values()[1], 0.4);
  EXPECT_EQ(again.app().overlay().field, OverlayField::kMeanCurvature);
  // A corrupt session does not stop the Studio: it starts fresh and says why.
  testing::write_text(dir / "bad.json", "{not json");
  StudioOptions o;
  o.session_path = dir / "bad.json";
  {
    HeadlessHost fresh(1024, 700, o);
    fresh.frame();
    EXPECT_NE(fresh.app().status().find("bad.json"), std::string::npos);
  }  // closing saves a new session
  // ... and the unreadable one is kept beside it, not overwritten.
  EXPECT_EQ(testing::read_text(dir / "bad.json.unreadable-1"), "{not json");
  EXPECT_TRUE(std::filesystem::exists(dir / "bad.json"));
}

TEST(StudioUi, ScreenshotCommandWritesTheWholeUi) {
  TempDir dir;
  const auto png = dir / "ui.png";
  const std::string cmd = std::string(BLENDMETRIC_STUDIO) + " --screenshot " + png.string() +
                          " --size 1024x640 --weights 0,0.8,0,0,0 --overlay k_mean > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 20000u);
}

}  // namespace
}  // namespace blendmetric::studio

namespace blendmetric::studio {
namespace {

TEST(StudioUi, FitButtonRecoversAReferenceOfTheRig) {
  TempDir dir;
  StudioOptions o = options_in(dir);
  o.weights = "0.3,0,0.4,0,0";
  HeadlessHost host(1280, 800, o);
  host.frame();
  host.app().pin_reference();  // the reference: an expression the rig can make
  host.app().editor().reset_all();
  host.frame();
  EXPECT_GT(host.app().distances().perceptual, 0.0);
  EXPECT_NE(host.app().metric_label().find("AI-observer panel"), std::string::npos);
  // The button is found once the background work (sensitivities) is done and drawn, so
  // the layout cannot move under the click.
  host.app().wait_for_work();
  host.frame();
  const auto fit = host.app().widget("button:fit");
  ASSERT_TRUE(fit);
  host.click(fit->cx(), fit->cy());
  host.app().wait_for_work();
  host.frame();
  ASSERT_TRUE(host.app().fit_result()) << "status: " << host.app().status();
  const auto& r = *host.app().fit_result();
  EXPECT_LE(r.perceptual.distance, 1e-3);
  EXPECT_LT(r.perceptual.distance, r.perceptual.distance_before);
  EXPECT_NEAR(host.app().distances().perceptual, r.perceptual.distance, 1e-9);
  EXPECT_NEAR(r.geometric.weights[0], 0.3, 1e-6);  // the geometric fit of an exact blend is exact
  EXPECT_NEAR(r.geometric.weights[2], 0.4, 1e-6);
  // The fit is one undoable step back to the zero weights.
  host.app().editor().undo();
  EXPECT_EQ(host.app().editor().values().sum(), 0.0);
}

}  // namespace
}  // namespace blendmetric::studio

namespace blendmetric::studio {
namespace {

// Opening a rig replaces the document: what pointed into the old rig (its job, matrices,
// judge session and fit) goes with it, even while its job runs.
TEST(StudioUi, OpeningARigReplacesTheDocumentWithWhatPointedIntoIt) {
  TempDir dir;
  auto hosted = studio_with_expressions(dir);
  HeadlessHost& host = *hosted;
  host.app().start_judging("", (dir / "responses.csv").string(), 3);
  ASSERT_TRUE(host.app().judge_session());
  host.app().pin_reference();
  host.app().fit_to_reference();
  ASSERT_TRUE(host.app().busy());
  const std::uint64_t before = host.app().document().id();
  host.app().open_rig("sample-face");
  EXPECT_NE(host.app().document().id(), before);
  EXPECT_FALSE(host.app().busy());
  EXPECT_EQ(host.app().matrices().set.size(), 0);
  EXPECT_EQ(host.app().judge_session(), nullptr);
  EXPECT_FALSE(host.app().fit_result());
  host.frame();
  host.frame();
  EXPECT_EQ(host.app().distances().perceptual, 0.0);
  EXPECT_TRUE(host.app().widget("slider:happy"));
}

}  // namespace
}  // namespace blendmetric::studio

namespace blendmetric::studio {
namespace {

// --identity opens another ICT-FaceKit person, which the session keeps with its rig: the
// next start shows the same person, and another rig given on the command line does not
// inherit it.
TEST(StudioUi, IdentityIsTheSessionsPersonUntilAnotherRigIsGiven) {
  const auto ict = testing::ict_facekit_path();
  if (ict.empty()) GTEST_SKIP() << "ICT-FaceKit not found";
  testing::TempDir dir;
  const std::vector<double> c = {1.0, -0.5, 0.25};
  RigLoadOptions person;
  person.identity = c;
  const Positions expected = load_rig(ict, person).neutral.vertices;
  {
    StudioOptions o = testing::studio_options_in(dir);
    o.rig = ict.string();
    o.identity = c;
    HeadlessHost host(800, 600, o);
    host.frame();
    EXPECT_EQ(host.app().rig().neutral.vertices, expected);
    EXPECT_NE(host.app().status().find("identity 1,-0.5,0.25"), std::string::npos)
        << host.app().status();
  }
  {
    HeadlessHost again(800, 600, testing::studio_options_in(dir));
    again.frame();
    EXPECT_EQ(again.app().rig().neutral.vertices, expected);
  }
  StudioOptions other = testing::studio_options_in(dir);
  other.rig = "sample-face";
  HeadlessHost host(800, 600, other);
  host.frame();
  EXPECT_EQ(host.app().rig().name, "sample-face");
}

// A session names its files by absolute path: it opens them again from another working
// directory, and its weights come back when the command line names its rig by another
// spelling of the same folder (relative, with a trailing slash).
TEST(StudioUi, SessionFindsItsRigFromAnyFolderWhateverItsSpelling) {
  namespace fs = std::filesystem;
  testing::TempDir dir;
  save_rig(make_sample_face(), dir / "face");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  {
    StudioOptions o = testing::studio_options_in(dir);
    o.rig = "face";
    HeadlessHost host(800, 600, o);
    host.frame();
    host.app().editor().set(2, 0.35);
    host.frame();
  }
  fs::current_path(fs::temp_directory_path());
  {
    HeadlessHost again(800, 600, testing::studio_options_in(dir));
    again.frame();
    EXPECT_EQ(again.app().status().find("instead"), std::string::npos) << again.app().status();
    EXPECT_DOUBLE_EQ(again.app().editor().values()[2], 0.35);
  }
  EXPECT_EQ(load_session(dir / "session.json").rig, fs::weakly_canonical(dir / "face").string());
  fs::current_path(dir.path());
  {
    StudioOptions o = testing::studio_options_in(dir);
    o.rig = "./face/";
    HeadlessHost again(800, 600, o);
    again.frame();
    EXPECT_DOUBLE_EQ(again.app().editor().values()[2], 0.35);
  }
  fs::current_path(cwd);
}

// On a rig without identity modes --identity is refused in the status line, and the
// Studio still opens (on the sample face), saying so.
TEST(StudioUi, IdentityForARigWithoutIdentityModesIsRefusedVisibly) {
  testing::TempDir dir;
  StudioOptions o = testing::studio_options_in(dir);
  o.rig = "sample-face";
  o.identity = std::vector<double>{1.0};
  HeadlessHost host(800, 600, o);
  host.frame();
  const std::string status = host.app().status();
  EXPECT_NE(status.find("ICT-FaceKit"), std::string::npos) << status;
  EXPECT_NE(status.find("opened the sample face instead"), std::string::npos) << status;
  EXPECT_TRUE(host.app().rig().neutral.num_vertices() > 0);
  // An OBJ opened as a rig has no identity modes either.
  save_rig(make_sample_face(), dir / "face");
  o.rig = (dir / "face" / "neutral.obj").string();
  HeadlessHost obj(800, 600, o);
  obj.frame();
  EXPECT_NE(obj.app().status().find("ICT-FaceKit"), std::string::npos) << obj.app().status();
}

}  // namespace
}  // namespace blendmetric::studio
