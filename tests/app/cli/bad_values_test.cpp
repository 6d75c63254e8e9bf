// Option values that must be refused, not wrapped or ignored: exit 2, one line, no output.
#include <gtest/gtest.h>

#include "support/cli_runner.h"

namespace blendmetric {
namespace {

using testing::expect_bad_input;

TEST(BadValues, AreRefusedWithOneLine) {
  testing::TempDir dir;
  const auto out = dir / "out.csv";
  const std::string o = " -o " + out.string();
  expect_bad_input("render sample-face --size 4294967297x1" + o, "--size", out);
  expect_bad_input("render sample-face --size -5x10" + o, "--size", out);
  expect_bad_input("render sample-face --size 10x10x" + o, "--size", out);
  expect_bad_input("blend --weights 0.1,0,0,0,0," + o, "ends with a comma", out);
  expect_bad_input("features --weights 0.1,0,0,0,0 --landmark-count -1" + o, "--landmark-count", out);
  expect_bad_input("features --weights 0.1,0,0,0,0 --landmark-count 1000000000" + o, "--landmark-count", out);
  expect_bad_input("features --weights 0.1,0,0,0,0 --landmark-threshold 1e300" + o, "selects no vertex", out);
  expect_bad_input("features --weights 0.1,0,0,0,0 --landmark-threshold nan" + o, "--landmark-threshold", out);
  expect_bad_input("simulate-study --budget -5" + o, "--budget", out);
  expect_bad_input("serve " + dir.path().string() + " --port 70000", "--port", out);
  expect_bad_input("serve " + dir.path().string() + " --threads 1000000000", "--threads", out);
  expect_bad_input("serve " + dir.path().string() + " --rate-limit nan", "--rate-limit", out);
  expect_bad_input("serve " + dir.path().string() + " --rate-limit -1", "--rate-limit", out);
  // CLI11's own errors are one line too.
  expect_bad_input("features --no-such-option" + o, "no-such-option", out);
}

}  // namespace
}  // namespace blendmetric
