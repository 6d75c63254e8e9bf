// An output that is one of the command's inputs, or lies in a rig or study folder it
// reads, is refused before anything is written: exit 2, one line, the input byte for
// byte unchanged (symlinks and ".." included).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "blendmetric/server/study_store.h"
#include "support/cli_runner.h"
#include "support/study_fixture.h"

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
  ASSERT_EQ(run_cli("features " + p("rig") + " --expressions " + p("e.csv") + " -o " + p("f.csv"))
                .exit_code,
            0);
  // blend into the rig's own neutral, directly and through ".." and a symlink.
  expect_refused("blend " + p("rig") + " --weights 0.1,0,0,0,0 -o " + p("rig") + "/neutral.obj",
                 dir / "rig" / "neutral.obj");
  expect_refused(
      "blend " + p("rig") + " --weights 0.1,0,0,0,0 -o " + p("rig") + "/../rig/neutral.obj",
      dir / "rig" / "neutral.obj");
  std::filesystem::create_directory_symlink(dir / "rig", dir / "link");
  expect_refused("blend " + p("rig") + " --weights 0.1,0,0,0,0 -o " + p("link") + "/neutral.obj",
                 dir / "rig" / "neutral.obj");
  // An output over its own input file.
  expect_refused("features " + p("rig") + " --expressions " + p("e.csv") + " -o " + p("e.csv"),
                 dir / "e.csv");
  expect_refused("matrix " + p("rig") + " " + p("e.csv") + " -o " + p("e.csv"), dir / "e.csv");
  testing::write_text(dir / "l.csv", "ref,a,c,r,votes_a,votes_c\n");
  expect_refused("learn --labels " + p("l.csv") + " --features " + p("f.csv") + " -o " + p("f.csv"),
                 dir / "f.csv");
  testing::write_text(dir / "r.csv",
                      "worker,hit,question,triplet,ref,a,c,choice,rt_ms,control,qualification\n");
  expect_refused("aggregate " + p("r.csv") + " -o " + p("r.csv"), dir / "r.csv");
  // Beside-outputs count too: matrix's SVG over an input named like it.
  testing::write_text(dir / "m.svg", "<svg/>");
  expect_refused(
      "matrix " + p("rig") + " " + p("e.csv") + " --metric " + p("m.svg") + " -o " + p("m.csv"),
      dir / "m.svg");
}

// A file that is no rig, given where the rig goes (an expressions CSV, a common slip), is
// reported as such, not as an output refused for lying in that file's folder.
TEST(OutputsOverInputs, AFileGivenAsTheRigIsNamedAsNoRig) {
  testing::TempDir dir;
  ASSERT_EQ(run_cli("grid --step 0.5 -o " + (dir / "e.csv").string()).exit_code, 0);
  const auto r =
      run_cli("features " + (dir / "e.csv").string() + " -o " + (dir / "f.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("e.csv: a rig is a folder"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "f.csv"));
  // A rig.json still guards its whole folder.
  ASSERT_EQ(run_cli("sample-face -o " + (dir / "rig").string()).exit_code, 0);
  expect_refused("features " + (dir / "rig" / "rig.json").string() + " --expressions " +
                     (dir / "e.csv").string() + " -o " + (dir / "rig" / "f.csv").string(),
                 dir / "rig" / "rig.json");
}

TEST(OutputsOverInputs, AStudyExportIntoItsStudyFolderIsRefused) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "st");
  testing::write_text(dir / "st" / "responses.sqlite", "keep me");
  expect_refused(
      "study export " + (dir / "st").string() + " -o " + (dir / "st" / "responses.sqlite").string(),
      dir / "st" / "responses.sqlite");
}

}  // namespace
}  // namespace blendmetric

namespace blendmetric {
namespace {

// A command that writes several files writes all or none: when a later one cannot be
// written (its name is an existing folder), the first is not left behind either.
TEST(OutputsTogether, ALaterOutputThatFailsLeavesNoEarlierOne) {
  testing::TempDir dir;
  auto p = [&](const char* name) { return (dir / name).string(); };
  ASSERT_EQ(run_cli("grid --step 0.5 -o " + p("e.csv")).exit_code, 0);
  std::filesystem::create_directories(dir / "m.svg");
  auto r = run_cli("matrix " + p("e.csv") + " --metric euclidean -o " + p("m.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "m.csv"));
  std::filesystem::create_directories(dir / "kept.assignment.csv");
  r = run_cli("prune " + p("e.csv") + " --metric euclidean --keep 2 -o " + p("kept.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "kept.csv"));
  // The simulated study gives responses to aggregate.
  ASSERT_EQ(run_cli("triplets " + p("e.csv") + " -o " + p("t.csv")).exit_code, 0);
  ASSERT_EQ(run_cli("simulate " + p("t.csv") + " --expressions " + p("e.csv") + " -o " + p("r.csv"))
                .exit_code,
            0);
  std::filesystem::create_directories(dir / "l.quality.json");
  r = run_cli("aggregate " + p("r.csv") + " -o " + p("l.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "l.csv"));
  // A study export and the qualification key beside it.
  testing::make_test_study(dir / "st");
  { const server::StudyStore created((dir / "st" / "responses.sqlite").string()); }
  std::filesystem::create_directories(dir / "x.qualification.csv");
  r = run_cli("study export " + p("st") + " -o " + p("x.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.csv"));
  std::filesystem::remove(dir / "x.qualification.csv");
  r = run_cli("study export " + p("st") + " -o " + p("x.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::read_text(dir / "x.qualification.csv"),
            testing::read_text(dir / "st" / "qualification.csv"));
  // Nothing temporary is left beside them.
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace blendmetric
