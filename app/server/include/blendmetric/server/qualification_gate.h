// The qualification test of a triplet study (plan.json's qualification items, answered
// before the HIT): whose practice answers match the key, who must still take the test,
// and who was screened out. Plain in-memory state, no HTTP or SQLite; not thread-safe
// (AssignmentPolicy's lock guards it).
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>

#include "blendmetric/study/study_plan.h"

namespace blendmetric::server {

class QualificationGate {
 public:
  // `plan` must outlive the gate.
  explicit QualificationGate(const StudyPlan& plan) : plan_(plan) {}

  // Whether the study has a test at all: a triplet study with qualification items.
  bool applies() const;
  // Whether `worker` must pass the test before answering HIT questions.
  bool required(const std::string& worker) const;
  // Takes a worker's practice answers (question from 1 -> choice); nullopt while an item
  // is unanswered, then whether every answer is the key's.
  std::optional<bool> result(const std::map<int, std::string>& answers) const;

  // Records that `worker` passed (qualified), failed with the gate off (goes on to the
  // HIT, not counted as qualified; aggregation's qualification rule decides later) or
  // failed with the gate on (screened out).
  void pass(const std::string& worker) { qualified_.insert(worker); }
  void let_through(const std::string& worker) { let_through_.insert(worker); }
  void screen_out(const std::string& worker) { screened_.insert(worker); }
  bool screened_out(const std::string& worker) const { return screened_.count(worker) > 0; }
  size_t qualified_count() const { return qualified_.size(); }
  size_t screened_count() const { return screened_.size(); }

 private:
  const StudyPlan& plan_;
  std::set<std::string> qualified_, let_through_, screened_;
};

}  // namespace blendmetric::server
