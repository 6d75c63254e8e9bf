// blendmetric-studio: blend morph targets with sliders and see what people perceive.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "blendmetric/io/input_error.h"
#include "blendmetric/render/image_size.h"
#include "blendmetric/render/window_context.h"
#include "blendmetric/rig/weight_list.h"
#include "blendmetric/studio/headless_host.h"
#include "blendmetric/studio/window_host.h"

int main(int argc, char** argv) {
  using namespace blendmetric;
  CLI::App cli{
      "Blendmetric Studio — blend morph targets and judge expressions as people perceive them"};
  cli.set_version_flag("--version", std::string("blendmetric-studio ") + BLENDMETRIC_VERSION);
  studio::StudioOptions o;
  std::string rig_positional, screenshot, size = "1600x960", session, identity;
  bool no_session = false;
  cli.add_option("rig", rig_positional,
                 "Rig folder, rig.json, ICT-FaceKit folder or OBJ (default: last session, or the "
                 "sample face)");
  cli.add_option("--rig", o.rig, "The same as the positional RIG");
  cli.add_option("--identity", identity,
                 "ICT-FaceKit: another person, the coefficients c0,c1,... of its identity modes "
                 "(c ~ N(0,1) is a plausible face); kept in the session with the rig");
  cli.add_option("--metric", o.metric,
                 "metric.json (default: the shipped metric learned from an AI-observer panel)");
  cli.add_option("--expressions", o.expressions, "Expression set for the matrix panel");
  cli.add_option("--weights", o.weights,
                 std::string("Start from these weights: ") + blendmetric::kWeightsSyntax);
  cli.add_option("--overlay", o.overlay,
                 "none, saliency, k_mean, k_gauss, k_min, k_max, displacement, distance");
  cli.add_option("--screenshot", screenshot,
                 "Render one frame of the whole UI headlessly to this PNG and exit");
  CLI::Option* size_option = cli.add_option(
      "--size", size,
      "Window or screenshot size WxH (default: 1600x960, the window shrunk to fit the screen)");
  cli.add_option("--session", session,
                 "Session file (default: ~/.config/blendmetric/studio-session.json)");
  cli.add_flag("--no-session", no_session, "Neither restore nor save a session");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  if (!rig_positional.empty()) o.rig = rig_positional;
  if (!identity.empty()) {
    try {
      o.identity = parse_number_list(identity, "--identity");
    } catch (const InputError& e) {
      std::cerr << "blendmetric-studio: " << e.what() << "\n";
      return 2;
    }
  }
  if (!no_session)
    o.session_path =
        session.empty() ? studio::default_session_path() : std::filesystem::path(session);
  int w = 0, h = 0;
  try {
    const render::ImageSize s = render::parse_image_size(size, 1, 8192, "--size");
    w = s.width;
    h = s.height;
  } catch (const InputError&) {
  }
  if (w < 320 || h < 240) {
    std::cerr << "blendmetric-studio: --size: '" << size << "' is not WxH (320x240 to 8192x8192)\n";
    return 2;
  }
  try {
    if (!screenshot.empty()) {
      if (session.empty())
        o.session_path.clear();  // a screenshot shows what was asked, not the last session
      studio::HeadlessHost host(w, h, o);
      for (int i = 0; i < 3; ++i) host.frame();  // windows settle their sizes
      host.app().wait_for_work();
      host.frame();
      host.frame();
      render::write_png(screenshot, host.screenshot());
      std::cout << "wrote " << screenshot << "\n";
      if (host.app().status().find("error") != std::string::npos)
        std::cerr << host.app().status() << "\n";
      return 0;
    }
    if (!render::display_available()) {
      std::cerr << "blendmetric-studio: no display (set DISPLAY, or use --screenshot OUT.png for a "
                   "headless frame)\n";
      return 2;
    }
    // An explicit --size is the window's size; else 1600x960 shrunk to the screen.
    return studio::run_window(o, w, h, size_option->count() == 0);
  } catch (const InputError& e) {
    std::cerr << "blendmetric-studio: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "blendmetric-studio: " << e.what() << "\n";
    return 1;
  }
}
