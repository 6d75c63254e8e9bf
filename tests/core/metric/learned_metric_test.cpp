#include "blendmetric/metric/learned_metric.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/io/input_error.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

LearnedMetric small_metric() {
  LearnedMetric m;
  m.feature_names = {"disp_x.mean", "k_min.skew", "constant"};
  m.ranges.names = m.feature_names;
  m.ranges.min = Eigen::Vector3d(0, 10, 7);
  m.ranges.max = Eigen::Vector3d(2, 30, 7);  // the third feature never varied
  m.weights = Eigen::Vector3d(4, 1, 9);
  m.lambda = 0.1;
  m.observers = "simulated observers";
  m.rig_fingerprint = "0123456789abcdef";
  m.software = "blendmetric test";
  m.training = {812.25, 41, 0.0125, 3, 2033, true};
  return m;
}

std::string load_error(const std::string& text) {
  try {
    parse_metric(text, "bad/metric.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LearnedMetric, DistanceAppliesTheStoredRangesThenEquationSix) {
  const LearnedMetric m = small_metric();
  // Normalised differences (1, 1, 0): sqrt(4 * 1 + 1 * 1) = sqrt(5); the constant
  // feature contributes nothing whatever its raw values.
  EXPECT_NEAR(m.distance(Eigen::Vector3d(0, 10, 7), Eigen::Vector3d(2, 30, 100)), std::sqrt(5.0),
              1e-15);
  // Half the ranges: (0.5, 0.25) -> sqrt(4 * 0.25 + 0.0625).
  EXPECT_NEAR(m.distance(Eigen::Vector3d(1, 15, 0), Eigen::Vector3d(2, 20, 0)), std::sqrt(1.0625),
              1e-15);
  // Outside the training range the normalisation extrapolates (no clamping).
  EXPECT_NEAR(m.distance(Eigen::Vector3d(0, 10, 7), Eigen::Vector3d(4, 10, 7)), 4.0, 1e-15);
  const Eigen::Vector3d f(0.3, 12, 7);
  EXPECT_EQ(m.distance(f, f), 0.0);
  EXPECT_NEAR(m.distance_normalized(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 1, 0)),
              std::sqrt(2.0), 1e-15);
  EXPECT_THROW(m.distance(Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0)), InputError);
}

// A metric saved before the bend features: the paper's 55, the first 120 region
// features and two target weights. It loads on this build's layout, the bends inserted
// with weight 0, and gives the same distance.
TEST(LearnedMetric, AMetricFromBeforeTheBendFeaturesLoadsWithTheirWeightsZero) {
  testing::TempDir dir;
  const size_t old_count = kNumFeatures + kNumRegionFeaturesV2;
  LearnedMetric m;
  m.feature_names.assign(all_feature_names().begin(),
                         all_feature_names().begin() + static_cast<std::ptrdiff_t>(old_count));
  m.feature_names.push_back("jawOpen");
  m.feature_names.push_back("mouthSmile_L");
  const auto f = static_cast<Eigen::Index>(m.feature_names.size());
  m.ranges.names = m.feature_names;
  m.ranges.min = Eigen::VectorXd::LinSpaced(f, -1, 0);
  m.ranges.max = Eigen::VectorXd::LinSpaced(f, 1, 3);
  m.weights = Eigen::VectorXd::LinSpaced(f, 0.5, 2);
  m.lambda = 0.1;
  save_metric(m, dir / "old.json");
  const LearnedMetric loaded = load_metric(dir / "old.json");
  ASSERT_EQ(loaded.num_features(), kNumAllFeatures + 2);
  for (int j = 0; j < kNumAllFeatures; ++j)
    EXPECT_EQ(loaded.feature_names[static_cast<size_t>(j)],
              all_feature_names()[static_cast<size_t>(j)]);
  EXPECT_EQ(loaded.feature_names.back(), "mouthSmile_L");
  EXPECT_EQ(loaded.weights
                .segment(static_cast<Eigen::Index>(old_count),
                         kNumAllFeatures - static_cast<Eigen::Index>(old_count))
                .cwiseAbs()
                .maxCoeff(),
            0.0);
  EXPECT_EQ(loaded.weights.tail(2), m.weights.tail(2));
  // The same distance between two feature vectors, the bends' entries set to anything.
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(f, 0, 1),
                        b = Eigen::VectorXd::LinSpaced(f, 2, -1);
  auto widen = [&](const Eigen::VectorXd& v, double fill) {
    Eigen::VectorXd w = Eigen::VectorXd::Constant(loaded.num_features(), fill);
    w.head(static_cast<Eigen::Index>(old_count)) = v.head(static_cast<Eigen::Index>(old_count));
    w.tail(2) = v.tail(2);
    return w;
  };
  EXPECT_NEAR(loaded.distance(widen(a, 5), widen(b, -7)), m.distance(a, b), 1e-12);
  // A metric on other features is left as it is.
  save_metric(small_metric(), dir / "small.json");
  EXPECT_EQ(load_metric(dir / "small.json").num_features(), 3);
}

