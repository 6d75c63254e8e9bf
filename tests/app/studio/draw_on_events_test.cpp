// The window host draws only on events or while StudioApp::wants_frames(): checked
// headlessly, a settled Studio wants no frames, a slider change wants them until the
// worker has finished what it asked for.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "blendmetric/features/vertex_overlay.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/studio/headless_host.h"
#include "support/cli_runner.h"
#include "support/test_rigs.h"

namespace blendmetric::studio {
namespace {

// Runs frames until the app wants none (at most `limit` frames, a little apart so the
// worker gets on); returns how many it ran.
int frames_until_settled(HeadlessHost& host, int limit) {
  int n = 0;
  while (n < limit && host.app().wants_frames()) {
    host.frame();
    ++n;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return n;
}

TEST(StudioDrawOnEvents, IdleAfterSettlingBusyAfterASliderChangeUntilTheWorkerIsDone) {
  testing::TempDir dir;
  StudioOptions o;
  o.session_path = dir / "session.json";
  HeadlessHost host(1280, 800, o);
  host.frame();
  host.frame();
  host.app().wait_for_work();
  host.frame();
  host.frame();
  EXPECT_FALSE(host.app().wants_frames());
  host.frame();  // an idle frame changes nothing
  EXPECT_FALSE(host.app().wants_frames());

  host.app().editor().set(host.app().rig().target_index("happy"), 0.6, false, false);
  host.frame();
  EXPECT_TRUE(host.app().wants_frames());  // weights moved; views drawn fast
  frames_until_settled(host, 5000);
  EXPECT_FALSE(host.app().wants_frames());
  // Settled means the worker finished: the sensitivities of these weights are in and the
  // readout is final.
  EXPECT_FALSE(host.app().document().live().busy());
  for (double s : host.app().sensitivities()) EXPECT_TRUE(std::isfinite(s));
  EXPECT_FALSE(host.app().distances().perceptual_pending);
  EXPECT_FALSE(host.app().current_view().drawn_fast());
}

}  // namespace
}  // namespace blendmetric::studio

namespace blendmetric::studio {
namespace {

// On a rig of more than kOverlayOnWorkerVertices vertices, a moved face's overlay comes
// from the worker: the view has the earlier face's values at once (no wait), is busy until
// the new ones land, and then holds exactly the field of the new face computed here; the
// frames meanwhile show the moved face, and settling brings the fresh values.
TEST(StudioDrawOnEvents, OnALargeRigAMovedFacesOverlayComesFromTheWorker) {
  testing::TempDir dir;
  const Rig grid = blendmetric::testing::grid_rig(110);  // 12,100 vertices
  ASSERT_GT(grid.num_vertices(), kOverlayOnWorkerVertices);
  save_rig(grid, dir / "grid");
  StudioOptions o;
  o.session_path = dir / "session.json";
  o.rig = (dir / "grid").string();
  o.overlay = "k_mean";
  HeadlessHost host(800, 600, o);
  host.frame();
  host.app().wait_for_work();
  FaceView& view = host.app().document().current_view();
  const Rig& rig = host.app().rig();
  const OverlayField field = OverlayField::kMeanCurvature;
  const Positions* reference = &host.app().document().live().reference_positions();
  const Eigen::VectorXd before = view.overlay_values(field, reference);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  w[0] = 0.9;
  const Positions moved = blend(rig, w);
  view.set_positions(moved);
  EXPECT_EQ(view.overlay_values(field, reference), before) << "the earlier face's, at once";
  EXPECT_TRUE(view.overlay_busy());
  EXPECT_TRUE(host.app().wants_frames());
  view.wait_overlay();
  EXPECT_FALSE(view.overlay_busy());
  SurfaceAnalyzer analyzer(weld_triangles(rig.neutral.triangles, rig.surface_vertex),
                           rig.num_vertices());
  const Eigen::VectorXd fresh =
      overlay_values(analyzer, field, moved, rig.neutral.vertices, nullptr, rig.surface_vertex);
  const Eigen::VectorXd& now = view.overlay_values(field, reference);
  ASSERT_EQ(now.size(), fresh.size());
  EXPECT_LT((now - fresh).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((fresh - before).cwiseAbs().maxCoeff(), 1e-6) << "the target changes the field";

  // Through the UI: a slider change, frames until settled, and the field is the new face's.
  host.app().editor().set(1, 0.7, false, false);
  host.frame();  // the frame that sees the change (frames_until_settled runs while wanted)
  frames_until_settled(host, 5000);
  Eigen::VectorXd w2 = host.app().editor().effective();
  const Eigen::VectorXd settled = overlay_values(analyzer, field, blend(rig, w2),
                                                 rig.neutral.vertices, nullptr, rig.surface_vertex);
  EXPECT_LT((view.overlay_values(field, reference) - settled).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace blendmetric::studio
