// An output that is one of the command's inputs, or lies in a rig or study folder it
// reads, is refused before anything is written: exit 2, one line, the input byte for
// byte unchanged (symlinks and ".." included).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "support/cli_runner.h"

namespace blendmetric {
namespace {

using testing::run_cli;

void expect_refused(const std::string& args, const std::filesystem::path& input) {
  const std::string before = testing::read_text(input);
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("input"), std::string::npos) << r.err;
  EXPECT_EQ(testing::read_text(input), before) << input;
}

TEST(OutputsOverInputs, AreRefusedAndTheInputIsKept) {
  testing::TempDir dir;
  auto p = [&](const char* name) { return (dir / name).string(); };
  ASSERT_EQ(run_cli("sample-face -o " + p("rig")).exit_code, 0);
  ASSERT_EQ(run_cli("grid " + p("rig") + " --step 0.5 -o " + p("e.csv")).exit_code, 0);
  ASSERT_EQ(run_cli("features " + p("rig") + " --expressions " + p("e.csv") + " -o " + p("f.csv")).exit_code, 0);
  // blend into the rig's own neutral, directly and through ".." and a symlink.
  expect_refused("blend " + p("rig") + " --weights 0.1,0,0,0,0 -o " + p("rig") + "/neutral.obj", dir / "rig" / "neutral.obj");
  expect_refused("blend " + p("rig") + " --weights 0.1,0,0,0,0 -o " + p("rig") + "/../rig/neutral.obj",
                 dir / "rig" / "neutral.obj");
  std::filesystem::create_directory_symlink(dir / "rig", dir / "link");
  expect_refused("blend " + p("rig") + " --weights 0.1,0,0,0,0 -o " + p("link") + "/neutral.obj", dir / "rig" / "neutral.obj");
  // An output over its own input file.
  expect_refused("features " + p("rig") + " --expressions " + p("e.csv") + " -o " + p("e.csv"), dir / "e.csv");
  expect_refused("matrix " + p("rig") + " " + p("e.csv") + " -o " + p("e.csv"), dir / "e.csv");
  testing::write_text(dir / "l.csv", "ref,a,c,r,votes_a,votes_c\n");
  expect_refused("learn --labels " + p("l.csv") + " --features " + p("f.csv") + " -o " + p("f.csv"), dir / "f.csv");
  testing::write_text(dir / "r.csv", "worker,hit,question,triplet,ref,a,c,choice,rt_ms,control,qualification\n");
  expect_refused("aggregate " + p("r.csv") + " -o " + p("r.csv"), dir / "r.csv");
  // Beside-outputs count too: matrix's SVG over an input named like it.
  testing::write_text(dir / "m.svg", "<svg/>");
  expect_refused("matrix " + p("rig") + " " + p("e.csv") + " --metric " + p("m.svg") + " -o " + p("m.csv"), dir / "m.svg");
}

TEST(OutputsOverInputs, AStudyExportIntoItsStudyFolderIsRefused) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "st");
  testing::write_text(dir / "st" / "responses.sqlite", "keep me");
  expect_refused("study export " + (dir / "st").string() + " -o " + (dir / "st" / "responses.sqlite").string(),
                 dir / "st" / "responses.sqlite");
}

}  // namespace
}  // namespace blendmetric
