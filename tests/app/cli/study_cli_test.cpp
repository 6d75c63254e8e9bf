// The experiment pipeline through the command line: grid -> select -> triplets ->
// simulate -> aggregate -> features -> learn -> matrix/distance -> evaluate, and the
// one-command `experiment` report; plus the bad-input cases of the learning steps.
#include <gtest/gtest.h>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/features/region_features.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/judgments/labels.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/sample_face.h"
#include "support/cli_runner.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

using testing::run_cli;
using testing::TempDir;

TEST(StudyCli, StepByStepPipeline) {
  TempDir dir;
  auto p = [&](const char* name) { return (dir / name).string(); };
  const auto g = run_cli("grid --step 0.1 -o " + p("grid.csv"));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_NE(g.out.find("3003 weight vectors"), std::string::npos);
  ASSERT_EQ(run_cli("select --from " + p("grid.csv") + " --count 12 -o " + p("e.csv")).exit_code,
            0);
  const auto t = run_cli("triplets " + p("e.csv") + " -o " + p("t.csv"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const CsvTable triplets = read_csv(dir / "t.csv");
  EXPECT_LE(triplets.rows.size(), 12u * 55u);  // 12 * C(11, 2)
  ASSERT_EQ(run_cli("simulate " + p("t.csv") + " --expressions " + p("e.csv") +
                    " --votes 8 --observers 60 -o " + p("r.csv"))
                .exit_code,
            0);
  EXPECT_TRUE(std::filesystem::exists(dir / "r.qualification.csv"));
  const auto a =
      run_cli("aggregate " + p("r.csv") + " --triplets " + p("t.csv") + " -o " + p("labels.csv"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("rejected"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "labels.quality.json"));
  ASSERT_EQ(run_cli("features --expressions " + p("e.csv") + " -o " + p("f.csv")).exit_code, 0);
  const auto l =
      run_cli("learn --labels " + p("labels.csv") + " --features " + p("f.csv") +
              " --rig sample-face --observers 'simulated observers' -o " + p("metric.json"));
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_NE(l.out.find("weights non-zero"), std::string::npos);
  const LearnedMetric m = load_metric(dir / "metric.json");
  EXPECT_EQ(m.observers, "simulated observers");
  // Without --observers the labels' quality report names them (every worker simulated);
  // given, --observers wins.
  ASSERT_EQ(run_cli("learn --labels " + p("labels.csv") + " --features " + p("f.csv") + " -o " +
                    p("named.json"))
                .exit_code,
            0);
  EXPECT_EQ(load_metric(dir / "named.json").observers, "simulated observers");
  ASSERT_EQ(run_cli("learn --labels " + p("labels.csv") + " --features " + p("f.csv") +
                    " --observers 'lab panel' -o " + p("named.json"))
                .exit_code,
            0);
  EXPECT_EQ(load_metric(dir / "named.json").observers, "lab panel");
  EXPECT_EQ(m.num_features(), 55);
  EXPECT_FALSE(m.rig_fingerprint.empty());
  // Region-aware learning with and without the Euclidean floor: the same learned weights,
  // the whole-face modes raised by exactly the floor; a negative floor is refused.
  ASSERT_EQ(
      run_cli("features --expressions " + p("e.csv") + " --feature-set regions -o " + p("fr.csv"))
          .exit_code,
      0);
  const std::string region_learn = "learn --labels " + p("labels.csv") + " --features " +
                                   p("fr.csv") +
                                   " --rig sample-face --scaling rig-span --weigh regions";
  ASSERT_EQ(run_cli(region_learn + " -o " + p("m0.json")).exit_code, 0);
  const auto lf = run_cli(region_learn + " --euclidean-floor 8 -o " + p("m8.json"));
  ASSERT_EQ(lf.exit_code, 0) << lf.err;
  const LearnedMetric m0 = load_metric(dir / "m0.json"), m8 = load_metric(dir / "m8.json");
  ASSERT_EQ(m8.num_features(), m0.num_features());
  int floored = 0;
  for (int j = 0; j < m8.num_features(); ++j) {
    const bool face = m8.feature_names[static_cast<size_t>(j)].rfind("region.face.shape.", 0) == 0;
    floored += face;
    EXPECT_NEAR(m8.weights[j], m0.weights[j] + (face ? 8.0 : 0.0), 1e-12)
        << m8.feature_names[static_cast<size_t>(j)];
  }
  EXPECT_EQ(floored, kRegionModes);
  // A metric for the sample face's mesh with one for other meshes (--other-meshes): the
  // sample face gets the learned metric, a remeshed copy of it the other one, and the
  // output says which.
  const auto lo = run_cli(region_learn + " --euclidean-floor 8 --other-meshes " + p("m0.json") +
                          " -o " + p("mo.json"));
  ASSERT_EQ(lo.exit_code, 0) << lo.err;
  const LearnedMetric mo = load_metric(dir / "mo.json");
  ASSERT_NE(mo.other_meshes, nullptr);
  EXPECT_EQ(mo.weights, m8.weights);
  EXPECT_EQ(mo.other_meshes->weights, m0.weights);
  save_rig(testing::subdivided_rig(make_sample_face()), dir / "remeshed");
  auto perceptual = [&](const std::string& rig, const char* metric) {
    const auto r = run_cli("distance " + rig + " --metric " + p(metric) +
                           " --a neutral --b happy=0.75,sad=0.25");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out.substr(0, r.out.find('\n'));
  };
  const std::string own = perceptual("sample-face", "mo.json");
  EXPECT_EQ(own.find("other meshes"), std::string::npos) << own;
  EXPECT_EQ(own, perceptual("sample-face", "m8.json"));
  const std::string remeshed = perceptual(p("remeshed"), "mo.json");
  EXPECT_NE(remeshed.find("; its metric for other meshes"), std::string::npos) << remeshed;
  const auto mat = run_cli("matrix " + p("remeshed") + " " + p("e.csv") + " --metric " +
                           p("mo.json") + " -o " + p("dmo.csv"));
  ASSERT_EQ(mat.exit_code, 0) << mat.err;
  EXPECT_NE(mat.out.find("its metric for other meshes"), std::string::npos) << mat.out;
  const auto mat_own =
      run_cli("matrix " + p("e.csv") + " --metric " + p("mo.json") + " -o " + p("dmo2.csv"));
  ASSERT_EQ(mat_own.exit_code, 0) << mat_own.err;
  EXPECT_EQ(mat_own.out.find("other meshes"), std::string::npos) << mat_own.out;
  const std::string m0_there = perceptual(p("remeshed"), "m0.json");
  EXPECT_EQ(remeshed.substr(0, remeshed.find('(')), m0_there.substr(0, m0_there.find('(')));
  // --other-meshes needs --rig, and a metric with its own metric for other meshes cannot
  // be one: exit 2, no file.
  const auto no_rig = run_cli("learn --labels " + p("labels.csv") + " --features " + p("fr.csv") +
                              " --other-meshes " + p("m0.json") + " -o " + p("mx.json"));
  EXPECT_EQ(no_rig.exit_code, 2);
  EXPECT_NE(no_rig.err.find("--other-meshes"), std::string::npos) << no_rig.err;
  const auto nested =
      run_cli(region_learn + " --other-meshes " + p("mo.json") + " -o " + p("mx.json"));
  EXPECT_EQ(nested.exit_code, 2);
  EXPECT_NE(nested.err.find("mo.json"), std::string::npos) << nested.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "mx.json"));
  // --without: the five statistics of an attribute get no weight; with --weigh regions
  // (no statistics to drop) or a name that is no attribute it is refused.
  const std::string all_learn = "learn --labels " + p("labels.csv") + " --features " + p("fr.csv") +
                                " --rig sample-face --scaling rig-span --weigh all";
  ASSERT_EQ(run_cli(all_learn + " -o " + p("mall.json")).exit_code, 0);
  ASSERT_EQ(run_cli(all_learn + " --without saliency,k_mean -o " + p("mw.json")).exit_code, 0);
  const LearnedMetric mall = load_metric(dir / "mall.json"), mw = load_metric(dir / "mw.json");
  double kept = 0, dropped = 0;
  for (int j = 0; j < kNumFeatures; ++j) {
    const std::string& name = mall.feature_names[static_cast<size_t>(j)];
    const bool gone = name.rfind("saliency.", 0) == 0 || name.rfind("k_mean.", 0) == 0;
    if (gone) {
      EXPECT_EQ(mw.weights[j], 0.0) << name;
    }
    (gone ? dropped : kept) += mall.weights[j];
  }
  EXPECT_GT(dropped, 0.0);  // without --without they are weighed, so the check can fail
  EXPECT_GT(kept, 0.0);
  for (const std::string& bad :
       {region_learn + " --without saliency", all_learn + " --without salience"}) {
    const auto r = run_cli(bad + " -o " + p("mx.json"));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--without"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "mx.json"));
  EXPECT_EQ(
      run_cli("evaluate " + p("e.csv") + " --labels " + p("labels.csv") + " --without normals")
          .exit_code,
      2);
  EXPECT_EQ(run_cli(region_learn + " --euclidean-floor -1 -o " + p("mneg.json")).exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "mneg.json"));
  // The floor is on region features: refused with the paper's 55 alone.
  const auto paper_floor = run_cli("learn --labels " + p("labels.csv") + " --features " +
                                   p("f.csv") + " --euclidean-floor 8 -o " + p("mpaper.json"));
  EXPECT_EQ(paper_floor.exit_code, 2);
  EXPECT_NE(paper_floor.err.find("--euclidean-floor"), std::string::npos) << paper_floor.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "mpaper.json"));
  EXPECT_EQ(run_cli("evaluate " + p("e.csv") + " --labels " + p("labels.csv") +
                    " --features paper --euclidean-floor 8")
                .exit_code,
            2);
  for (const char* metric : {"euclidean", "parametric", "dominant", "uniform"}) {
    const auto r = run_cli("matrix " + p("e.csv") + " --metric " + metric + " -o " + p("d.csv"));
    ASSERT_EQ(r.exit_code, 0) << metric << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "d.svg"));
  }
  const auto mm =
      run_cli("matrix " + p("e.csv") + " --metric " + p("metric.json") + " -o " + p("dp.csv"));
  ASSERT_EQ(mm.exit_code, 0) << mm.err;
  const CsvTable d = read_csv(dir / "dp.csv");
  ASSERT_EQ(d.rows.size(), 12u);
  EXPECT_EQ(d.number(3, 4), 0.0);             // diagonal
  EXPECT_EQ(d.number(2, 5), d.number(4, 3));  // symmetric
  const auto dist =
      run_cli("distance --metric " + p("metric.json") + " --a 0.5,0,0,0,0 --b 0,0.5,0,0,0");
  ASSERT_EQ(dist.exit_code, 0) << dist.err;
  EXPECT_NE(dist.out.find("perceptual"), std::string::npos);
  const auto ev = run_cli("evaluate " + p("e.csv") + " --labels " + p("labels.csv") +
                          " --repeats 3 -o " + p("t1.csv"));
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  EXPECT_NE(ev.out.find("labels.csv: by simulated observers"), std::string::npos) << ev.out;
  const CsvTable t1 = read_csv(dir / "t1.csv");
  ASSERT_EQ(t1.rows.size(), 6u);
  for (size_t r = 0; r < 6; ++r) {
    EXPECT_GE(t1.number(r, 1), 0.0);
    EXPECT_LE(t1.number(r, 1), 1.0);
  }
  // --train-share: a larger share of the expressions trains on more triplets; a share
  // outside (0, 1) is refused.
  auto trained = [&](const std::string& share) {
    const auto r = run_cli("evaluate " + p("e.csv") + " --labels " + p("labels.csv") +
                           " --hold-out expressions --repeats 2 --train-share " + share);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const size_t at = r.out.find("on average ");
    return at == std::string::npos ? -1 : std::stoi(r.out.substr(at + 11));
  };
  EXPECT_GT(trained("0.7"), trained("0.5"));
  const auto bad =
      run_cli("evaluate " + p("e.csv") + " --labels " + p("labels.csv") + " --train-share 1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--train-share"), std::string::npos) << bad.err;
}

