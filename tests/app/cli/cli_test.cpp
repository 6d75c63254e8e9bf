// The blendmetric command line end to end: a round trip through sample-face, blend
// and features, and every bad-input case ending with one line, exit code 2 and no output.
#include <gtest/gtest.h>

#include <cstdio>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/features/feature_ranges_io.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/rig/rig_io.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

using testing::expect_bad_input;
using testing::run_cli;
using testing::TempDir;

TEST(Cli, VersionAndHelp) {
  const auto v = run_cli("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("blendmetric "), std::string::npos);
  for (const char* sub : {"sample-face", "info", "blend", "features", "curvature", "saliency"}) {
    const auto h = run_cli(std::string(sub) + " --help");
    EXPECT_EQ(h.exit_code, 0) << sub;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, RoundTripSampleFaceBlendFeatures) {
  TempDir dir;
  ASSERT_EQ(run_cli("sample-face -o " + (dir / "face").string()).exit_code, 0);
  const Rig rig = load_rig(dir / "face");
  ASSERT_EQ(rig.num_targets(), 5);
  const auto info = run_cli("info " + (dir / "face").string());
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_NE(info.out.find("targets        5"), std::string::npos);
  EXPECT_NE(info.out.find("constraint     simplex"), std::string::npos);

  // blend writes Eq. 1 of the saved rig.
  const auto b = run_cli("blend " + (dir / "face").string() + " --weights 0.5,0,0,0.25,0 -o " +
                         (dir / "mix.obj").string());
  ASSERT_EQ(b.exit_code, 0) << b.err;
  Eigen::VectorXd w(5);
  w << 0.5, 0, 0, 0.25, 0;
  const Mesh mix = read_mesh(dir / "mix.obj");
  EXPECT_LT((mix.vertices - blend(rig, w)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(mix.polygon_indices, rig.neutral.polygon_indices);
  // The same weights by name write the same face; a misspelt name is a one-line error.
  const auto named =
      run_cli("blend " + (dir / "face").string() + " --weights happy=0.5,surprised=0.25 -o " +
              (dir / "named.obj").string());
  ASSERT_EQ(named.exit_code, 0) << named.err;
  EXPECT_EQ(testing::read_text(dir / "named.obj"), testing::read_text(dir / "mix.obj"));
  const auto misspelt = run_cli("blend " + (dir / "face").string() + " --weights hapy=0.5 -o " +
                                (dir / "bad.obj").string());
  EXPECT_EQ(misspelt.exit_code, 2);
  EXPECT_NE(misspelt.err.find("--weights: 'hapy' matches no target"), std::string::npos)
      << misspelt.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.obj"));

  // features of an expressions file: header, ids, and the values the library computes.
  testing::write_text(dir / "e.csv",
                      "id,happy,angry,sad,surprised,bored\nn,0,0,0,0,0\nx,0.5,0,0,0.25,0\n");
  // distance takes the set's ids for --a and --b, the same as their weights given.
  const auto by_id = run_cli("distance " + (dir / "face").string() + " --expressions " +
                             (dir / "e.csv").string() + " --a n --b x");
  ASSERT_EQ(by_id.exit_code, 0) << by_id.err;
  const auto by_weights =
      run_cli("distance " + (dir / "face").string() + " --a neutral --b happy=0.5,surprised=0.25");
  ASSERT_EQ(by_weights.exit_code, 0) << by_weights.err;
  EXPECT_EQ(by_id.out, by_weights.out);
  EXPECT_NE(by_id.out.find("parametric  0.559017"), std::string::npos) << by_id.out;  // |(.5,.25)|
  const auto no_id = run_cli("distance " + (dir / "face").string() + " --expressions " +
                             (dir / "e.csv").string() + " --a n --b y");
  EXPECT_EQ(no_id.exit_code, 2);
  EXPECT_NE(no_id.err.find("--b: 'y' is no id of "), std::string::npos) << no_id.err;
  const auto f = run_cli("features " + (dir / "face").string() + " --expressions " +
                         (dir / "e.csv").string() + " -o " + (dir / "f.csv").string());
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const CsvTable t = read_csv(dir / "f.csv");
  ASSERT_EQ(t.header.size(), 56u);
  EXPECT_EQ(t.header[0], "id");
  EXPECT_EQ(t.header[1], "disp_x.mean");
  EXPECT_EQ(t.header[55], "saliency.median");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][0], "x");
  FeatureExtractor fx(rig);
  const Eigen::VectorXd expected = fx.compute(w);
  for (int j = 0; j < kNumFeatures; ++j) {
    EXPECT_NEAR(t.number(1, j + 1), expected[j], 1e-9 * (1 + std::abs(expected[j])))
        << t.header[j + 1];
  }
  // The neutral has zero displacement.
  EXPECT_EQ(t.number(0, 1), 0.0);

  // --normalize maps each feature to [0, 1] over the rows and saves the ranges.
  const auto fn = run_cli("features " + (dir / "face").string() + " --expressions " +
                          (dir / "e.csv").string() + " --normalize --ranges-out " +
                          (dir / "r.json").string() + " -o " + (dir / "fn.csv").string());
  ASSERT_EQ(fn.exit_code, 0) << fn.err;
  const CsvTable tn = read_csv(dir / "fn.csv");
  for (int j = 1; j <= kNumFeatures; ++j) {
    EXPECT_GE(tn.number(0, j), 0.0);
    EXPECT_LE(tn.number(1, j), 1.0);
  }
  const FeatureRanges saved = load_feature_ranges(dir / "r.json");
  ASSERT_EQ(static_cast<int>(saved.names.size()), kNumFeatures);
  EXPECT_EQ(saved.names.front(), t.header[1]);
  const double min0 = std::min(t.number(0, 1), t.number(1, 1));
  EXPECT_NEAR(saved.min[0], min0, 1e-12 * (1 + std::abs(min0)));

  // curvature and saliency of the blended OBJ, one row per vertex.
  ASSERT_EQ(run_cli("curvature " + (dir / "mix.obj").string() + " -o " + (dir / "k.csv").string())
                .exit_code,
            0);
  const CsvTable k = read_csv(dir / "k.csv");
  EXPECT_EQ(k.header, (std::vector<std::string>{"vertex", "k_min", "k_max", "mean", "gaussian"}));
  EXPECT_EQ(static_cast<int>(k.rows.size()), rig.num_vertices());
  ASSERT_EQ(run_cli("saliency " + (dir / "mix.obj").string() + " -o " + (dir / "s.csv").string())
                .exit_code,
            0);
  EXPECT_EQ(static_cast<int>(read_csv(dir / "s.csv").rows.size()), rig.num_vertices());
}

// An output given as the standard output gets the output alone (the messages go to
// standard error), whether stdout is a file or a pipe, and /dev/stdout stays a link
// (an atomic rename onto it used to replace it with a file, printing nothing).
TEST(Cli, AnOutputToStandardOutputIsTheOutputAlone) {
  const auto file = run_cli("blend --weights 0.3,0,0,0,0 -o /dev/stdout");
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_NE(file.out.find("\nv "), std::string::npos) << file.out.substr(0, 200);
  EXPECT_EQ(file.out.find("wrote"), std::string::npos);
  EXPECT_NE(file.err.find("wrote"), std::string::npos) << file.err;
  // Through a pipe (popen: run_cli's own redirections would apply to a pipeline's end).
  std::FILE* pipe = ::popen(
      (std::string(BLENDMETRIC_CLI) + " blend --weights 0.3,0,0,0,0 -o /dev/stdout 2>/dev/null")
          .c_str(),
      "r");
  ASSERT_NE(pipe, nullptr);
  std::string piped;
  char buffer[4096];
  for (size_t got; (got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    piped.append(buffer, got);
  EXPECT_EQ(::pclose(pipe), 0);
  EXPECT_EQ(piped, file.out) << "the same mesh through a pipe as into a file";
  const auto csv = run_cli("features --weights 0,0.5,0,0,0 --output=/dev/stdout");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("id,disp_x.mean", 0), 0u) << csv.out.substr(0, 200);
  EXPECT_TRUE(std::filesystem::is_symlink("/dev/stdout"));
}

// A command that writes files beside its output (matrix: an SVG heat map) sent to a
// stream writes the output alone, says on stderr what it left out, and never creates a
// file under /dev (before: /dev/null.svg appeared, and -o /dev/stdout printed the CSV
// and then failed with exit 2 on /dev/fd/N.svg).
TEST(Cli, SideOutputsOfAStreamOutputAreLeftOutAndSaid) {
  TempDir dir;
  ASSERT_EQ(run_cli("grid --step 0.5 -o " + (dir / "g.csv").string()).exit_code, 0);
  const std::string grid = (dir / "g.csv").string();
  const auto to_stdout = run_cli("matrix " + grid + " --metric euclidean -o /dev/stdout");
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  EXPECT_EQ(to_stdout.out.rfind("id,g01,g02", 0), 0u) << to_stdout.out.substr(0, 100);
  EXPECT_NE(to_stdout.err.find("the SVG heat map not written: the output /dev/stdout is a stream"),
            std::string::npos)
      << to_stdout.err;
  EXPECT_NE(to_stdout.err.find("written to /dev/stdout\n"), std::string::npos) << to_stdout.err;
  const auto to_null = run_cli("matrix " + grid + " --metric euclidean -o /dev/null");
  ASSERT_EQ(to_null.exit_code, 0) << to_null.err;
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status("/dev/null.svg")));
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status("/dev/stdout.svg")));
  // Into a file the heat map is there as before.
  ASSERT_EQ(
      run_cli("matrix " + grid + " --metric euclidean -o " + (dir / "m.csv").string()).exit_code,
      0);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "m.svg"));
}

