// study create / study export / study import / cblearn-triplets / simulate-study through the
// command line, and their bad-input cases (one line, exit code 2, no output).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "blendmetric/experiment/responses.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/study/study_plan.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

using testing::run_cli;
using testing::TempDir;
using testing::write_text;

TEST(CollectionCli, StudyCreateWithGivenImagesAndItsBadInput) {
  TempDir dir;
  auto p = [&](const std::string& name) { return (dir / name).string(); };
  ASSERT_EQ(run_cli("grid -o " + p("grid.csv")).exit_code, 0);
  ASSERT_EQ(run_cli("select --from " + p("grid.csv") + " --count 6 -o " + p("e.csv")).exit_code, 0);
  ASSERT_EQ(run_cli("triplets " + p("e.csv") + " -o " + p("t.csv")).exit_code, 0);
  std::filesystem::create_directories(dir / "web");
  write_text(dir / "web" / "index.html", "<!doctype html>");
  setenv("BLENDMETRIC_WEB_DIR", p("web").c_str(), 1);
  // Without --stimuli the renderer draws every face (PNG files, one per expression).
  const auto rendered =
      run_cli("study create " + p("e.csv") + " " + p("t.csv") + " --image-size 96 -o " + p("r"));
  ASSERT_EQ(rendered.exit_code, 0) << rendered.err;
  const StudyPlan rplan = read_study_plan(dir / "r" / "plan.json");
  ASSERT_EQ(rplan.stimuli.size(), 6u);
  for (const std::string& name : rplan.stimuli) {
    EXPECT_EQ(testing::read_text(dir / "r" / "stimuli" / name).substr(0, 8), "\x89PNG\r\n\x1a\n")
        << name;
  }
  EXPECT_NE(testing::read_text(dir / "r" / "stimuli" / rplan.stimuli[0]),
            testing::read_text(dir / "r" / "stimuli" / rplan.stimuli[5]))
      << "different expressions, different images";
  EXPECT_EQ(
      run_cli("study create " + p("e.csv") + " " + p("t.csv") + " --image-size 9 -o " + p("r2"))
          .exit_code,
      2);
  EXPECT_FALSE(std::filesystem::exists(dir / "r2"));
  // A missing image names the file.
  std::filesystem::create_directories(dir / "img");
  const CsvTable e = read_csv(dir / "e.csv");
  for (size_t i = 0; i + 1 < e.rows.size(); ++i)
    write_text(dir / "img" / (e.rows[i][0] + ".png"), "png");
  const auto missing = run_cli("study create " + p("e.csv") + " " + p("t.csv") + " --stimuli " +
                               p("img") + " -o " + p("study"));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find(e.rows.back()[0] + ".png"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "study"));
  write_text(dir / "img" / (e.rows.back()[0] + ".png"), "png");
  const auto ok = run_cli("study create " + p("e.csv") + " " + p("t.csv") + " --stimuli " +
                          p("img") + " --votes 4 -o " + p("study"));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("4 workers per HIT"), std::string::npos) << ok.out;
  const StudyPlan plan = read_study_plan(dir / "study" / "plan.json");
  EXPECT_EQ(plan.hits.votes_per_triplet, 4);
  EXPECT_EQ(testing::read_text(dir / "study" / "stimuli" / plan.stimuli[0]), "png");
  // Categorisation needs the seed targets' images too.
  const auto cat = run_cli("study create --type categorisation " + p("e.csv") + " - --stimuli " +
                           p("img") + " -o " + p("cat"));
  EXPECT_EQ(cat.exit_code, 2);
  EXPECT_NE(cat.err.find("seed-happy.png"), std::string::npos) << cat.err;
  // Export before anything was served.
  const auto ex = run_cli("study export " + p("study") + " -o " + p("r.csv"));
  EXPECT_EQ(ex.exit_code, 2);
  EXPECT_NE(ex.err.find("responses.sqlite"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "r.csv"));
  unsetenv("BLENDMETRIC_WEB_DIR");
}

