#include "blendmetric/server/adaptive_composer.h"

#include <cstdio>

#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/features/feature_table.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/study/adaptive_selection.h"

namespace blendmetric::server {
namespace fs = std::filesystem;

Eigen::MatrixXd adaptive_features(const fs::path& features_csv, const StudyConfig& config,
                                  const StudyPlan& plan) {
  if (!config.adaptive.enabled || plan.type != StudyType::kTriplet || !fs::exists(features_csv))
    return {};
  const FeatureTable t = read_feature_table(features_csv);
  Eigen::MatrixXd raw(static_cast<Eigen::Index>(plan.expression_ids.size()), t.values.cols());
  for (size_t i = 0; i < plan.expression_ids.size(); ++i) {
    const int row = t.index_of(plan.expression_ids[i]);
    if (row < 0)
      throw InputError(features_csv.string(), 0, "no row for '" + plan.expression_ids[i] + "'");
    raw.row(static_cast<Eigen::Index>(i)) = t.values.row(row);
  }
  return normalized_features(raw);
}

AdaptiveComposer::AdaptiveComposer(const StudyConfig& config, const StudyPlan& plan,
                                   Eigen::MatrixXd features)
    : config_(config), plan_(plan), features_(std::move(features)) {
  const size_t n = static_cast<size_t>(plan.items());
  votes_a_.assign(n, 0);
  votes_c_.assign(n, 0);
  assigned_votes_.assign(n, 0);
  uncertainty_.assign(n, 1.0);
}

bool AdaptiveComposer::enabled() const {
  return config_.adaptive.enabled && plan_.type == StudyType::kTriplet;
}

bool AdaptiveComposer::budget_left() const {
  long planned = 0;
  for (int v : assigned_votes_) planned += v;
  return planned <
         static_cast<long>(plan_.hits.votes_per_triplet) * static_cast<long>(plan_.triplets.size());
}

void AdaptiveComposer::count_assignment(const Hit& hit, int delta) {
  for (const HitQuestion& q : hit.questions) {
    if (!q.control) assigned_votes_[static_cast<size_t>(q.triplet)] += delta;
  }
}

void AdaptiveComposer::note_vote(const Hit& hit, int question, const std::string& choice) {
  if (plan_.type != StudyType::kTriplet) return;
  const HitQuestion& q = hit.questions.at(static_cast<size_t>(question - 1));
  if (q.control) return;
  const bool canonical_a = (choice == "a") != q.swapped;
  ++(canonical_a ? votes_a_ : votes_c_)[static_cast<size_t>(q.triplet)];
  ++answers_since_fit_;
}

std::optional<Hit> AdaptiveComposer::compose(const std::vector<char>* seen, int index,
                                             int composed) {
  if (!budget_left()) return std::nullopt;
  if (answers_since_fit_ >= config_.adaptive.refit_every && features_.rows() > 0) {
    MetricLearningOptions lo;
    uncertainty_ = current_uncertainty(features_, plan_.triplets, votes_a_, votes_c_, lo);
    answers_since_fit_ = 0;
  }
  const int per_hit = plan_.design.questions_per_hit - plan_.design.controls_per_hit;
  const std::vector<char> none(static_cast<size_t>(plan_.items()), 0);
  const std::vector<int> picked =
      pick_triplets(uncertainty_, assigned_votes_, seen ? *seen : none,
                    config_.adaptive.initial_votes, {per_hit, config_.adaptive.max_votes});
  if (static_cast<int>(picked.size()) < per_hit) return std::nullopt;
  char id[32];
  std::snprintf(id, sizeof id, "a%05d", composed + 1);
  Hit hit =
      compose_hit(picked, plan_.design, plan_.design.seed + static_cast<std::uint64_t>(index));
  hit.id = id;
  return hit;
}

}  // namespace blendmetric::server
