// Judge mode's logic: a local triplet experiment (the paper's Fig. 5) on one person,
// recording each answer durably in the responses format before the next is shown.
#pragma once

#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "blendmetric/experiment/response_log.h"
#include "blendmetric/experiment/triplets.h"

namespace blendmetric::studio {

struct JudgeTrial {
  std::string triplet;        // triplet id
  int ref = 0, a = 0, c = 0;  // expression rows, a and c in the order SHOWN
};

class JudgeSession {
 public:
  // Shows `triplets` (ids `ids`) once each in a seeded random order with A and C sides
  // randomised; answers are appended to `responses` (created with its header when new)
  // as worker `worker`, hit `hit`. The session keeps its own copy of `set`, so a set
  // loaded meanwhile (a file dropped on the window) cannot change what the recorded
  // expression ids mean.
  JudgeSession(const ExpressionSet& set, const std::vector<Triplet>& triplets,
               const std::vector<std::string>& ids, const std::filesystem::path& responses,
               std::string worker, std::string hit, unsigned seed);

  // The trial to show, or nullptr when all are answered.
  const JudgeTrial* current() const;
  // Records the answer to current() ('a' or 'c': the panel SHOWN left or right) and
  // moves on; the row is on disk (fsynced) when this returns.
  void answer(char choice, double rt_ms);
  int answered() const { return next_; }
  int total() const { return static_cast<int>(trials_.size()); }
  const std::filesystem::path& responses_path() const { return log_->path(); }
  // The expressions the trials' rows index.
  const ExpressionSet& set() const { return set_; }

 private:
  ExpressionSet set_;
  std::vector<JudgeTrial> trials_;
  std::unique_ptr<ResponseLog> log_;
  std::string worker_, hit_;
  int next_ = 0;
};

}  // namespace blendmetric::studio
