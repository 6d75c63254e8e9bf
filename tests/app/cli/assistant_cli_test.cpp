// fit and prune end to end through the executable, and their bad input: one line on
// stderr, exit code 2, no output file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/rig/rig_io.h"
#include "support/cli_runner.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

using testing::run_cli;
using testing::TempDir;

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

struct Face {
  TempDir dir;
  std::string rig = (dir / "face").string();
  Face() {
    EXPECT_EQ(run_cli("sample-face -o " + rig).exit_code, 0);
    EXPECT_EQ(
        run_cli("blend " + rig + " --weights 0.3,0.1,0,0.25,0.05 -o " + (dir / "ref.obj").string())
            .exit_code,
        0);
  }
};

TEST(AssistantCli, FitAnObjReferenceReportsBothSolversAndWritesTheFace) {
  Face f;
  const auto r =
      run_cli("fit " + f.rig + " --reference " + (f.dir / "ref.obj").string() + " -o " +
              (f.dir / "fit.json").string() + " --write-obj " + (f.dir / "fitted.obj").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("learned from an AI-observer panel"),
            std::string::npos);  // the default metric
  const auto j = nlohmann::json::parse(testing::read_text(f.dir / "fit.json"));
  EXPECT_EQ(j["format"], "blendmetric-fit");
  const double truth[] = {0.3, 0.1, 0, 0.25, 0.05};
  const char* names[] = {"happy", "angry", "sad", "surprised", "bored"};
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(j["weights"][names[k]].get<double>(), truth[k], 1e-3) << names[k];
    EXPECT_NEAR(j["geometric"]["weights"][names[k]].get<double>(), truth[k], 1e-4) << names[k];
  }
  EXPECT_LE(j["perceptual"]["perceptual_distance"].get<double>(),
            j["perceptual"]["perceptual_distance_before"].get<double>());
  EXPECT_TRUE(j["geometric"]["perceptual_distance"].is_number());
  EXPECT_TRUE(j["perceptual"]["vertex_rms"].is_number());
  // The reference is the rig's own blend: the geometric start is the answer, no run made.
  EXPECT_EQ(j["perceptual"]["iterations"].get<int>(), 0);
  const Mesh fitted = read_mesh(f.dir / "fitted.obj");
  EXPECT_EQ(fitted.num_vertices(), load_rig(f.rig).num_vertices());
}