TEST(StudyCli, ExperimentWritesTheReport) {
  TempDir dir;
  const auto r =
      run_cli("experiment --count 14 --votes 6 --repeats 2 -o " + (dir / "report").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"index.html", "table1.csv", "table2.csv", "table1.svg", "weights.svg",
                        "heatmap_perceptual.svg", "mds_perceptual.svg", "metric.json", "labels.csv",
                        "quality.json", "clustering.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "report" / f)) << f;
  }
  const std::string html = testing::read_text(dir / "report" / "index.html");
  EXPECT_NE(html.find("SIMULATED observers"), std::string::npos);
  EXPECT_NE(html.find("Perceptual + parametric"), std::string::npos);
  // Running again replaces the earlier report; a folder with other content is refused.
  EXPECT_EQ(run_cli("experiment --count 14 --votes 6 --repeats 2 -o " + (dir / "report").string())
                .exit_code,
            0);
  std::filesystem::create_directories(dir / "mine");
  testing::write_text(dir / "mine" / "notes.txt", "keep me");
  const auto refused =
      run_cli("experiment --count 14 --votes 6 --repeats 2 -o " + (dir / "mine").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(testing::read_text(dir / "mine" / "notes.txt"), "keep me");
}

TEST(StudyCli, LearningBadInput) {
  TempDir dir;
  auto p = [&](const char* name) { return (dir / name).string(); };
  ASSERT_EQ(run_cli("grid --step 0.25 -o " + p("g.csv")).exit_code, 0);
  ASSERT_EQ(run_cli("select --from " + p("g.csv") + " --count 6 -o " + p("e.csv")).exit_code, 0);
  ASSERT_EQ(run_cli("features --expressions " + p("e.csv") + " -o " + p("f.csv")).exit_code, 0);
  const CsvTable e = read_csv(dir / "e.csv");
  const std::string a = e.rows[0][0], b = e.rows[1][0], c = e.rows[2][0];
  testing::write_text(dir / "unknown.csv",
                      "ref,a,c,r,votes_a,votes_c\n" + a + "," + b + ",nobody,1,3,1\n");
  auto check = [&](const std::string& args, const std::string& needle) {
    const auto r = run_cli(args + " -o " + p("m.json"));
    EXPECT_EQ(r.exit_code, 2) << args << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
  };
  check("learn --labels " + p("unknown.csv") + " --features " + p("f.csv"),
        "unknown expression id 'nobody'");
  // A features file with a missing column, and one with NaN.
  const std::string f = testing::read_text(dir / "f.csv");
  testing::write_text(dir / "missing.csv", "id,disp_x.mean\n" + a + ",0.1\n");
  testing::write_text(dir / "good.csv", "ref,a,c,r\n" + a + "," + b + "," + c + ",1\n");
  check("learn --labels " + p("good.csv") + " --features " + p("missing.csv"),
        "missing column 'disp_x.var'");
  std::string with_nan = f;
  const size_t pos = with_nan.find('\n', with_nan.find('\n') + 1);  // end of the first data row
  with_nan.insert(pos, "x");
  testing::write_text(dir / "nan.csv", with_nan);
  check("learn --labels " + p("good.csv") + " --features " + p("nan.csv"),
        "is not a finite number");
  testing::write_text(dir / "empty.csv", "ref,a,c,r\n");
  check("learn --labels " + p("empty.csv") + " --features " + p("f.csv"), "no labels");
  check("evaluate " + p("e.csv") + " --labels " + p("good.csv"), "too few");
}

}  // namespace
}  // namespace blendmetric
