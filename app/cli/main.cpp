// blendmetric: every step of the pipeline from the command line.
#include <CLI/CLI.hpp>
#include <iostream>

#include "blendmetric/io/input_error.h"
#include "cli_common.h"

int main(int argc, char** argv) {
  CLI::App app{"blendmetric — perceptual distances between facial blendshapes"};
  app.set_version_flag("--version", std::string("blendmetric ") + BLENDMETRIC_VERSION);
  app.require_subcommand(1);
  blendmetric::cli::register_rig_commands(app);
  blendmetric::cli::register_feature_commands(app);
  blendmetric::cli::register_experiment_commands(app);
  blendmetric::cli::register_metric_commands(app);
  blendmetric::cli::register_crowd_commands(app);
  blendmetric::cli::register_study_commands(app);
  blendmetric::cli::register_render_commands(app);
  blendmetric::cli::register_assistant_commands(app);
  blendmetric::cli::register_collection_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as for any bad input (CLI11 would add "Run with --help ...").
    std::cerr << "blendmetric: " << e.what() << "\n";
    return 2;
  } catch (const blendmetric::InputError& e) {
    std::cerr << "blendmetric: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "blendmetric: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
