// Adaptive HIT composition (study.json's "adaptive", triplet studies): the votes planned
// per triplet (questions of HITs in progress or done), the canonical votes answered, the
// uncertainty of each triplet under the metric re-fitted every refit_every answers
// (adaptive_selection.h), and new HITs of the least certain triplets a worker has not
// seen while the vote budget (votes_per_triplet x triplets) lasts. Plain in-memory state,
// no HTTP or SQLite; not thread-safe (AssignmentPolicy's lock guards it).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/experiment/hit_design.h"
#include "blendmetric/study/study_config.h"
#include "blendmetric/study/study_plan.h"

namespace blendmetric::server {

// The normalised features (plan.expression_ids x F) the adaptive fit learns on, read from
// `features_csv`; empty when adaptive mode is off, the study is not a triplet study or
// the file does not exist. Throws InputError when an expression has no row.
Eigen::MatrixXd adaptive_features(const std::filesystem::path& features_csv,
                                  const StudyConfig& config, const StudyPlan& plan);

class AdaptiveComposer {
 public:
  // `config` and `plan` must outlive the composer; `features` as adaptive_features
  // returns them (empty: no re-fit, every triplet equally uncertain).
  AdaptiveComposer(const StudyConfig& config, const StudyPlan& plan, Eigen::MatrixXd features);

  // Whether HITs are composed at all: adaptive mode in a triplet study.
  bool enabled() const;
  // Whether composing may go on: fewer votes planned than the budget.
  bool budget_left() const;

  // Takes a HIT given (+1) or given back (-1: released, withdrawn) and counts the votes
  // its originals (not controls) plan.
  void count_assignment(const Hit& hit, int delta);
  // Takes one HIT answer (question from 1, the choice as shown) and counts it as a
  // canonical vote for the next re-fit; controls and categorisation studies are ignored.
  void note_vote(const Hit& hit, int question, const std::string& choice);

  // Returns a new HIT (id "a00001" for composed HIT `composed`, from 0) of triplets the
  // worker has not seen (`seen` per triplet, null: none seen), re-fitting the metric first
  // when refit_every answers came since the last fit; nullopt when the budget is spent or
  // too few triplets are left. `index` is the HIT's index among all HITs (its seed).
  std::optional<Hit> compose(const std::vector<char>* seen, int index, int composed);

 private:
  const StudyConfig& config_;
  const StudyPlan& plan_;
  Eigen::MatrixXd features_;
  std::vector<int> votes_a_, votes_c_, assigned_votes_;
  std::vector<double> uncertainty_;
  long answers_since_fit_ = 0;
};

}  // namespace blendmetric::server
