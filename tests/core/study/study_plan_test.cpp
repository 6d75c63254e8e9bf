#include "blendmetric/study/study_plan.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "blendmetric/io/input_error.h"
#include "blendmetric/study/study_config.h"
#include "support/cli_runner.h"
#include "support/study_fixture.h"

namespace blendmetric {
namespace {

using testing::TempDir;

TEST(StudyPlan, CreatedFolderHasEveryFileAndThePlanReadsBack) {
  TempDir tmp;
  testing::make_test_study(tmp / "s", 3);
  for (const char* f :
       {"study.json", "plan.json", "expressions.csv", "triplets.csv", "hit_plan.csv",
        "qualification.csv", "features.csv", "web/index.html", "web/study-data.js"}) {
    EXPECT_TRUE(std::filesystem::exists(tmp / "s" / f)) << f;
  }
  const StudyPlan p = read_study_plan(tmp / "s" / "plan.json");
  EXPECT_EQ(p.expression_ids.size(), 8u);
  EXPECT_EQ(p.hits.votes_per_triplet, 3);
  EXPECT_EQ(p.qualification.size(), 5u);
  for (const std::string& s : p.stimuli)
    EXPECT_TRUE(std::filesystem::exists(tmp / "s" / "stimuli" / s)) << s;
  for (const Hit& h : p.hits.hits) {
    EXPECT_EQ(h.questions.size(), 12u);
    int controls = 0;
    for (const HitQuestion& q : h.questions) controls += q.control;
    EXPECT_EQ(controls, 2);
  }
  // The page's HIT names expression ids as shown, with A and C swapped where planned.
  const auto j = nlohmann::json::parse(hit_json(p, p.hits.hits[0]));
  const HitQuestion& q0 = p.hits.hits[0].questions[0];
  const Triplet& t = p.triplets[static_cast<size_t>(q0.triplet)];
  EXPECT_EQ(j["questions"][0]["a"], p.expression_ids[q0.swapped ? t.c : t.a]);
  // The server's copy of the qualification items has no answers.
  EXPECT_EQ(qualification_json(p, false).find("answer"), std::string::npos);
  EXPECT_NE(qualification_json(p, true).find("answer"), std::string::npos);
  EXPECT_THROW(testing::make_test_study(tmp / "s", 3), InputError)
      << "an existing study folder is not replaced";
}

TEST(StudyPlan, MalformedPlansAreOneLineInputErrors) {
  TempDir tmp;
  testing::make_test_study(tmp / "s", 2);
  const std::string good = testing::read_text(tmp / "s" / "plan.json");
  auto j = nlohmann::json::parse(good);
  auto with = [&](auto edit) {
    auto k = j;
    edit(k);
    return k.dump();
  };
  EXPECT_THROW(parse_study_plan("{", "p"), InputError);
  EXPECT_THROW(parse_study_plan(with([](auto& k) { k["triplets"][0][1] = 99; }), "p"), InputError);
  EXPECT_THROW(parse_study_plan(with([](auto& k) { k["hits"][0]["questions"][0][0] = -1; }), "p"),
               InputError);
  EXPECT_THROW(parse_study_plan(with([](auto& k) { k["stimuli"][0] = "../../etc/passwd"; }), "p"),
               InputError);
  EXPECT_THROW(parse_study_plan(with([](auto& k) { k["hits"][0]["questions"][0][2] = 5; }), "p"),
               InputError)
      << "a control repeating a later question";
  EXPECT_THROW(parse_study_plan(with([](auto& k) { k["version"] = "1"; }), "p"), InputError);
  EXPECT_NO_THROW(parse_study_plan(good, "p"));
}

TEST(StudyConfig, RoundTripsAndRejectsUnknownOrMistypedKeys) {
  const StudyConfig c = default_study_config(StudyType::kCategorisation, 3);
  const StudyConfig back = parse_study_config(study_config_json(c), "study.json");
  EXPECT_EQ(back.completion.code, c.completion.code);
  EXPECT_EQ(back.type, StudyType::kCategorisation);
  EXPECT_EQ(back.instructions, c.instructions);
  auto j = nlohmann::json::parse(study_config_json(c));
  j["completion"]["redirekt_url"] = "x";
  try {
    parse_study_config(j.dump(), "study.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("completion.redirekt_url"), std::string::npos) << e.what();
  }
  j = nlohmann::json::parse(study_config_json(c));
  j["hit_timeout_minutes"] = "30";
  EXPECT_THROW(parse_study_config(j.dump(), "study.json"), InputError);
  j = nlohmann::json::parse(study_config_json(c));
  j["completion"]["redirect_url"] = "javascript:alert(1)";
  EXPECT_THROW(parse_study_config(j.dump(), "study.json"), InputError);
}

// study.json and plan.json report a bad field the way metric.json does.
TEST(StudyConfig, ErrorsNameFileAndFieldInTheOneFormat) {
  const StudyConfig c = default_study_config(StudyType::kTriplet, 3);
  auto error = [](const nlohmann::json& j) {
    try {
      parse_study_config(j.dump(), "study.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto j = nlohmann::json::parse(study_config_json(c));
  j["completion"]["redirekt_url"] = "x";
  EXPECT_EQ(error(j), "study.json: field 'completion.redirekt_url': unknown key");
  j = nlohmann::json::parse(study_config_json(c));
  j["adaptive"]["max_votes"] = 0;
  EXPECT_EQ(error(j), "study.json: field 'adaptive.max_votes': must be in [1, 100000]");
  j = nlohmann::json::parse(study_config_json(c));
  j["instructions"][1] = 3;
  EXPECT_EQ(error(j), "study.json: field 'instructions[1]': must be a string");
  j = nlohmann::json::parse(study_config_json(c));
  j["completion"] = 3;
  EXPECT_EQ(error(j), "study.json: field 'completion': must be an object");
}

}  // namespace
}  // namespace blendmetric
