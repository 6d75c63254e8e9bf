#include "support/study_fixture.h"

#include "blendmetric/experiment/expression_grid.h"
#include "blendmetric/experiment/triplets.h"
#include "blendmetric/rig/sample_face.h"
#include "blendmetric/study/study_folder.h"

namespace blendmetric::testing {

void make_test_study(const std::filesystem::path& dir, int votes, StudyType type, int expressions) {
  static const Rig rig = make_sample_face();
  const ExpressionSet e = select_uniform_by_distance(rig, expression_grid(rig, 0.1), expressions);
  const std::vector<Triplet> t = all_triplets(rig, e, 0.001);
  std::vector<std::string> ids;
  for (size_t i = 0; i < t.size(); ++i) ids.push_back("q" + std::to_string(i + 1));
  const std::filesystem::path web = dir.string() + "-web";
  std::filesystem::create_directories(web);
  write_text(web / "index.html", "<!doctype html><title>test page</title>");
  StudyCreateOptions o;
  o.type = type;
  o.design.votes_per_triplet = votes;
  o.web_dir = web;
  o.features_csv = true;
  const StimulusRenderer placeholder = [](const Rig&, const ExpressionSet&,
                                          const std::vector<std::string>& names,
                                          const std::filesystem::path& out) {
    for (const auto& n : names) write_text(out / n, "placeholder image " + n);
  };
  create_study(rig, e, t, ids, o, placeholder, dir);
  std::filesystem::remove_all(web);
}

}  // namespace blendmetric::testing