TEST(LearnedMetric, SaveLoadRoundTripIsExact) {
  testing::TempDir dir;
  LearnedMetric m = small_metric();
  m.weights[1] = 1.0 / 3.0;  // not a short decimal
  m.ranges.min[0] = -0.1;
  save_metric(m, dir / "metric.json");
  const LearnedMetric back = load_metric(dir / "metric.json");
  EXPECT_EQ(back.feature_names, m.feature_names);
  EXPECT_EQ(back.ranges.names, m.feature_names);
  EXPECT_EQ(back.ranges.min, m.ranges.min);
  EXPECT_EQ(back.ranges.max, m.ranges.max);
  EXPECT_EQ(back.weights, m.weights);
  EXPECT_EQ(back.lambda, m.lambda);
  EXPECT_EQ(back.observers, m.observers);
  EXPECT_EQ(back.rig_fingerprint, m.rig_fingerprint);
  EXPECT_EQ(back.software, m.software);
  EXPECT_EQ(back.training.objective, m.training.objective);
  EXPECT_EQ(back.training.iterations, 41);
  EXPECT_EQ(back.training.seconds, m.training.seconds);
  EXPECT_EQ(back.training.nonzero, 3);
  EXPECT_EQ(back.training.tuples, 2033);
  EXPECT_TRUE(back.training.converged);

  const auto j = nlohmann::json::parse(testing::read_text(dir / "metric.json"));
  EXPECT_EQ(j["format"], "blendmetric-metric");
  EXPECT_EQ(j["version"], 1);
  // Only the file itself is left: the temporary was renamed into place.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

// A metric with a metric for other meshes (version 3) keeps both exactly, and the nested
// one is checked like the top level, its errors naming the nested field.
TEST(LearnedMetric, AMetricForOtherMeshesRoundTripsAndIsCheckedFieldByField) {
  using nlohmann::json;
  testing::TempDir dir;
  LearnedMetric m = small_metric();
  LearnedMetric other = small_metric();
  other.weights = Eigen::Vector3d(0, 2.5, 0);
  other.observers = "other observers";
  m.mesh_fingerprint = "fedcba9876543210";
  m.other_meshes = std::make_shared<const LearnedMetric>(other);
  save_metric(m, dir / "metric.json");
  const LearnedMetric back = load_metric(dir / "metric.json");
  EXPECT_EQ(back.mesh_fingerprint, "fedcba9876543210");
  ASSERT_NE(back.other_meshes, nullptr);
  EXPECT_EQ(back.other_meshes->weights, other.weights);
  EXPECT_EQ(back.other_meshes->observers, "other observers");
  EXPECT_EQ(back.other_meshes->other_meshes, nullptr);
  EXPECT_EQ(back.weights, m.weights);
  const json valid = json::parse(testing::read_text(dir / "metric.json"));
  EXPECT_EQ(valid["version"], 3);
  EXPECT_EQ(valid["other_meshes"]["version"], 1);  // a min-max metric of its own

  // Without either field a metric is written as before.
  LearnedMetric plain = small_metric();
  save_metric(plain, dir / "plain.json");
  EXPECT_EQ(json::parse(testing::read_text(dir / "plain.json"))["version"], 1);
  EXPECT_FALSE(json::parse(testing::read_text(dir / "plain.json")).contains("other_meshes"));

  struct Case {
    const char* field;
    void (*mutate)(json&);
  };
  const Case cases[] = {
      {"other_meshes.weights[1]", [](json& j) { j["other_meshes"]["weights"][1] = -1; }},
      {"other_meshes.format", [](json& j) { j["other_meshes"]["format"] = "x"; }},
      {"other_meshes.ranges.min", [](json& j) { j["other_meshes"]["ranges"].erase("min"); }},
      {"other_meshes.training.tuples",
       [](json& j) { j["other_meshes"]["training"]["tuples"] = -3; }},
      {"mesh_fingerprint", [](json& j) { j.erase("mesh_fingerprint"); }},
      {"other_meshes", [](json& j) { j.erase("other_meshes"); }},
      {"other_meshes", [](json& j) { j["version"] = 2; }},
      {"other_meshes.other_meshes", [](json& j) { j["other_meshes"]["other_meshes"] = j; }},
      {"other_meshes", [](json& j) { j["other_meshes"] = 5; }},
  };
  for (const Case& c : cases) {
    json j = valid;
    c.mutate(j);
    const std::string error = load_error(j.dump());
    EXPECT_NE(error.find(std::string("bad/metric.json: field '") + c.field + "'"),
              std::string::npos)
        << c.field << ": " << error;
  }
  // Saving refuses the same inconsistencies.
  LearnedMetric half = small_metric();
  half.mesh_fingerprint = "fedcba9876543210";
  EXPECT_THROW(save_metric(half, dir / "half.json"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "half.json"));
}

TEST(LearnedMetric, OptionalFieldsMayBeLeftOut) {
  const LearnedMetric m = parse_metric(
      R"({"format": "blendmetric-metric", "version": 1, "feature_names": ["a", "b"],
          "ranges": {"min": [0, 0], "max": [1, 1]}, "weights": [1, 1], "lambda": 0})",
      "uniform.json");
  EXPECT_EQ(m.num_features(), 2);
  EXPECT_EQ(m.rig_fingerprint, "");
  EXPECT_NEAR(m.distance(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)), std::sqrt(2.0), 1e-15);
}

