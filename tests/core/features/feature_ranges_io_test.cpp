#include "blendmetric/features/feature_ranges_io.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "blendmetric/io/input_error.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

FeatureRanges three_ranges() {
  FeatureRanges r;
  r.names = {"disp_x.mean", "k_min.skew", "constant"};
  r.min = Eigen::Vector3d(0, -1.0 / 3.0, 7);
  r.max = Eigen::Vector3d(2, 30.125, 7);
  return r;
}

std::string parse_error(const std::string& text) {
  try {
    parse_feature_ranges(text, "r.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FeatureRangesFile, RoundTripsExactlyWithItsScaling) {
  testing::TempDir dir;
  for (FeatureScaling scaling : {FeatureScaling::kMinMax, FeatureScaling::kRigSpan}) {
    FeatureRanges r = three_ranges();
    r.scaling = scaling;
    save_feature_ranges(r, dir / "r.json");
    const FeatureRanges back = load_feature_ranges(dir / "r.json");
    EXPECT_EQ(back.names, r.names);
    EXPECT_EQ(back.min, r.min);  // shortest exact form: bit for bit
    EXPECT_EQ(back.max, r.max);
    EXPECT_EQ(back.scaling, scaling);
  }
}

TEST(FeatureRangesFile, EveryBadFieldIsOneErrorNamingFileAndField) {
  testing::TempDir dir;
  save_feature_ranges(three_ranges(), dir / "r.json");
  const nlohmann::json valid = nlohmann::json::parse(testing::read_text(dir / "r.json"));
  EXPECT_EQ(valid["format"], "blendmetric-feature-ranges");
  EXPECT_EQ(parse_error(valid.dump()), "");
  struct Case {
    std::string message;
    void (*mutate)(nlohmann::json&);
  };
  const Case cases[] = {
      {"r.json: field 'format': must be \"blendmetric-feature-ranges\"",
       [](nlohmann::json& j) { j["format"] = "x"; }},
      {"r.json: field 'version': missing", [](nlohmann::json& j) { j.erase("version"); }},
      {"r.json: field 'version': must be in [1, 1]", [](nlohmann::json& j) { j["version"] = 2; }},
      {"r.json: field 'features[1].min': must be a number",
       [](nlohmann::json& j) { j["features"][1]["min"] = "0"; }},
      {"r.json: field 'features[2].name': missing",
       [](nlohmann::json& j) { j["features"][2].erase("name"); }},
      {"r.json: field 'features[0].mean': unknown key",
       [](nlohmann::json& j) { j["features"][0]["mean"] = 1; }},
      {"r.json: field 'features[0]': min is greater than max",
       [](nlohmann::json& j) { j["features"][0]["min"] = 5; }},
      {"r.json: field 'scaling': must be \"min-max\" or \"rig-span\"",
       [](nlohmann::json& j) { j["scaling"] = "z"; }},
  };
  for (const Case& c : cases) {
    nlohmann::json j = valid;
    c.mutate(j);
    EXPECT_EQ(parse_error(j.dump()), c.message);
  }
  EXPECT_EQ(parse_error("[1]"), "r.json: the top level must be a JSON object");
  EXPECT_EQ(parse_error("{").rfind("r.json: invalid JSON: ", 0), 0u);
}

}  // namespace
}  // namespace blendmetric