// Runs a failing command: exit code 2, exactly one line on stderr containing `needle`,
// and no file at `output` (nor a temporary beside it).
TEST(Cli, BadInputGivesOneLineExitTwoAndNoOutput) {
  TempDir dir;
  ASSERT_EQ(run_cli("sample-face -o " + (dir / "face").string()).exit_code, 0);
  const std::string face = (dir / "face").string();
  const auto out = dir / "out" / "result.csv";
  std::filesystem::create_directories(out.parent_path());
  const std::string o = " -o " + out.string();

  testing::write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 x\nf 1 2 3\n");
  expect_bad_input("curvature " + (dir / "bad.obj").string() + o,
                   "bad.obj:3: bad vertex coordinate 'x'", out);
  testing::write_text(dir / "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expect_bad_input("curvature " + (dir / "range.obj").string() + o,
                   "range.obj:4: face index 9 out of range", out);
  testing::write_text(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_bad_input("saliency " + (dir / "nan.obj").string() + o, "nan.obj:2: non-finite", out);
  testing::write_text(dir / "empty.obj", "# nothing\n");
  expect_bad_input("curvature " + (dir / "empty.obj").string() + o,
                   "empty.obj: mesh has no vertices", out);
  expect_bad_input("curvature " + (dir / "missing.obj").string() + o,
                   "missing.obj: cannot open file", out);

  expect_bad_input("features " + face + " --weights 0.5,0.5" + o,
                   "--weights: expected 5 weights, got 2", out);
  expect_bad_input("features " + face + " --weights 0.5,0.5,0.5,0,0" + o,
                   "above 1 (the rig's constraint is simplex)", out);
  expect_bad_input("features " + face + " --weights 0.5,-1,0,0,0" + o, "outside [0,1]", out);
  expect_bad_input(
      "blend " + face + " --weights 0.5,x,0,0,0 -o " + (dir / "out" / "f.obj").string(),
      "'x' is not a finite number", dir / "out" / "f.obj");

  // A misspelt target is refused (its weights would read as 0); other columns are data.
  testing::write_text(dir / "e.csv", "id,Happy,smirk\na,0.1,0.2\n");
  expect_bad_input("features " + face + " --expressions " + (dir / "e.csv").string() + o,
                   "e.csv:1: column 'Happy' is not a target of rig", out);
  testing::write_text(dir / "e2.csv", "id,happy\na,0.1\nb,1.5\n");
  expect_bad_input("features " + face + " --expressions " + (dir / "e2.csv").string() + o,
                   "e2.csv:3:", out);

  // A target whose vertex count differs from the neutral's.
  std::filesystem::copy(face, dir / "face2", std::filesystem::copy_options::recursive);
  testing::write_text(dir / "face2" / "sad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_bad_input("info " + (dir / "face2").string(), "sad.obj: target 'sad' has 3 vertices", out);
  expect_bad_input("features " + (dir / "nowhere").string() + " --weights 0" + o,
                   "no such rig folder", out);
}

TEST(Cli, DegenerateTrianglesAndIsolatedVerticesGiveFiniteFields) {
  TempDir dir;
  // A fan with a zero-area triangle (repeated position) and an isolated vertex.
  testing::write_text(dir / "d.obj",
                      "v 0 0 0\nv 1 0 0\nv 1 1 0.2\nv 0 1 0\nv 1 1 0.2\nv 5 5 5\n"
                      "f 1 2 3\nf 1 3 4\nf 2 3 5\nf 1 2 2\n");
  ASSERT_EQ(run_cli("curvature " + (dir / "d.obj").string() + " -o " + (dir / "k.csv").string())
                .exit_code,
            0);
  ASSERT_EQ(
      run_cli("saliency " + (dir / "d.obj").string() + " -o " + (dir / "s.csv").string()).exit_code,
      0);
  const CsvTable k = read_csv(dir / "k.csv");  // read_csv's number() rejects NaN/inf
  for (size_t r = 0; r < k.rows.size(); ++r) {
    for (int c = 1; c < 5; ++c) EXPECT_NO_THROW(k.number(r, c));
  }
  const CsvTable s = read_csv(dir / "s.csv");
  for (size_t r = 0; r < s.rows.size(); ++r) EXPECT_NO_THROW(s.number(r, 1));
}

}  // namespace
}  // namespace blendmetric
