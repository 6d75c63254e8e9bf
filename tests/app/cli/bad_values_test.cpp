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
  expect_bad_input("features --weights 0.1,0,0,0,0 --landmark-count -1" + o, "--landmark-count",
                   out);
  expect_bad_input("features --weights 0.1,0,0,0,0 --landmark-count 1000000000" + o,
                   "--landmark-count", out);
  expect_bad_input("features --weights 0.1,0,0,0,0 --landmark-threshold 1e300" + o,
                   "selects no vertex", out);
  expect_bad_input("features --weights 0.1,0,0,0,0 --landmark-threshold nan" + o,
                   "--landmark-threshold", out);
  expect_bad_input("simulate-study --budget -5" + o, "--budget", out);
  expect_bad_input("serve " + dir.path().string() + " --port 70000", "--port", out);
  expect_bad_input("serve " + dir.path().string() + " --threads 1000000000", "--threads", out);
  expect_bad_input("serve " + dir.path().string() + " --rate-limit nan", "--rate-limit", out);
  expect_bad_input("serve " + dir.path().string() + " --rate-limit -1", "--rate-limit", out);
  expect_bad_input("blend sample-face --identity 1,-0.5 --weights 0.1,0,0,0,0" + o, "ICT-FaceKit",
                   out);
  expect_bad_input("blend sample-face --identity 1,x --weights 0.1,0,0,0,0" + o,
                   "--identity: 'x' is not a finite number", out);
  // CLI11's own errors are one line too.
  expect_bad_input("features --no-such-option" + o, "no-such-option", out);
}

}  // namespace
}  // namespace blendmetric

namespace blendmetric {
namespace {

// Files that claim more than they hold, or are not what they say, are bad input too.
TEST(BadFiles, HugeHeadersGarbageDatabasesAndMismatchedNeutralsAreOneLine) {
  testing::TempDir dir;
  auto p = [&](const std::string& name) { return (dir / name).string(); };
  testing::write_text(
      dir / "big.ply",
      "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 "
      "0\n");
  expect_bad_input("curvature " + p("big.ply") + " -o " + p("c.csv"),
                   "the header claims 2000000000 vertices", dir / "c.csv");
  testing::write_text(dir / "big.off", "OFF\n2000000000 1 0\n0 0 0\n");
  expect_bad_input("curvature " + p("big.off") + " -o " + p("c.csv"),
                   "the header claims 2000000000 vertices", dir / "c.csv");
  // A reference whose own neutral has another vertex count.
  ASSERT_EQ(testing::run_cli("blend --weights 0.5,0,0,0,0 -o " + p("f.obj")).exit_code, 0);
  testing::write_text(dir / "tiny.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_bad_input("fit --reference " + p("f.obj") + " --reference-neutral " + p("tiny.obj") +
                       " -o " + p("fit.json"),
                   "differs from that of the neutral given with it", dir / "fit.json");
  // A study whose responses.sqlite is not a database.
  ASSERT_EQ(testing::run_cli("grid -o " + p("grid.csv")).exit_code, 0);
  ASSERT_EQ(
      testing::run_cli("select --from " + p("grid.csv") + " --count 6 -o " + p("e.csv")).exit_code,
      0);
  ASSERT_EQ(testing::run_cli("triplets " + p("e.csv") + " -o " + p("t.csv")).exit_code, 0);
  std::filesystem::create_directories(dir / "web");
  testing::write_text(dir / "web" / "index.html", "<!doctype html>");
  setenv("BLENDMETRIC_WEB_DIR", p("web").c_str(), 1);
  const auto made = testing::run_cli("study create " + p("e.csv") + " " + p("t.csv") +
                                     " --image-size 64 -o " + p("st"));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  testing::write_text(dir / "st" / "responses.sqlite", std::string(4096, 'x'));
  expect_bad_input("study export " + p("st") + " -o " + p("r.csv"), "not a responses database",
                   dir / "r.csv");
}

}  // namespace
}  // namespace blendmetric

namespace blendmetric {
namespace {

TEST(BadFiles, AMetricWhoseDistancesOverflowIsRefused) {
  testing::TempDir dir;
  auto p = [&](const std::string& name) { return (dir / name).string(); };
  ASSERT_EQ(testing::run_cli("grid --step 0.5 -o " + p("e.csv")).exit_code, 0);
  // Weights of 1e308: every number finite, every distance not (55 terms of about 1e308).
  std::string mins, maxs, weights;
  for (int j = 0; j < 55; ++j) {
    const std::string sep = j ? ", " : "";
    mins += sep + "0";
    maxs += sep + "1e-300";
    weights += sep + "1e308";
  }
  // The names must be the paper's 55: take them from a features file's header.
  ASSERT_EQ(testing::run_cli("features --weights 0,0,0,0,0 -o " + p("f.csv")).exit_code, 0);
  const std::string text = testing::read_text(dir / "f.csv");
  const std::string header = text.substr(3, text.find('\n') - 3);  // after "id,"
  std::string names;
  size_t start = 0;
  while (start < header.size()) {
    const size_t comma = header.find(',', start);
    const std::string n =
        header.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    names += (names.empty() ? "\"" : ", \"") + n + "\"";
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  testing::write_text(dir / "m.json",
                      "{\"format\": \"blendmetric-metric\", \"version\": 1, \"feature_names\": [" +
                          names + "], \"ranges\": {\"min\": [" + mins + "], \"max\": [" + maxs +
                          "]}, \"weights\": [" + weights + "], \"lambda\": 0.1}");
  expect_bad_input("matrix " + p("e.csv") + " --metric " + p("m.json") + " -o " + p("d.csv"),
                   "overflows", dir / "d.csv");
}

}  // namespace
}  // namespace blendmetric
