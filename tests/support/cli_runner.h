// Runs the blendmetric executable in tests and captures its exit code and output.
#pragma once

#include <filesystem>
#include <string>

#include "support/test_rigs.h"  // ict_facekit_path

namespace blendmetric::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs `blendmetric <args>` (args are shell-quoted by the caller when needed).
CliResult run_cli(const std::string& args);

// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void write_text(const std::filesystem::path& path, const std::string& text);
// Expects `blendmetric <args>` to fail the way bad input must: exit code 2, one line on
// stderr containing `needle`, no `output` and no temporary file left beside it.
void expect_bad_input(const std::string& args, const std::string& needle,
                      const std::filesystem::path& output);
std::string read_text(const std::filesystem::path& path);

}  // namespace blendmetric::testing
