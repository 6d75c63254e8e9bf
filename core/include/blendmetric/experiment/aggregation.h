// Quality control and aggregation of crowd responses into triplet labels (paper
// sections 3.4 and 4.1). The paper's four rules, each switchable, in this order:
//
//  (a) qualification: a worker must answer every item of the qualification test, all
//      correctly; other workers are excluded with all their HITs. Not applicable (and
//      reported as skipped) when there is no answer key or no qualification rows.
//  (b) response time: the paper rejects "a HIT whose response time is less than the
//      standard deviation of the response times". Read here as: a HIT's time is the sum
//      of rt_ms over all its questions (controls included); the threshold is the sample
//      standard deviation (n - 1) of these totals over all HITs of workers who passed
//      (a) and whose HIT times are complete; a HIT with total < threshold is rejected.
//      A HIT with any unknown rt_ms is not judged by this rule (counted); when no HIT
//      has a complete time, or fewer than two do, the rule is skipped and reported.
//  (c) controls: a control is consistent when it picks the same expression as its
//      original (the same panel letter would be inconsistent, A and C being swapped). A
//      HIT is rejected when at least `inconsistent_controls_to_reject` (2: "both") of
//      its controls are inconsistent; a HIT with fewer controls than that cannot be
//      rejected by this rule (counted). No controls at all: not applicable, reported.
//  (d) a worker with `rejected_hits_to_drop_worker` (3) or more HITs rejected by (b) or
//      (c) is dropped with all of their HITs.
//
// A "HIT" is one worker's submission (the pair worker, hit). The votes are the
// non-control, non-qualification responses of accepted HITs of kept workers, mapped to
// the canonical orientation of the triplet list: a showing with a and c exchanged
// counts its 'a' choice for canonical C. Labels come by majority vote (ties dropped and
// counted) or by Dawid-Skene (dawid_skene.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/experiment/dawid_skene.h"
#include "blendmetric/experiment/hit_design.h"
#include "blendmetric/experiment/responses.h"
#include "blendmetric/judgments/labels.h"