// Fit part of the face: --lock holds targets, --limit bounds them; fit.json records both.
TEST(AssistantCli, FitWithLockedAndLimitedTargets) {
  Face f;  // the reference is happy 0.3, angry 0.1, surprised 0.25, bored 0.05
  const auto r = run_cli("fit " + f.rig + " --reference " + (f.dir / "ref.obj").string() +
                         " --lock angry=0.2 --lock sad --limit happy=0:0.2 -o " +
                         (f.dir / "fit.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 targets locked"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(testing::read_text(f.dir / "fit.json"));
  for (const char* part : {"perceptual", "geometric"}) {
    EXPECT_EQ(j[part]["weights"]["angry"].get<double>(), 0.2) << part;
    EXPECT_EQ(j[part]["weights"]["sad"].get<double>(), 0.0) << part;
    EXPECT_LE(j[part]["weights"]["happy"].get<double>(), 0.2 + 1e-12) << part;
  }
  EXPECT_EQ(j["locked"]["angry"].get<double>(), 0.2);
  EXPECT_EQ(j["limits"]["happy"][1].get<double>(), 0.2);
  const auto err = run_cli("fit " + f.rig + " --reference " + (f.dir / "ref.obj").string() +
                           " --lock smirk -o " + (f.dir / "x.json").string());
  EXPECT_NE(err.err.find("--lock: 'smirk' matches no target"), std::string::npos) << err.err;
}

TEST(AssistantCli, FitAnotherRigsExpressionAndAnExpressionsRow) {
  Face f;
  // Another topology: the subdivided sample face as a rig folder.
  save_rig(testing::subdivided_rig(load_rig(f.rig)), f.dir / "fine");
  const auto r = run_cli("fit " + f.rig + " --reference " + (f.dir / "fine").string() +
                         " --weights 0.3,0.1,0,0.25,0.05 -o " + (f.dir / "a.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto a = nlohmann::json::parse(testing::read_text(f.dir / "a.json"));
  EXPECT_TRUE(a["geometric"].is_null());  // no vertex correspondence
  EXPECT_TRUE(a["perceptual"]["vertex_rms"].is_null());
  testing::write_text(f.dir / "e.csv", "id,happy,angry,sad,surprised,bored\nmix,0.2,0,0.3,0,0\n");
  const auto e = run_cli("fit " + f.rig + " --reference " + (f.dir / "e.csv").string() +
                         " --id mix --alpha 0.05 -o " + (f.dir / "b.json").string());
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto b = nlohmann::json::parse(testing::read_text(f.dir / "b.json"));
  EXPECT_EQ(b["alpha"].get<double>(), 0.05);
  EXPECT_NEAR(b["geometric"]["weights"]["sad"].get<double>(), 0.3, 1e-6);
}

TEST(AssistantCli, FitBadInputIsOneLineExitTwoAndNoOutput) {
  Face f;
  // Another topology without a neutral.
  save_rig(testing::subdivided_rig(load_rig(f.rig)), f.dir / "fine");
  testing::write_text(f.dir / "other.metric.json",
                      R"({"format": "blendmetric-metric", "version": 1, "feature_names": ["a", "b"],
                          "ranges": {"min": [0, 0], "max": [1, 1]}, "weights": [1, 1], "lambda": 0.1})");
  const std::string out = (f.dir / "bad.json").string();
  const std::string cases[] = {
      "--reference " + (f.dir / "fine" / "happy.obj").string(),
      "--reference " + (f.dir / "ref.obj").string() + " --metric " +
          (f.dir / "other.metric.json").string(),
      "--reference sample-face --weights 0.5,0.5,0.5,0,0",
      "--reference sample-face --weights 0.1,0.1",
      "--reference " + (f.dir / "ref.obj").string() + " --solver sideways",
      "--reference " + (f.dir / "ref.obj").string() + " --alpha -1",
      "--reference " + (f.dir / "fine").string() + " --weights 0.1,0,0,0,0 --solver geometric",
      "--reference " + (f.dir / "missing.csv").string() + " --id x",
      "--reference " + (f.dir / "ref.obj").string() + " --lock smirk",
      "--reference " + (f.dir / "ref.obj").string() + " --limit happy=0.5",
      "--reference " + (f.dir / "ref.obj").string() + " --limit happy=0:2",
  };
  for (const std::string& c : cases) {
    const auto r = run_cli("fit " + f.rig + " " + c + " -o " + out + " --write-obj " +
                           (f.dir / "bad.obj").string());
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << c << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c;
    EXPECT_FALSE(std::filesystem::exists(f.dir / "bad.obj")) << c;
  }
  const auto topo = run_cli("fit " + f.rig + " " + cases[0] + " -o " + out);
  EXPECT_NE(topo.err.find("no neutral of its own topology"), std::string::npos) << topo.err;
  const auto metric = run_cli("fit " + f.rig + " " + cases[1] + " -o " + out);
  EXPECT_NE(metric.err.find("another feature set"), std::string::npos) << metric.err;
  const auto weights = run_cli("fit " + f.rig + " " + cases[2] + " -o " + out);
  EXPECT_NE(weights.err.find("above 1"), std::string::npos) << weights.err;
  // With its own neutral the same mesh is a valid reference.
  const auto ok = run_cli("fit " + f.rig + " " + cases[0] + " --reference-neutral " +
                          (f.dir / "fine" / "neutral.obj").string() + " -o " + out);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(AssistantCli, PruneKeepsDistinctOnesAtZeroAndABudget) {
  Face f;
  testing::write_text(
      f.dir / "e.csv",
      "id,happy,angry,sad,surprised,bored\na,0.3,0,0,0,0\nb,0.3,0,0,0,0\nc,0,0,0,1,0\n"
      "d,0,0.5,0,0,0\ne,0,0,0,0,0\n");
  const auto r = run_cli("prune " + f.rig + " " + (f.dir / "e.csv").string() +
                         " --threshold 0 -o " + (f.dir / "kept.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("kept 4 of 5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("storage saved: 1 expressions"), std::string::npos) << r.out;
  EXPECT_EQ(read_csv(f.dir / "kept.csv").rows.size(), 4u);
  const CsvTable assignment = read_csv(f.dir / "kept.assignment.csv");
  ASSERT_EQ(assignment.rows.size(), 5u);
  EXPECT_EQ(assignment.rows[1][2], "a");  // b's representative
  const auto k = run_cli("prune " + f.rig + " " + (f.dir / "e.csv").string() + " --keep 2 -o " +
                         (f.dir / "k.csv").string());
  ASSERT_EQ(k.exit_code, 0) << k.err;
  EXPECT_EQ(read_csv(f.dir / "k.csv").rows.size(), 2u);
  for (const char* bad : {"", "--threshold 1 --keep 2", "--keep 9", "--threshold -1"}) {
    const auto b = run_cli("prune " + f.rig + " " + (f.dir / "e.csv").string() + " " + bad +
                           " -o " + (f.dir / "bad.csv").string());
    EXPECT_EQ(b.exit_code, 2) << bad;
    EXPECT_EQ(lines(b.err), 1) << bad << b.err;
    EXPECT_FALSE(std::filesystem::exists(f.dir / "bad.csv")) << bad;
  }
}

}  // namespace
}  // namespace blendmetric
