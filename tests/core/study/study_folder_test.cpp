#include "blendmetric/study/study_folder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "blendmetric/experiment/expression_grid.h"
#include "blendmetric/rig/expression_set.h"
#include "blendmetric/rig/sample_face.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

// A categorisation study shows the set and the seed faces. The set's data columns (a
// parametric description) are written for its own rows; a seed face has no value there,
// so its cells are empty (unknown), not 0.
TEST(StudyFolder, SeedFacesHaveNoValueInTheSetsDataColumns) {
  testing::TempDir dir;
  const Rig rig = make_sample_face();
  ExpressionSet e = select_uniform_by_distance(rig, expression_grid(rig, 0.1), 6);
  e.extra_names = {"emo_happy"};
  e.extra.resize(e.size(), 1);
  e.text_names = {"note"};
  for (int i = 0; i < e.size(); ++i) {
    e.extra(i, 0) = 0.1 * (i + 1);
    e.text.push_back({"face" + std::to_string(i)});
  }
  const std::filesystem::path web = dir / "web";
  std::filesystem::create_directories(web);
  testing::write_text(web / "index.html", "<!doctype html><title>test page</title>");
  StudyCreateOptions o;
  o.type = StudyType::kCategorisation;
  o.web_dir = web;
  o.features_csv = false;
  const StimulusRenderer placeholder = [](const Rig&, const ExpressionSet&,
                                          const std::vector<std::string>& names,
                                          const std::filesystem::path& out) {
    for (const auto& n : names) testing::write_text(out / n, "image " + n);
  };
  create_study(rig, e, {}, {}, o, placeholder, dir / "study");

  const ExpressionSet shown = read_expression_set(dir / "study" / "expressions.csv", rig);
  ASSERT_EQ(shown.size(), e.size() + static_cast<int>(o.seeds.size()));
  ASSERT_EQ(shown.extra_names, e.extra_names);
  for (int i = 0; i < shown.size(); ++i) {
    const int own = e.index_of(shown.ids[i]);
    if (own >= 0) {
      EXPECT_DOUBLE_EQ(shown.extra(i, 0), 0.1 * (own + 1)) << shown.ids[i];
      EXPECT_EQ(shown.text[i][0], "face" + std::to_string(own));
    } else {
      EXPECT_EQ(shown.ids[i].rfind("seed-", 0), 0u) << shown.ids[i];
      EXPECT_TRUE(std::isnan(shown.extra(i, 0))) << shown.ids[i] << ": " << shown.extra(i, 0);
      EXPECT_EQ(shown.text[i][0], "") << shown.ids[i];
    }
  }
}

}  // namespace
}  // namespace blendmetric