namespace blendmetric {

enum class LabelMethod { kMajority, kDawidSkene };

struct AggregationOptions {
  bool require_qualification = true;         // rule (a)
  bool reject_fast_hits = true;              // rule (b)
  bool reject_inconsistent_controls = true;  // rule (c)
  int inconsistent_controls_to_reject = 2;   // rule (c): "both"
  bool drop_unreliable_workers = true;       // rule (d)
  int rejected_hits_to_drop_worker = 3;      // rule (d): "three or more"
  LabelMethod method = LabelMethod::kMajority;
  DawidSkeneOptions dawid_skene;
};

struct RuleStatus {
  std::string rule;  // "qualification", "response_time", "controls", "worker_drop"
  bool enabled = true;
  bool applied = false;
  std::string note;  // why skipped / how applied
};

struct VoteCountSummary {
  int min = 0;
  double mean = 0;
  int max = 0;
};

struct QualityReport {
  std::string method;  // "majority" or "dawid-skene"
  // Input.
  long responses = 0, qualification_responses = 0, control_responses = 0;
  int workers = 0;  // distinct workers in the responses
  // Of them, simulated observers (ids beginning kSimulatedWorkerPrefix).
  int simulated_workers = 0;
  int hits = 0;  // worker submissions of a HIT
  // (a)
  int workers_failed_qualification = 0;
  int hits_of_unqualified_workers = 0;
  // (b), (c): HITs of qualified workers judged; rejected by either rule.
  int hits_judged = 0;
  int hits_rejected = 0;
  double hits_rejected_share = 0;  // hits_rejected / hits_judged
  int hits_rejected_response_time = 0;
  int hits_rejected_controls = 0;
  int hits_rejected_both_rules = 0;
  int hits_without_complete_time = 0;
  int hits_with_too_few_controls = 0;
  double hit_time_sd_ms = 0;    // rule (b) threshold, NaN when skipped
  double hit_time_mean_ms = 0;  // mean complete HIT time, NaN when none
  // (d)
  int workers_dropped = 0;
  int hits_of_dropped_workers = 0;  // accepted HITs lost with their workers
  int workers_kept = 0;
  int hits_accepted = 0;  // HITs whose votes count
  // Votes and labels.
  long votes = 0;
  int triplets = 0;  // in the triplet list
  int triplets_labeled = 0;
  int ties = 0;  // voted triplets with votes_a == votes_c (majority), dropped
  int triplets_without_votes = 0;
  VoteCountSummary votes_per_triplet;  // over all triplets of the list (0 counts)
  // Agreement, over labeled triplets: the share of all their votes that agree with
  // their majority, and the mean over triplets with >= 2 votes of the chance that two
  // different votes on the triplet agree, k(k-1) + (n-k)(n-k-1) over n(n-1).
  double agreement_with_majority = 0;
  double mean_pairwise_agreement = 0;
  // Dawid-Skene.
  int em_iterations = 0;
  bool em_converged = false;
  int labels_differing_from_majority = 0;  // Dawid-Skene label != majority (ties excluded)
  std::vector<RuleStatus> rules;
};

struct WorkerSummary {
  std::string worker;
  int hits = 0, hits_rejected = 0, votes = 0;
  bool qualified = true, dropped = false;
  // Dawid-Skene only: confusion in the shown frame (see dawid_skene.h); NaN otherwise.
  double p_first = 0, p_second = 0, accuracy = 0;
};

struct AggregationResult {
  std::vector<LabeledTriplet> labels;  // canonical orientation; in triplet-list order
  std::vector<int> label_triplet;      // index in the triplet list of each label
  // Per triplet of the list: votes in canonical orientation after quality control, and
  // P(canonical A is closer) (vote share for majority, the posterior for Dawid-Skene).
  std::vector<int> votes_a, votes_c;
  std::vector<double> probability_a;
  std::vector<WorkerSummary> workers;  // sorted by worker id
  QualityReport report;
};

// Applies the quality-control rules and aggregates the surviving votes into labels.
//
// Inputs:
//   responses      rows as read by read_responses (checked again with check_responses)
//   expressions    the expression set the ids refer to
//   triplets       the triplet list; its (ref, a, c) is the canonical orientation
//   triplet_ids    id of each triplet (as in triplets.csv), same length
//   qualification  answer key of the qualification test (may be empty: rule (a) skipped)
//   options        see AggregationOptions
// Outputs:
//   labels (r = 1: canonical A closer; votes_a/votes_c are the counted votes, and with
//   Dawid-Skene r follows the posterior, which may side with the minority of votes),
//   per-triplet votes, per-worker summaries and the quality report.
// Throws InputError when a vote names an unknown triplet id, its ids do not match the
// triplet list, or a qualification row names an item absent from the key.
AggregationResult aggregate_responses(const std::vector<Response>& responses,
                                      const ExpressionSet& expressions,
                                      const std::vector<Triplet>& triplets,
                                      const std::vector<std::string>& triplet_ids,
                                      const std::vector<QualificationItem>& qualification,
                                      const AggregationOptions& options = {});

// The report as a JSON object (keys as the struct's field names; NaN as null).
std::string quality_report_json(const QualityReport& report);
// A short human-readable summary, a few lines, naming skipped rules and why.
std::string quality_report_text(const QualityReport& report);
// Who judged, as a quality report (quality_report_json) states it: its "workers" and
// "simulated_workers" (absent in reports before that field: 0). Reports of any age are
// read; other fields are not looked at. Throws InputError "<source>: ..." naming the
// field on bad JSON or a count that is not a whole number >= 0, or more simulated
// workers than workers.
struct ReportedWorkers {
  int workers = 0, simulated = 0;
};
ReportedWorkers reported_workers(const std::string& report_json, const std::string& source);

// Writes quality_report_json atomically.
void write_quality_report(const std::filesystem::path& path, const QualityReport& report);

}  // namespace blendmetric
