// The window host draws only on events or while StudioApp::wants_frames(): checked
// headlessly, a settled Studio wants no frames, a slider change wants them until the
// worker has finished what it asked for.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "blendmetric/studio/headless_host.h"
#include "support/cli_runner.h"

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
