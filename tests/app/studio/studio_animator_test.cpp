// What animators coming from Blender or Maya expect of the Studio, driven headlessly:
// fitting part of the face (locks per target and per group, fit ranges), exporting the
// mix, camera presets, Shift for fine drags, filters opening groups, and the session
// keeping locks, ranges and Mirror L/R.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <cmath>

#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "blendmetric/studio/headless_host.h"
#include "blendmetric/studio/target_limits.h"
#include "support/cli_runner.h"
#include "support/gltf_files.h"

namespace blendmetric::studio {
namespace {

using testing::TempDir;

// The sample face with ARKit-like names in four groups (mouth: 2 targets, brow, eye,
// jaw), as a .glb rig: happy, angry, sad, surprised, bored.
std::string grouped_rig(const TempDir& dir) {
  Rig rig = make_sample_face();
  rig.target_names = {"mouthSmile", "browDown", "mouthFrown", "jawOpen", "eyeBlink"};
  const std::string path = (dir / "grouped.glb").string();
  testing::write_text(path, testing::write_rig_glb(rig).bytes);
  return path;
}

StudioOptions on(const std::string& rig, const TempDir& dir) {
  StudioOptions o;
  o.rig = rig;
  o.session_path = dir / "session.json";
  return o;
}

double weight(StudioApp& app, const std::string& name) {
  return app.editor().values()[app.rig().target_index(name)];
}

void fit(HeadlessHost& host) {
  host.app().fit_to_reference();
  host.app().wait_for_work();
  host.frame();
  host.frame();
}

TEST(StudioAnimator, ALockedGroupKeepsItsWeightsAndTheRestIsFitted) {
  TempDir dir;
  HeadlessHost host(1280, 800, on(grouped_rig(dir), dir));
  host.frame();
  host.frame();
  StudioApp& app = host.app();
  const Rig& rig = app.rig();
  // Reference: a smile with lowered brows and an open jaw; the sliders: a small frown.
  Eigen::VectorXd ref = Eigen::VectorXd::Zero(rig.num_targets());
  ref[rig.target_index("mouthSmile")] = 0.7;
  ref[rig.target_index("browDown")] = 0.5;
  ref[rig.target_index("jawOpen")] = 0.4;
  app.document().set_reference(ref, "target");
  app.editor().set(rig.target_index("mouthFrown"), 0.2);
  host.frame();
  const auto lock = app.widget("lock-group:mouth");
  ASSERT_TRUE(lock);
  host.click(lock->cx(), lock->cy());
  host.frame();
  EXPECT_TRUE(app.limits().locked(rig.target_index("mouthSmile")));
  EXPECT_TRUE(app.limits().locked(rig.target_index("mouthFrown")));
  EXPECT_EQ(app.limits().num_locked(), 2);
  fit(host);
  ASSERT_TRUE(app.fit_result());
  // The mouth as it was; the brows and jaw fitted towards the reference.
  EXPECT_NEAR(weight(app, "mouthSmile"), 0.0, 1e-12);
  EXPECT_NEAR(weight(app, "mouthFrown"), 0.2, 1e-12);
  EXPECT_GT(weight(app, "browDown"), 0.2);
  EXPECT_GT(weight(app, "jawOpen"), 0.1);
  EXPECT_EQ(app.fit_result()->locked, (std::vector<std::string>{"mouthSmile", "mouthFrown"}));
  // The group's button frees the group again.
  const auto unlock = app.widget("lock-group:mouth");
  ASSERT_TRUE(unlock);
  host.click(unlock->cx(), unlock->cy());
  host.frame();
  EXPECT_EQ(app.limits().num_locked(), 0);
}

// A muted target is out of the face the user sees: the fit holds it at 0, so the face
// shown after the fit is the fit's answer, and its slider value is still there when it
// is unmuted. The same for targets outside a solo.
TEST(StudioAnimator, AFitLeavesMutedTargetsOutAndKeepsTheirValues) {
  TempDir dir;
  HeadlessHost host(1280, 800, on("sample-face", dir));
  host.frame();
  StudioApp& app = host.app();
  const Rig& rig = app.rig();
  const int happy = rig.target_index("happy"), sad = rig.target_index("sad");
  Eigen::VectorXd ref = Eigen::VectorXd::Zero(rig.num_targets());
  ref[happy] = 0.5;
  ref[sad] = 0.3;
  app.document().set_reference(ref, "happy and sad");
  app.editor().set(sad, 0.25);
  app.editor().set_muted(sad, true);
  fit(host);
  ASSERT_TRUE(app.fit_result());
  EXPECT_EQ(app.fit_result()->hidden, (std::vector<std::string>{"sad"}));
  EXPECT_EQ(app.fit_result()->perceptual.weights[sad], 0.0);
  EXPECT_EQ(app.editor().effective(), app.fit_result()->perceptual.weights)
      << "the face shown is the fit's answer";
  EXPECT_EQ(weight(app, "sad"), 0.25) << "the muted slider keeps its value";
  EXPECT_GT(weight(app, "happy"), 0.3);
  // The readout measures the face shown: the fit's distance.
  EXPECT_NEAR(app.distances().perceptual, app.fit_result()->perceptual.distance, 1e-9);

  app.editor().set_muted(sad, false);
  app.editor().set_solo(happy, true);  // only happy shown: the others held at 0
  fit(host);
  ASSERT_TRUE(app.fit_result());
  EXPECT_EQ(app.fit_result()->hidden.size(), static_cast<size_t>(rig.num_targets() - 1));
  EXPECT_EQ(app.editor().effective(), app.fit_result()->perceptual.weights);
  EXPECT_EQ(weight(app, "sad"), 0.25);
}

TEST(StudioAnimator, AFitStaysWithinATargetsRange) {
  TempDir dir;
  HeadlessHost host(1280, 800, on("sample-face", dir));
  host.frame();
  StudioApp& app = host.app();
  const int happy = app.rig().target_index("happy");
  Eigen::VectorXd ref = Eigen::VectorXd::Zero(app.rig().num_targets());
  ref[happy] = 0.9;
  app.document().set_reference(ref, "happy");
  app.limits().set_range(happy, 0.0, 0.3);
  fit(host);
  ASSERT_TRUE(app.fit_result());
  EXPECT_LE(weight(app, "happy"), 0.3 + 1e-9);
  EXPECT_GT(weight(app, "happy"), 0.2);  // as far as the range lets it
  EXPECT_EQ(app.fit_result()->limited, 1);
}

TEST(StudioAnimator, TargetLimitsClampRangesAndLockAtTheCurrentValue) {
  TargetLimits limits(3);
  limits.set_range(0, -0.5, 2.0);
  EXPECT_EQ(limits.min(0), 0.0);
  EXPECT_EQ(limits.max(0), 1.0);
  EXPECT_FALSE(limits.any());
  limits.set_range(1, 0.6, 0.2);  // max below min: raised to it
  EXPECT_EQ(limits.max(1), 0.6);
  limits.set_locked(2, true);
  const WeightLimits w = limits.for_fit(Eigen::Vector3d(0.1, 0.7, 0.25));
  EXPECT_TRUE(w.locked(2));
  EXPECT_EQ(w.lower[2], 0.25);
  EXPECT_EQ(w.lower[1], 0.6);
  EXPECT_FALSE(w.locked(0));
}

TEST(StudioAnimator, TheSessionKeepsLocksRangesAndMirror) {
  TempDir dir;
  const std::string rig = grouped_rig(dir);
  {
    HeadlessHost host(1280, 800, on(rig, dir));
    host.frame();
    StudioApp& app = host.app();
    app.limits().set_locked(app.rig().target_index("browDown"), true);
    app.limits().set_range(app.rig().target_index("jawOpen"), 0.1, 0.4);
    const auto mirror = app.widget("checkbox:mirror");
    ASSERT_TRUE(mirror);
    host.click(mirror->cx(), mirror->cy());
    host.frame();
  }  // saves the session
  HeadlessHost host(1280, 800, on(rig, dir));
  host.frame();
  StudioApp& app = host.app();
  EXPECT_TRUE(app.limits().locked(app.rig().target_index("browDown")));
  EXPECT_EQ(app.limits().num_locked(), 1);
  EXPECT_DOUBLE_EQ(app.limits().min(app.rig().target_index("jawOpen")), 0.1);
  EXPECT_DOUBLE_EQ(app.limits().max(app.rig().target_index("jawOpen")), 0.4);
  // Mirror L/R is on in the panel again: the session it saves says so.
  app.save_session_now();
  EXPECT_NE(read_file(dir / "session.json").find("\"mirror\": true"), std::string::npos);
}

TEST(StudioAnimator, TheMixExportsAsObjAndGltfAndReadsBack) {
  TempDir dir;
  StudioOptions o = on("sample-face", dir);
  o.weights = "0.25,0,0.5,0,0";
  HeadlessHost host(1280, 800, o);
  host.frame();
  StudioApp& app = host.app();
  const Eigen::VectorXd w = app.editor().effective();
  const Positions expected = blend(app.rig(), w);
  app.export_mix((dir / "mix.obj").string());
  EXPECT_EQ(app.status().rfind("exported", 0), 0u) << app.status();
  const Mesh obj = read_mesh(dir / "mix.obj");
  ASSERT_EQ(obj.num_vertices(), app.rig().num_vertices());
  EXPECT_LT((obj.vertices - expected).cwiseAbs().maxCoeff(), 1e-5);
  app.export_mix((dir / "mix.glb").string());
  const Rig back = load_rig(dir / "mix.glb");
  EXPECT_EQ(back.target_names, app.rig().target_names);
  EXPECT_LT((blend(back, w) - expected).cwiseAbs().maxCoeff(), 1e-5);
  app.export_mix((dir / "mix.txt").string());
  EXPECT_NE(app.status().find(".obj"), std::string::npos)
      << app.status();  // an error naming the kinds
}

TEST(StudioAnimator, Keys135SetFrontSideAndOrthographicViews) {
  TempDir dir;
  HeadlessHost host(1280, 800, on("sample-face", dir));
  host.frame();
  host.frame();
  StudioApp& app = host.app();
  EXPECT_EQ(app.camera().yaw, 0.0f);
  const auto view = app.widget("view:current");
  ASSERT_TRUE(view);
  const render::Image front = host.screenshot();
  host.key_press(GLFW_KEY_3);
  host.frame();
  host.frame();
  EXPECT_NEAR(app.camera().yaw, 1.5708f, 1e-3f);
  const render::Image side = host.screenshot();
  long differ = 0;
  for (int y = static_cast<int>(view->y0); y < static_cast<int>(view->y1); ++y) {
    for (int x = static_cast<int>(view->x0); x < static_cast<int>(view->x1); ++x) {
      differ += std::abs(front.pixel(x, y)[0] - side.pixel(x, y)[0]) > 24;
    }
  }
  EXPECT_GT(differ, 1000);
  host.key_press(GLFW_KEY_5);
  host.frame();
  host.frame();
  EXPECT_TRUE(app.camera().orthographic);
  host.key_press(GLFW_KEY_1);
  host.frame();
  host.frame();
  EXPECT_EQ(app.camera().yaw, 0.0f);
  EXPECT_TRUE(app.camera().orthographic);  // 5 toggles the projection, 1 keeps it
  const auto side_button = app.widget("toolbar:Side");
  ASSERT_TRUE(side_button);
  host.click(side_button->cx(), side_button->cy());
  host.frame();
  EXPECT_NEAR(app.camera().yaw, 1.5708f, 1e-3f);
}

TEST(StudioAnimator, ShiftDragsASliderTenTimesFiner) {
  TempDir dir;
  HeadlessHost host(1280, 800, on("sample-face", dir));
  host.frame();
  host.frame();
  const auto slider = host.app().widget("slider:surprised");
  ASSERT_TRUE(slider);
  const float width = slider->x1 - slider->x0;
  host.hold_shift(true);
  host.drag(slider->x0 + 2, slider->cy(), slider->x0 + 2 + 0.7f * width, slider->cy());
  host.hold_shift(false);
  host.frame();
  EXPECT_NEAR(weight(host.app(), "surprised"), 0.07, 0.01);
}

// Shift released mid-drag: the drag goes on at full speed from the value it reached,
// never jumping to where the pointer is.
TEST(StudioAnimator, ReleasingShiftMidDragGoesOnFromTheValueReached) {
  TempDir dir;
  HeadlessHost host(1280, 800, on("sample-face", dir));
  host.frame();
  host.frame();
  const auto slider = host.app().widget("slider:surprised");
  ASSERT_TRUE(slider);
  const float width = slider->x1 - slider->x0, y = slider->cy();
  const float x0 = slider->x0 + 2;
  host.mouse_move(x0, y);
  host.frame();
  host.mouse_button(true);
  host.frame();
  host.hold_shift(true);
  for (int i = 1; i <= 8; ++i) {  // 0.5 of the width, fine: +0.05
    host.mouse_move(x0 + 0.5f * width * static_cast<float>(i) / 8, y);
    host.frame();
  }
  const double fine = weight(host.app(), "surprised");
  host.hold_shift(false);
  host.frame();
  EXPECT_NEAR(weight(host.app(), "surprised"), fine, 1e-6) << "no jump when Shift goes up";
  for (int i = 1; i <= 4; ++i) {  // 0.2 of the width more, at full speed: +0.2
    host.mouse_move(x0 + (0.5f + 0.2f * static_cast<float>(i) / 4) * width, y);
    host.frame();
  }
  host.mouse_button(false);
  host.frame();
  EXPECT_NEAR(fine, 0.05, 0.01);
  EXPECT_NEAR(weight(host.app(), "surprised"), fine + 0.2, 0.01);
}

TEST(StudioAnimator, AFilterOpensTheGroupsItMatchesIn) {
  TempDir dir;
  HeadlessHost host(1280, 800, on(grouped_rig(dir), dir));
  host.frame();
  host.frame();
  EXPECT_FALSE(host.app().widget("slider:mouthSmile"));  // four groups: they start closed
  const auto filter = host.app().widget("field:filter");
  ASSERT_TRUE(filter);
  host.click(filter->cx(), filter->cy());
  host.type_text("smile");
  host.frame();
  host.frame();
  EXPECT_TRUE(host.app().widget("slider:mouthSmile"));
  EXPECT_FALSE(host.app().widget("slider:browDown"));
}

}  // namespace
}  // namespace blendmetric::studio