TEST(CollectionCli, CblearnTripletsPutTheMajorityChoiceSecond) {
  TempDir dir;
  write_text(dir / "labels.csv", "ref,a,c,r,votes_a,votes_c\nx,y,z,1,3,1\ny,z,x,0,1,4\n");
  const auto r = run_cli("cblearn-triplets " + (dir / "labels.csv").string() + " -o " +
                         (dir / "t.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // ids by first appearance: x 0, y 1, z 2. Row 1: x nearer y than z; row 2: y nearer x than z.
  EXPECT_EQ(testing::read_text(dir / "t.csv"), "anchor,near,far\n0,1,2\n1,0,2\n");
  EXPECT_EQ(testing::read_text(dir / "t.ids.csv"), "index,id\n0,x\n1,y\n2,z\n");
  write_text(dir / "bad.csv", "ref,a,c,r\nx,y,z,2\n");
  EXPECT_EQ(
      run_cli("cblearn-triplets " + (dir / "bad.csv").string() + " -o " + (dir / "u.csv").string())
          .exit_code,
      2);
}

TEST(CollectionCli, StudyImportWritesResponsesThatAggregateReads) {
  TempDir dir;
  auto p = [&](const std::string& name) { return (dir / name).string(); };
  // Three assignments of a three-question HIT; question 3 repeats question 1 swapped.
  const std::string header =
      "HITId,WorkerId,AssignmentId,WorkTimeInSeconds,Input.triplet_1,Input.ref_1,Input.a_1,"
      "Input.c_1,Input.triplet_2,Input.ref_2,Input.a_2,Input.c_2,Input.triplet_3,Input.ref_3,"
      "Input.a_3,Input.c_3,Input.control_3,Answer.choice_1,Answer.choice_2,Answer.choice_3\n";
  const std::string q = "t0,e0,e1,e2,t1,e3,e4,e5,t0,e0,e2,e1,1,";
  write_text(dir / "batch.csv", header + "H1,W1,A1,60," + q + "a,c,c\n" + "H1,W2,A2,75," + q +
                                    "a,a,c\n" + "H1,W3,A3,58," + q + "a,c,c\n");
  const auto ok = run_cli("study import --mturk " + p("batch.csv") + " -o " + p("r.csv"));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("9 responses"), std::string::npos) << ok.out;
  const auto rows = read_responses(dir / "r.csv");
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(rows[4].worker, "W2");
  EXPECT_EQ(rows[4].hit, "A2");
  EXPECT_EQ(rows[4].question, 2);
  EXPECT_EQ(rows[4].chosen(), "e4");
  EXPECT_TRUE(rows[8].control);
  const auto agg = run_cli("aggregate " + p("r.csv") + " -o " + p("labels.csv"));
  ASSERT_EQ(agg.exit_code, 0) << agg.err;
  const CsvTable labels = read_csv(dir / "labels.csv");
  EXPECT_EQ(labels.rows.size(), 2u);

  // jsPsych data of our page (consent trial ignored).
  write_text(dir / "lab.csv",
             "\"rt\",\"response\",\"trial_type\",\"worker\",\"hit\",\"question\",\"triplet\","
             "\"ref\",\"a\",\"c\",\"control\",\"phase\",\"choice\"\r\n"
             "\"900\",\"0\",\"html-button-response\",\"\",\"\",\"\",\"\",\"\",\"\",\"\",\"\","
             "\"consent\",\"\"\r\n"
             "\"812\",\"\",\"blendmetric-triplet\",\"P1\",\"h1\",\"1\",\"t0\",\"e0\",\"e1\","
             "\"e2\",\"0\",\"hit\",\"a\"\r\n");
  const auto lab = run_cli("study import --jspsych " + p("lab.csv") + " -o " + p("j.csv"));
  ASSERT_EQ(lab.exit_code, 0) << lab.err;
  const auto jrows = read_responses(dir / "j.csv");
  ASSERT_EQ(jrows.size(), 1u);
  EXPECT_EQ(jrows[0].rt_ms, 812);

  // Bad input: exit code 2, one line naming file, line and column, no output.
  write_text(dir / "bad.csv", header + "H1,W1,A1,60," + q + "a,b,c\n");
  const auto bad = run_cli("study import --mturk " + p("bad.csv") + " -o " + p("out.csv"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find(p("bad.csv") + ":2: column 'Answer.choice_2'"), std::string::npos)
      << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.csv"));
  EXPECT_EQ(run_cli("study import -o " + p("out.csv")).exit_code, 2);
  EXPECT_EQ(run_cli("study import --mturk " + p("batch.csv") + " --jspsych " + p("lab.csv") +
                    " -o " + p("out.csv"))
                .exit_code,
            2);
  EXPECT_EQ(run_cli("study import --jspsych " + p("batch.csv") + " -o " + p("out.csv")).exit_code,
            2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.csv"));
}

TEST(CollectionCli, SimulateStudyWritesBothCurves) {
  TempDir dir;
  const auto r =
      run_cli("simulate-study --adaptive --random --budget 400 --checkpoint 100 --repeats 2 -o " +
              (dir / "sim").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("SIMULATED"), std::string::npos);
  const CsvTable t = read_csv(dir / "sim" / "accuracy.csv");
  ASSERT_EQ(t.rows.size(), 8u);  // 4 checkpoints x 2 strategies
  for (size_t i = 0; i < t.rows.size(); ++i) {
    const double acc = t.number(i, t.require_column("test_accuracy_mean"));
    EXPECT_GT(acc, 0.6) << "a metric learned on simulated votes beats chance";
    EXPECT_LE(acc, 1.0);
  }
  EXPECT_NE(testing::read_text(dir / "sim" / "accuracy.svg").find("adaptive (simulated observers)"),
            std::string::npos);
  EXPECT_EQ(run_cli("simulate-study -o " + (dir / "x").string()).exit_code, 2)
      << "needs a strategy";
}

}  // namespace
}  // namespace blendmetric