TEST(LearnedMetric, InvalidMetricIsNotSavedAndLeavesTheOldFile) {
  testing::TempDir dir;
  const LearnedMetric good = small_metric();
  save_metric(good, dir / "metric.json");
  const std::string before = testing::read_text(dir / "metric.json");
  LearnedMetric bad = good;
  bad.weights[2] = -1;
  EXPECT_THROW(save_metric(bad, dir / "metric.json"), InputError);
  bad = good;
  bad.weights[0] = std::nan("");
  EXPECT_THROW(save_metric(bad, dir / "metric.json"), InputError);
  EXPECT_EQ(testing::read_text(dir / "metric.json"), before);
  EXPECT_THROW(save_metric(good, dir / "missing-folder" / "metric.json"), InputError);
}

TEST(LearnedMetric, BadFilesNameTheFileAndField) {
  using nlohmann::json;
  testing::TempDir dir;
  save_metric(small_metric(), dir / "metric.json");
  const json valid = json::parse(testing::read_text(dir / "metric.json"));
  struct Case {
    const char* field;  // expected in the message
    void (*mutate)(json&);
  };
  const Case cases[] = {
      {"format", [](json& j) { j["format"] = "blendmetric-rig"; }},
      {"format", [](json& j) { j.erase("format"); }},
      {"version", [](json& j) { j["version"] = 4; }},
      {"version", [](json& j) { j["version"] = "1"; }},
      {"feature_names", [](json& j) { j["feature_names"] = "abc"; }},
      {"feature_names[1]", [](json& j) { j["feature_names"][1] = 5; }},
      {"feature_names", [](json& j) { j["feature_names"][1] = j["feature_names"][0]; }},
      {"feature_names", [](json& j) { j["feature_names"] = json::array(); }},
      {"weights", [](json& j) { j.erase("weights"); }},
      {"weights", [](json& j) { j["weights"].erase(2); }},
      {"weights[1]", [](json& j) { j["weights"][1] = -0.5; }},
      {"weights[1]", [](json& j) { j["weights"][1] = nullptr; }},  // how NaN is written
      {"weights[0]", [](json& j) { j["weights"][0] = "4"; }},
      {"ranges", [](json& j) { j["ranges"] = json::array(); }},
      {"ranges.max", [](json& j) { j["ranges"].erase("max"); }},
      {"ranges.min", [](json& j) { j["ranges"]["min"].push_back(1); }},
      {"ranges[0]", [](json& j) { j["ranges"]["min"][0] = 3; }},  // min > max
      {"lambda", [](json& j) { j["lambda"] = -0.1; }},
      {"lambda", [](json& j) { j.erase("lambda"); }},
      {"objective", [](json& j) { j["objective"] = "low"; }},
      {"training.iterations", [](json& j) { j["training"]["iterations"] = -1; }},
      {"training.converged", [](json& j) { j["training"]["converged"] = 1; }},
      {"rig_fingerprint", [](json& j) { j["rig_fingerprint"] = 12; }},
      {"provenance.observers", [](json& j) { j["provenance"]["observers"] = json::array(); }},
  };
  for (const Case& c : cases) {
    json j = valid;
    c.mutate(j);
    const std::string error = load_error(j.dump());
    EXPECT_NE(error.find("bad/metric.json: "), std::string::npos) << c.field << ": " << error;
    EXPECT_NE(error.find(std::string("field '") + c.field + "'"), std::string::npos)
        << c.field << ": " << error;
  }
  // The untouched document loads, so each failure above is the mutation's.
  EXPECT_EQ(load_error(valid.dump()), "");
  // A literal NaN is not JSON.
  std::string text = valid.dump();
  text.replace(text.find("\"lambda\":0.1"), 12, "\"lambda\":NaN");
  EXPECT_NE(load_error(text).find("invalid JSON"), std::string::npos);
  EXPECT_NE(load_error("[1, 2]").find("JSON object"), std::string::npos);
  testing::write_text(dir / "truncated.json", valid.dump().substr(0, 40));
  try {
    load_metric(dir / "truncated.json");
    ADD_FAILURE() << "truncated file loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated.json"), std::string::npos);
  }
  EXPECT_THROW(load_metric(dir / "absent.json"), InputError);
}

}  // namespace
}  // namespace blendmetric
