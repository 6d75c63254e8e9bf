// The Studio never shows a stale number: after each change that moves what a number
// measures (the reference, the rig, a cancelled fit, a stopped judge session) the readouts
// equal a fresh computation on the same weights and reference, made here independently
// (a new LiveDistances, the core functions), never read back from the Studio's caches.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "app/studio/studio_fixture.h"
#include "blendmetric/features/vertex_overlay.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/geometry/vertex_welding.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/metric/typical_distance.h"
#include "blendmetric/render/scalar_range.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "blendmetric/studio/headless_host.h"
#include "support/cli_runner.h"

namespace blendmetric::studio {
namespace {

using testing::TempDir;
constexpr auto options_in = testing::studio_options_in;

// Writes the sample face blended at `weights` as an OBJ of its topology.
std::string write_face(const TempDir& dir, const std::string& name,
                       const Eigen::VectorXd& weights) {
  const Rig rig = make_sample_face();
  const std::string path = (dir / name).string();
  write_obj(path, rig.neutral, blend(rig, weights));
  return path;
}

Eigen::VectorXd sample_weights(double happy, double angry, double sad, double surprised,
                               double bored) {
  Eigen::VectorXd w(5);
  w << happy, angry, sad, surprised, bored;
  return w;
}

// Runs frames until the Studio has measured and its workers are done.
void settle(HeadlessHost& host) {
  host.frame();
  host.frame();
  host.app().wait_for_work();
  host.frame();
}

// A settled Studio on the sample face at `weights` ("w1,...,w5"), session in `dir`.
std::unique_ptr<HeadlessHost> studio_at(const TempDir& dir, const std::string& weights) {
  StudioOptions o = options_in(dir);
  o.weights = weights;
  auto host = std::make_unique<HeadlessHost>(1280, 800, o);
  settle(*host);
  return host;
}

// The readout and sensitivities of `app` equal a fresh LiveDistances on its weights and
// `reference` (a face: parametric n/a; weights: parametric |w - w_ref|).
void expect_fresh(StudioApp& app, const Positions* reference_face,
                  const Eigen::VectorXd* reference_weights) {
  LiveDistances fresh(app.rig(), app.metric());
  if (reference_face) fresh.set_reference_positions(*reference_face);
  if (reference_weights) fresh.set_reference(*reference_weights);
  const Eigen::VectorXd w = app.editor().effective();
  const DistanceReadout r = fresh.update(w, true);
  fresh.wait_idle();
  EXPECT_NEAR(app.distances().perceptual, r.perceptual, 1e-12);
  EXPECT_NEAR(app.distances().euclidean, r.euclidean, 1e-12);
  if (std::isnan(r.parametric)) {
    EXPECT_TRUE(std::isnan(app.distances().parametric));
  } else {
    EXPECT_NEAR(app.distances().parametric, r.parametric, 1e-12);
  }
  const std::vector<double> expected = fresh.sensitivities(), shown = app.sensitivities();
  ASSERT_EQ(shown.size(), expected.size());
  for (size_t k = 0; k < shown.size(); ++k)
    EXPECT_NEAR(shown[k], expected[k], 1e-9) << "target " << k;
}

TEST(StudioStaleNumbers, LoadingAReferenceFaceRemeasuresReadoutsAndSensitivities) {
  TempDir dir;
  auto hosted = studio_at(dir, "0.5,0,0,0,0");
  HeadlessHost& host = *hosted;
  const std::string face = write_face(dir, "surprised.obj", sample_weights(0, 0, 0, 0.7, 0));
  const Positions surprised = read_mesh(face).vertices;
  const double before = host.app().distances().perceptual;
  host.app().open(face);  // what "Load face" asks for
  // Until they are measured against the new reference, no sensitivity is shown at all.
  for (double s : host.app().sensitivities()) EXPECT_TRUE(std::isnan(s));
  settle(host);  // no slider moved
  EXPECT_NE(host.app().distances().perceptual, before);
  expect_fresh(host.app(), &surprised, nullptr);

  // After Reset all (the weights at zero and at rest), a second face is measured too.
  host.app().editor().reset_all();
  settle(host);
  const std::string sad_face = write_face(dir, "sad.obj", sample_weights(0, 0, 0.6, 0, 0));
  const Positions sad = read_mesh(sad_face).vertices;
  host.app().open(sad_face);
  settle(host);
  expect_fresh(host.app(), &sad, nullptr);
  // And back to an expression of the rig: parametric is measured again.
  host.app().document().set_reference_neutral();
  settle(host);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(5);
  expect_fresh(host.app(), nullptr, &zero);
}

TEST(StudioStaleNumbers, SwitchingRigsDropsTheFitAndTheFilter) {
  TempDir dir;
  // A second rig: the sample face with other target names.
  Rig other = make_sample_face();
  other.name = "renamed";
  other.target_names = {"jawOpen", "browUp", "mouthFrown", "eyeWide", "cheekPuff"};
  save_rig(other, dir / "renamed");
  StudioOptions o = options_in(dir);
  o.weights = "0.3,0,0.4,0,0";
  HeadlessHost host(1280, 800, o);
  host.frame();
  host.app().pin_reference();
  host.app().editor().reset_all();
  host.app().fit_to_reference();
  host.app().wait_for_work();
  host.frame();
  ASSERT_TRUE(host.app().fit_result());
  // A filter typed on this rig: only "happy" is listed.
  const auto filter = host.app().widget("field:filter");
  ASSERT_TRUE(filter);
  host.click(filter->cx(), filter->cy());
  host.type_text("happy");
  host.frame();
  host.frame();
  EXPECT_TRUE(host.app().widget("slider:happy"));
  EXPECT_FALSE(host.app().widget("slider:sad"));

  host.app().open_rig((dir / "renamed").string());
  settle(host);
  EXPECT_FALSE(host.app().fit_result());
  for (const std::string& name : other.target_names)
    EXPECT_TRUE(host.app().widget("slider:" + name)) << name;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(5);
  expect_fresh(host.app(), nullptr, &zero);
}

TEST(StudioStaleNumbers, RecentFilesOpenAsTheyWereOpened) {
  TempDir dir;
  const std::string face = write_face(dir, "smile.obj", sample_weights(0.8, 0, 0, 0, 0));
  const Positions smile = read_mesh(face).vertices;
  {
    HeadlessHost host(1280, 800, options_in(dir));
    host.frame();
    host.app().open(face);
    ASSERT_FALSE(host.app().session().recent.empty());
    EXPECT_EQ(host.app().session().recent.front(), (RecentFile{face, RecentKind::kReferenceFace}));
  }  // the recent list, with kinds, is saved with the session
  HeadlessHost host(1280, 800, options_in(dir));
  host.frame();
  host.app().document().set_reference_neutral();
  host.app().editor().set(1, 0.5);
  settle(host);
  const RecentFile entry = host.app().session().recent.front();
  ASSERT_EQ(entry.path, face);
  ASSERT_EQ(entry.kind, RecentKind::kReferenceFace);
  host.app().open_recent(entry);  // what File > Recent > smile.obj does
  settle(host);
  EXPECT_EQ(host.app().rig().num_targets(),
            5);  // still the sample face, not "a rig without targets"
  EXPECT_EQ(host.app().document().reference_file(), face);
  expect_fresh(host.app(), &smile, nullptr);

  // A reference face of another topology is refused, and nothing changes.
  testing::write_text(dir / "small.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  host.app().open_recent({(dir / "small.obj").string(), RecentKind::kReferenceFace});
  settle(host);
  EXPECT_NE(host.app().status().find("not a face of this rig"), std::string::npos)
      << host.app().status();
  EXPECT_EQ(host.app().rig().num_targets(), 5);
  expect_fresh(host.app(), &smile, nullptr);

  // A session from before recent files had kinds still reads: its paths open by path.
  testing::write_text(dir / "old.json",
                      R"({"format": "blendmetric-studio-session", "recent": ["a.obj"]})");
  EXPECT_EQ(load_session(dir / "old.json").recent,
            (std::vector<RecentFile>{{"a.obj", RecentKind::kByPath}}));
}

TEST(StudioStaleNumbers, CancelAndStopSayWhatHappened) {
  TempDir dir;
  testing::write_text(
      dir / "e.csv",
      "id,happy,angry,sad,surprised,bored\nn,0,0,0,0,0\nh,1,0,0,0,0\ns,0,0,1,0,0\nu,0,0,0,1,0\n");
  StudioOptions o = options_in(dir);
  o.weights = "0.3,0,0.4,0,0";
  o.expressions = (dir / "e.csv").string();
  HeadlessHost host(1280, 800, o);
  host.frame();
  host.app().wait_for_work();
  host.app().pin_reference();
  const Eigen::VectorXd reference = host.app().reference_weights();
  host.app().editor().reset_all();
  host.app().fit_to_reference();  // a first fit: its report goes to the status line
  host.app().wait_for_work();
  host.frame();
  ASSERT_NE(host.app().status().find("fit"), std::string::npos);
  const Eigen::VectorXd fitted = host.app().editor().values();
  host.app().editor().set(1, 0.2);
  host.app().fit_to_reference();
  host.app().document().job().cancel();  // what the Cancel button does
  host.app().wait_for_work();
  host.frame();
  EXPECT_EQ(host.app().status(), "fit cancelled");
  EXPECT_EQ(host.app().editor().values()[1], 0.2);  // the cancelled fit changed nothing
  settle(host);
  expect_fresh(host.app(), nullptr, &reference);

  // The matrix job: ready, then cancelled, each said so.
  host.app().compute_matrices();
  host.app().wait_for_work();
  host.frame();
  EXPECT_EQ(host.app().status(), "distance matrices of 4 expressions ready");
  host.app().compute_matrices();
  host.app().document().job().cancel();
  host.app().wait_for_work();
  host.frame();
  EXPECT_EQ(host.app().status().rfind("distance matrices cancelled", 0), 0u) << host.app().status();

  host.app().start_judging("", (dir / "responses.csv").string(), 5);
  ASSERT_TRUE(host.app().judge_session());
  host.frame();
  const auto a = host.app().widget("button:judge-a");
  ASSERT_TRUE(a);
  host.click(a->cx(), a->cy());
  host.frame();
  const auto stop = host.app().widget("button:judge-stop");
  ASSERT_TRUE(stop);
  host.click(stop->cx(), stop->cy());
  host.frame();
  EXPECT_EQ(host.app().status(), "judging stopped (1 answered)");
  EXPECT_EQ(host.app().judge_session(), nullptr);
}

TEST(StudioStaleNumbers, UndoHasNothingToUndoAtStartOrAfterANoOpEdit) {
  TempDir dir;
  {
    StudioOptions o = options_in(dir);
    o.weights = "0,0.4,0,0,0";  // given weights are where it starts, not an edit
    HeadlessHost given(1280, 800, o);
    given.frame();
    EXPECT_FALSE(given.app().editor().can_undo());
  }
  std::filesystem::remove(dir / "session.json");
  HeadlessHost host(1280, 800, options_in(dir));
  host.frame();
  EXPECT_FALSE(host.app().editor().can_undo());
  host.app().editor().set(0, -0.4);  // typed into a slider at 0: clamped to 0
  EXPECT_FALSE(host.app().editor().can_undo());
  // A drag that ends where it began (a click on the slider's knob at 0) adds no step.
  const auto slider = host.app().widget("slider:happy");
  ASSERT_TRUE(slider);
  host.click(slider->x0 + 1, slider->cy());
  host.frame();
  EXPECT_EQ(host.app().editor().values()[0], 0.0);
  EXPECT_FALSE(host.app().editor().can_undo());
}

TEST(StudioStaleNumbers, BothViewsOfOneFieldShareOneScaleWithLabelsBesideThem) {
  TempDir dir;
  StudioOptions o = options_in(dir);
  o.weights = "0,0,0,0.8,0";
  o.overlay = "k_mean";
  HeadlessHost host(1280, 720, o);
  host.app().document().set_reference(sample_weights(0.9, 0, 0, 0, 0), "happy");
  settle(host);
  const Rig& rig = host.app().rig();
  // The field on each face, computed here.
  SurfaceAnalyzer analyzer(weld_triangles(rig.neutral.triangles, rig.surface_vertex),
                           rig.num_vertices());
  const Eigen::VectorXd a = overlay_values(analyzer, OverlayField::kMeanCurvature,
                                           blend(rig, sample_weights(0, 0, 0, 0.8, 0)),
                                           rig.neutral.vertices, nullptr, rig.surface_vertex);
  const Eigen::VectorXd b = overlay_values(analyzer, OverlayField::kMeanCurvature,
                                           blend(rig, sample_weights(0.9, 0, 0, 0, 0)),
                                           rig.neutral.vertices, nullptr, rig.surface_vertex);
  const render::ScalarRange shared = render::shared_robust_range(
      {&a, &b}, overlay_is_signed(OverlayField::kMeanCurvature), 0.02,
      overlay_resolution(OverlayField::kMeanCurvature, rig.neutral.vertices));
  EXPECT_NEAR(host.app().current_view().range().min, shared.min, 1e-12);
  EXPECT_NEAR(host.app().current_view().range().max, shared.max, 1e-12);
  EXPECT_NEAR(host.app().document().reference_view().range().min, shared.min, 1e-12);
  EXPECT_NEAR(host.app().document().reference_view().range().max, shared.max, 1e-12);
  // Each colour bar, labels and title, lies in the strip beside its view: off the face,
  // before the next view (or the window's edge), within the view's height.
  const auto left = host.app().widget("view:current"),
             right = host.app().widget("view:reference: happy");
  ASSERT_TRUE(left && right);
  for (const std::string& view : {std::string("current"), std::string("reference: happy")}) {
    const auto v = host.app().widget("view:" + view), bar = host.app().widget("colorbar:" + view);
    ASSERT_TRUE(v && bar) << view;
    EXPECT_GE(bar->x0, v->x1) << view;
    EXPECT_LE(bar->x1, view == "current" ? right->x0 : 1280.0f) << view;
    EXPECT_GE(bar->y0, v->y0) << view;
    EXPECT_LE(bar->y1, v->y1) << view;
  }

  // Distance mode: the current view is measured against the reference; the reference view
  // shows its face without a scale of its distance to itself.
  host.app().overlay().field = OverlayField::kDistance;
  settle(host);
  const Positions reference = blend(rig, sample_weights(0.9, 0, 0, 0, 0));
  const Eigen::VectorXd d =
      overlay_values(analyzer, OverlayField::kDistance, blend(rig, sample_weights(0, 0, 0, 0.8, 0)),
                     rig.neutral.vertices, &reference, rig.surface_vertex);
  const render::ScalarRange own = render::robust_range(
      d, false, 0.02, overlay_resolution(OverlayField::kDistance, rig.neutral.vertices));
  EXPECT_NEAR(host.app().current_view().range().max, own.max, 1e-12);
  EXPECT_TRUE(host.app().widget("colorbar:current"));
  EXPECT_FALSE(host.app().widget("colorbar:reference: happy"));

  // A zero difference is "no difference", not a scale.
  host.app().editor().set_all(sample_weights(0.9, 0, 0, 0, 0));
  settle(host);
  EXPECT_TRUE(host.app().current_view().range().flat);
  EXPECT_EQ(render::color_bar_labels(host.app().current_view().range()).front(), "no difference");
}

TEST(StudioStaleNumbers, ReadoutsSayHowManyTypicalTargetsTheyAre) {
  TempDir dir;
  auto hosted = studio_at(dir, "0,0.6,0,0,0");
  HeadlessHost& host = *hosted;
  // The typical distances and the readout, computed here.
  const Rig& rig = host.app().rig();
  const TypicalDistances typical =
      typical_distances(rig, host.app().metric(), metric_feature_options(host.app().metric(), {}));
  LiveDistances fresh(rig, host.app().metric());
  const DistanceReadout r = fresh.update(sample_weights(0, 0.6, 0, 0, 0), false);
  auto line = [](const char* name, double value, double median) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%s %.4g (%.2gx a typical target)", name, value, value / median);
    return std::string(buf);
  };
  const std::vector<std::string>& shown = host.app().shown_readout();
  ASSERT_EQ(shown.size(), 3u);
  EXPECT_EQ(shown[0], line("Perceptual", r.perceptual, typical.median_perceptual));
  EXPECT_EQ(shown[1], line("Euclidean", r.euclidean, typical.median_euclidean));
  EXPECT_EQ(shown[2], line("Parametric", r.parametric, typical.median_parametric));
  // On the sample face one target alone is a typical target: weight 0.6 is 0.6x by the
  // parametric measure.
  EXPECT_EQ(shown[2], "Parametric 0.6 (0.6x a typical target)");
}

}  // namespace
}  // namespace blendmetric::studio
