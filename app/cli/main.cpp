// blendmetric: every step of the pipeline from the command line.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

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
  // An output given as the standard output (-o /dev/stdout) receives the output alone:
  // it goes to a duplicate of the original standard output, and the command's own
  // messages to standard error.
  std::vector<std::string> args(argv, argv + argc);
  std::string duplicate;
  for (size_t i = 1; i < args.size(); ++i) {
    for (const char* name : {"/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"}) {
      const std::string n = name;
      std::string& a = args[i];
      const size_t at = a.size() >= n.size() ? a.size() - n.size() : std::string::npos;
      if (at == std::string::npos || a.compare(at, n.size(), n) != 0) continue;
      if (at != 0 && a[at - 1] != '=' && a.compare(0, at, "-o") != 0) continue;
      if (duplicate.empty()) {
        std::fflush(stdout);
        const int fd = ::dup(1);
        if (fd < 0 || ::dup2(2, 1) < 0) break;
        duplicate = "/dev/fd/" + std::to_string(fd);
      }
      blendmetric::cli::set_shown_output(duplicate, n);
      a.replace(at, n.size(), duplicate);
    }
  }
  std::vector<char*> pointers;
  for (std::string& a : args) pointers.push_back(a.data());
  try {
    app.parse(static_cast<int>(pointers.size()), pointers.data());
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
