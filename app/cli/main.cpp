#include <CLI/CLI.hpp>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"blendmetric"};
  app.set_version_flag("--version", std::string("blendmetric ") + BLENDMETRIC_VERSION);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
