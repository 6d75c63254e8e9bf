#include "blendmetric/experiment/aggregation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "../io/json_fields.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "response_index.h"

namespace blendmetric {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One worker's submission of one HIT.
struct Submission {
  int worker = 0;
  std::vector<int> rows;  // non-qualification rows
  double time_ms = 0;
  bool complete_time = true;
  int controls = 0, inconsistent = 0;
  bool rejected_time = false, rejected_controls = false;
  bool rejected() const { return rejected_time || rejected_controls; }
};

// One worker's qualification answers.
struct WorkerState {
  int answered_items = 0;
  std::vector<char> item_answered;
  bool any_wrong = false;
};

RuleStatus& rule(QualityReport& r, const char* name, bool enabled) {
  r.rules.push_back({name, enabled, false, enabled ? "" : "disabled by option"});
  return r.rules.back();
}

std::string percent(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * x);
  return buf;
}

// --- Indexing -------------------------------------------------------------------------

// Per distinct triplet id of the rows (ResponseIndex::triplet_ids): its index in the
// triplet list and in the answer key, -1 where absent.
struct IdLookup {
  std::vector<int> list_of, item_of;
};

IdLookup look_up_ids(const detail::ResponseIndex& ix, const std::vector<std::string>& triplet_ids,
                     const std::vector<QualificationItem>& qualification) {
  std::unordered_map<std::string_view, int> triplet_index, item_index;
  triplet_index.reserve(triplet_ids.size() * 2);
  for (size_t t = 0; t < triplet_ids.size(); ++t)
    triplet_index.emplace(triplet_ids[t], static_cast<int>(t));
  for (size_t q = 0; q < qualification.size(); ++q)
    item_index.emplace(qualification[q].id, static_cast<int>(q));
  IdLookup out;
  out.list_of.assign(ix.triplet_ids.size(), -1);
  out.item_of.assign(ix.triplet_ids.size(), -1);
  for (size_t k = 0; k < ix.triplet_ids.size(); ++k) {
    if (const auto it = triplet_index.find(ix.triplet_ids[k]); it != triplet_index.end())
      out.list_of[k] = it->second;
    if (const auto it = item_index.find(ix.triplet_ids[k]); it != item_index.end())
      out.item_of[k] = it->second;
  }
  return out;
}

// --- Row checks -----------------------------------------------------------------------

// The rows checked against the triplet list and the answer key: qualification answers
// per worker, and the other rows in canonical orientation, grouped into submissions.
struct CheckedRows {
  std::vector<WorkerState> workers;  // per worker index of the ResponseIndex
  std::vector<int> triplet;          // per row: index in the triplet list; -1: qualification
  std::vector<char> swapped;         // per row: shown with canonical A and C exchanged
  std::vector<Submission> submissions;
};

// Throws InputError naming worker, HIT and question for a row whose triplet is unknown or
// shows other expressions than the list (or the answer key) has. Counts the
// qualification and control rows and the HITs into `rep`.
CheckedRows check_rows(const std::vector<Response>& responses, const ExpressionSet& e,
                       const std::vector<Triplet>& triplets,
                       const std::vector<QualificationItem>& qualification,
                       const detail::ResponseIndex& ix, const IdLookup& ids, QualityReport& rep) {
  CheckedRows out;
  out.workers.resize(ix.worker_ids.size());
  out.triplet.assign(responses.size(), -1);
  out.swapped.assign(responses.size(), 0);
  std::vector<int> sub_of(ix.submissions, -1);  // index's (worker, hit) -> submission
  for (size_t i = 0; i < responses.size(); ++i) {
    const Response& r = responses[i];
    const int w = ix.worker[i];
    auto where = [&r] {
      return "worker '" + r.worker + "', HIT '" + r.hit + "', question " +
             std::to_string(r.question);
    };
    if (r.qualification) {
      ++rep.qualification_responses;
      if (qualification.empty()) continue;
      const int item_index_of_row = ids.item_of[ix.triplet[i]];
      if (item_index_of_row < 0) {
        throw InputError("responses: " + where() + ": qualification item '" + r.triplet +
                         "' is not in the answer key");
      }
      const QualificationItem& item = qualification[item_index_of_row];
      const auto [lo, hi] = std::minmax(e.ids.at(item.a), e.ids.at(item.c));
      const auto [rlo, rhi] = std::minmax(r.a, r.c);
      if (r.ref != e.ids.at(item.ref) || rlo != lo || rhi != hi) {
        throw InputError("responses: " + where() + ": qualification item '" + r.triplet +
                         "' shows other expressions than the answer key");
      }
      WorkerState& s = out.workers[w];
      if (s.item_answered.empty()) s.item_answered.assign(qualification.size(), 0);
      if (!s.item_answered[item_index_of_row]) ++s.answered_items;
      s.item_answered[item_index_of_row] = 1;
      if (r.chosen() != e.ids[item.closer()]) s.any_wrong = true;
      continue;
    }
    const int listed = ids.list_of[ix.triplet[i]];
    if (listed < 0)
      throw InputError("responses: " + where() + ": unknown triplet '" + r.triplet + "'");
    const Triplet& t = triplets[listed];
    const std::string &ra = e.ids.at(t.ref), &ca = e.ids.at(t.a), &cc = e.ids.at(t.c);
    if (r.ref != ra || !((r.a == ca && r.c == cc) || (r.a == cc && r.c == ca))) {
      throw InputError("responses: " + where() + ": triplet '" + r.triplet + "' shows (" + r.ref +
                       "; " + r.a + ", " + r.c + ") but the triplet list has (" + ra + "; " + ca +
                       ", " + cc + ")");
    }
    out.triplet[i] = listed;
    out.swapped[i] = r.a != ca;
    if (r.control) ++rep.control_responses;
    int& sub = sub_of[ix.submission[i]];
    if (sub < 0) {
      sub = static_cast<int>(out.submissions.size());
      out.submissions.emplace_back();
      out.submissions.back().worker = w;
    }
    Submission& s = out.submissions[sub];
    s.rows.push_back(static_cast<int>(i));
    if (std::isfinite(r.rt_ms)) {
      s.time_ms += r.rt_ms;
    } else {
      s.complete_time = false;
    }
  }
  rep.hits = static_cast<int>(out.submissions.size());
  return out;
}

// --- The four quality rules -----------------------------------------------------------

// Rule (a): per worker, whether they answered every item of the answer key correctly (all
// qualified when the rule is off or skipped).
std::vector<char> qualification_rule(const std::vector<WorkerState>& workers, size_t num_items,
                                     const AggregationOptions& o, QualityReport& rep) {
  std::vector<char> qualified(workers.size(), 1);
  RuleStatus& st = rule(rep, "qualification", o.require_qualification);
  if (!o.require_qualification) return qualified;
  if (num_items == 0) {
    st.note = "skipped: no qualification answer key given";
  } else if (rep.qualification_responses == 0) {
    st.note = "skipped: the responses hold no qualification rows";
  } else {
    st.applied = true;
    st.note = "workers must answer all " + std::to_string(num_items) + " items correctly";
    for (size_t w = 0; w < workers.size(); ++w) {
      qualified[w] =
          !workers[w].any_wrong && workers[w].answered_items == static_cast<int>(num_items);
      if (!qualified[w]) ++rep.workers_failed_qualification;
    }
  }
  return qualified;
}

// The submissions of qualified workers, the HITs rules (b) to (d) judge.
std::vector<int> judged_submissions(const std::vector<Submission>& subs,
                                    const std::vector<char>& qualified, QualityReport& rep) {
  std::vector<int> judged;
  for (size_t s = 0; s < subs.size(); ++s) {
    if (qualified[subs[s].worker]) {
      judged.push_back(static_cast<int>(s));
    } else {
      ++rep.hits_of_unqualified_workers;
    }
  }
  rep.hits_judged = static_cast<int>(judged.size());
  return judged;
}

// Rule (b): the mean and sample standard deviation of the complete HIT times of `judged`
// into `rep`; a judged HIT faster than the standard deviation is rejected_time.
void response_time_rule(std::vector<Submission>& subs, const std::vector<int>& judged,
                        const AggregationOptions& o, QualityReport& rep) {
  rep.hit_time_sd_ms = rep.hit_time_mean_ms = kNaN;
  RuleStatus& st = rule(rep, "response_time", o.reject_fast_hits);
  std::vector<double> times;
  for (int s : judged) {
    if (subs[s].complete_time) {
      times.push_back(subs[s].time_ms);
    } else {
      ++rep.hits_without_complete_time;
    }
  }
  if (!times.empty()) {
    double mean = 0;
    for (double t : times) mean += t;
    mean /= static_cast<double>(times.size());
    rep.hit_time_mean_ms = mean;
    if (times.size() >= 2) {
      double ss = 0;
      for (double t : times) ss += (t - mean) * (t - mean);
      rep.hit_time_sd_ms = std::sqrt(ss / static_cast<double>(times.size() - 1));
    }
  }
  if (!o.reject_fast_hits) return;
  if (times.empty()) {
    st.note = "skipped: response times unknown (rt_ms empty) in every HIT";
  } else if (times.size() < 2) {
    st.note = "skipped: fewer than two HITs with complete response times";
  } else {
    st.applied = true;
    st.note =
        "HIT time = sum of rt_ms of its questions; rejected when below the standard "
        "deviation of HIT times";
    if (rep.hits_without_complete_time > 0) {
      st.note += "; " + std::to_string(rep.hits_without_complete_time) +
                 " HITs with unknown times not judged";
    }
    for (int s : judged) {
      if (subs[s].complete_time && subs[s].time_ms < rep.hit_time_sd_ms)
        subs[s].rejected_time = true;
    }
  }
}

// Rule (c): counts each judged HIT's controls and the inconsistent ones (a control picking
// another expression than its original); marks rejected_controls.
void controls_rule(const std::vector<Response>& responses, const detail::ResponseIndex& ix,
                   std::vector<Submission>& subs, const std::vector<int>& judged,
                   const AggregationOptions& o, QualityReport& rep) {
  RuleStatus& st = rule(rep, "controls", o.reject_inconsistent_controls);
  long controls_seen = 0;
  for (int s : judged) {
    Submission& sub = subs[s];
    for (int i : sub.rows) {
      const Response& c = responses[i];
      if (!c.control) continue;
      ++sub.controls;
      // Its original (check_responses found it): the latest earlier non-control
      // showing in the HIT with a and c exchanged.
      const int original = ix.original[i];
      if (responses[original].chosen() != c.chosen()) ++sub.inconsistent;
    }
    controls_seen += sub.controls;
    if (sub.controls < o.inconsistent_controls_to_reject) ++rep.hits_with_too_few_controls;
  }
  if (!o.reject_inconsistent_controls) return;
  if (controls_seen == 0) {
    st.note = "not applicable: no control questions in the judged HITs";
    return;
  }
  st.applied = true;
  st.note = "rejected when " + std::to_string(o.inconsistent_controls_to_reject) +
            " or more controls pick another expression than their originals";
  if (rep.hits_with_too_few_controls > 0) {
    st.note += "; " + std::to_string(rep.hits_with_too_few_controls) + " HITs have fewer " +
               "controls and cannot be rejected by this rule";
  }
  for (int s : judged) {
    subs[s].rejected_controls =
        subs[s].inconsistent >= o.inconsistent_controls_to_reject && subs[s].controls > 0;
  }
}

// Per worker: HITs submitted, HITs rejected by (b) or (c), and dropped by rule (d).
struct WorkerOutcome {
  std::vector<int> hits, rejected_hits;
  std::vector<char> dropped;
};

// Rule (d), after counting the rejections of (b) and (c) into `rep`.
WorkerOutcome worker_drop_rule(const std::vector<Submission>& subs, const std::vector<int>& judged,
                               const std::vector<char>& qualified, const AggregationOptions& o,
                               QualityReport& rep) {
  const size_t num_workers = qualified.size();
  WorkerOutcome out;
  out.hits.assign(num_workers, 0);
  out.rejected_hits.assign(num_workers, 0);
  out.dropped.assign(num_workers, 0);
  for (const Submission& s : subs) ++out.hits[s.worker];
  for (int s : judged) {
    const Submission& sub = subs[s];
    if (sub.rejected()) {
      ++rep.hits_rejected;
      ++out.rejected_hits[sub.worker];
    }
    rep.hits_rejected_response_time += sub.rejected_time;
    rep.hits_rejected_controls += sub.rejected_controls;
    rep.hits_rejected_both_rules += sub.rejected_time && sub.rejected_controls;
  }
  rep.hits_rejected_share =
      rep.hits_judged > 0 ? static_cast<double>(rep.hits_rejected) / rep.hits_judged : 0.0;
  RuleStatus& st = rule(rep, "worker_drop", o.drop_unreliable_workers);
  if (o.drop_unreliable_workers) {
    st.applied = true;
    st.note = "workers with " + std::to_string(o.rejected_hits_to_drop_worker) +
              " or more rejected HITs are dropped with all their HITs";
    for (size_t w = 0; w < num_workers; ++w) {
      if (qualified[w] && out.rejected_hits[w] >= o.rejected_hits_to_drop_worker) {
        out.dropped[w] = 1;
        ++rep.workers_dropped;
      }
    }
  }
  for (size_t w = 0; w < num_workers; ++w) rep.workers_kept += qualified[w] && !out.dropped[w];
  return out;
}

// --- Labelling ------------------------------------------------------------------------

// The votes of accepted HITs of kept workers in canonical orientation into res.votes_a and
// res.votes_c; returns the votes per worker, and fills `binary` for Dawid-Skene.
std::vector<int> count_votes(const std::vector<Response>& responses, const CheckedRows& rows,
                             const std::vector<int>& judged, const std::vector<char>& dropped,
                             const AggregationOptions& o, std::vector<BinaryVote>& binary,
                             AggregationResult& res) {
  QualityReport& rep = res.report;
  std::vector<int> votes_per_worker(dropped.size(), 0);
  for (int s : judged) {
    const Submission& sub = rows.submissions[s];
    if (sub.rejected()) continue;
    if (dropped[sub.worker]) {
      ++rep.hits_of_dropped_workers;
      continue;
    }
    ++rep.hits_accepted;
    for (int i : sub.rows) {
      const Response& r = responses[i];
      if (r.control) continue;
      const int t = rows.triplet[i];
      const bool chose_a = r.choice == 'a';
      const bool swapped = rows.swapped[i] != 0;
      ++(chose_a != swapped ? res.votes_a : res.votes_c)[t];
      ++votes_per_worker[sub.worker];
      if (o.method == LabelMethod::kDawidSkene) binary.push_back({t, sub.worker, swapped, chose_a});
    }
  }
  return votes_per_worker;
}

// Per triplet: the majority (1: A, 0: C, -1: tie or no votes), with res.probability_a as
// the share of A votes, and the vote counts and agreement of the report.
std::vector<int> majority_vote(AggregationResult& res) {
  QualityReport& rep = res.report;
  const int num_triplets = static_cast<int>(res.votes_a.size());
  res.probability_a.assign(num_triplets, 0.5);
  std::vector<int> majority(num_triplets, -1);
  long agree = 0, labeled_votes = 0;
  double pairwise = 0;
  int pairwise_n = 0;
  rep.votes_per_triplet.min = num_triplets > 0 ? std::numeric_limits<int>::max() : 0;
  for (int t = 0; t < num_triplets; ++t) {
    const int va = res.votes_a[t], vc = res.votes_c[t], n = va + vc;
    rep.votes += n;
    rep.votes_per_triplet.min = std::min(rep.votes_per_triplet.min, n);
    rep.votes_per_triplet.max = std::max(rep.votes_per_triplet.max, n);
    if (n == 0) {
      ++rep.triplets_without_votes;
      continue;
    }
    res.probability_a[t] = static_cast<double>(va) / n;
    if (va == vc) continue;
    majority[t] = va > vc ? 1 : 0;
    agree += std::max(va, vc);
    labeled_votes += n;
    if (n >= 2) {
      pairwise += static_cast<double>(va * (va - 1) + vc * (vc - 1)) / (n * (n - 1.0));
      ++pairwise_n;
    }
  }
  rep.votes_per_triplet.mean = num_triplets > 0 ? static_cast<double>(rep.votes) / num_triplets : 0;
  rep.agreement_with_majority = labeled_votes > 0 ? static_cast<double>(agree) / labeled_votes : 0;
  rep.mean_pairwise_agreement = pairwise_n > 0 ? pairwise / pairwise_n : 0;
  return majority;
}

// Dawid-Skene's labels in place of the majority's (posterior 1/2: a tie), its posterior
// as res.probability_a; returns the workers' confusions.
std::vector<WorkerConfusion> dawid_skene_labels(const std::vector<BinaryVote>& binary,
                                                int num_workers, const std::vector<int>& majority,
                                                const AggregationOptions& o,
                                                std::vector<int>& label, AggregationResult& res) {
  QualityReport& rep = res.report;
  const int num_triplets = static_cast<int>(res.votes_a.size());
  const DawidSkeneResult ds = dawid_skene(num_triplets, num_workers, binary, o.dawid_skene);
  rep.em_iterations = ds.iterations;
  rep.em_converged = ds.converged;
  for (int t = 0; t < num_triplets; ++t) {
    if (res.votes_a[t] + res.votes_c[t] == 0) continue;
    const double p = ds.posterior_a[t];
    res.probability_a[t] = p;
    label[t] = std::abs(p - 0.5) < 1e-12 ? -1 : (p > 0.5 ? 1 : 0);
    if (majority[t] >= 0 && label[t] >= 0 && label[t] != majority[t])
      ++rep.labels_differing_from_majority;
  }
  return ds.workers;
}

// The labelled triplets of the voted, untied triplets, in triplet-list order.
void emit_labels(const std::vector<Triplet>& triplets, const std::vector<int>& label,
                 AggregationResult& res) {
  for (size_t t = 0; t < triplets.size(); ++t) {
    if (res.votes_a[t] + res.votes_c[t] == 0) continue;
    if (label[t] < 0) {
      ++res.report.ties;
      continue;
    }
    const Triplet& q = triplets[t];
    res.labels.push_back({q.ref, q.a, q.c, label[t], res.votes_a[t], res.votes_c[t]});
    res.label_triplet.push_back(static_cast<int>(t));
  }
  res.report.triplets_labeled = static_cast<int>(res.labels.size());
}

std::vector<WorkerSummary> summarise_workers(const detail::ResponseIndex& ix,
                                             const std::vector<char>& qualified,
                                             const WorkerOutcome& outcome,
                                             const std::vector<int>& votes,
                                             const std::vector<WorkerConfusion>& confusion) {
  std::vector<WorkerSummary> out(qualified.size());
  for (size_t w = 0; w < out.size(); ++w) {
    WorkerSummary& s = out[w];
    s.worker = std::string(ix.worker_ids[w]);
    s.hits = outcome.hits[w];
    s.hits_rejected = outcome.rejected_hits[w];
    s.votes = votes[w];
    s.qualified = qualified[w];
    s.dropped = outcome.dropped[w];
    if (confusion.empty()) {
      s.p_first = s.p_second = s.accuracy = kNaN;
    } else {
      s.p_first = confusion[w].p_first;
      s.p_second = confusion[w].p_second;
      s.accuracy = confusion[w].accuracy();
    }
  }
  return out;
}

}  // namespace

AggregationResult aggregate_responses(const std::vector<Response>& responses,
                                      const ExpressionSet& e, const std::vector<Triplet>& triplets,
                                      const std::vector<std::string>& triplet_ids,
                                      const std::vector<QualificationItem>& qualification,
                                      const AggregationOptions& o) {
  if (triplet_ids.size() != triplets.size()) {
    throw std::invalid_argument("aggregate_responses: one id per triplet expected");
  }
  const detail::ResponseIndex ix = detail::index_responses(responses, "responses", nullptr);
  AggregationResult res;
  QualityReport& rep = res.report;
  rep.method = o.method == LabelMethod::kMajority ? "majority" : "dawid-skene";
  rep.responses = static_cast<long>(responses.size());
  rep.triplets = static_cast<int>(triplets.size());
  rep.workers = static_cast<int>(ix.worker_ids.size());
  for (const std::string_view w : ix.worker_ids)
    if (w.rfind(kSimulatedWorkerPrefix, 0) == 0) ++rep.simulated_workers;

  CheckedRows rows = check_rows(responses, e, triplets, qualification, ix,
                                look_up_ids(ix, triplet_ids, qualification), rep);
  const std::vector<char> qualified =
      qualification_rule(rows.workers, qualification.size(), o, rep);
  const std::vector<int> judged = judged_submissions(rows.submissions, qualified, rep);
  response_time_rule(rows.submissions, judged, o, rep);
  controls_rule(responses, ix, rows.submissions, judged, o, rep);
  const WorkerOutcome outcome = worker_drop_rule(rows.submissions, judged, qualified, o, rep);

  res.votes_a.assign(triplets.size(), 0);
  res.votes_c.assign(triplets.size(), 0);
  std::vector<BinaryVote> binary;
  const std::vector<int> votes =
      count_votes(responses, rows, judged, outcome.dropped, o, binary, res);
  const std::vector<int> majority = majority_vote(res);
  std::vector<int> label = majority;
  std::vector<WorkerConfusion> confusion;
  if (o.method == LabelMethod::kDawidSkene) {
    confusion = dawid_skene_labels(binary, rep.workers, majority, o, label, res);
  }
  emit_labels(triplets, label, res);
  res.workers = summarise_workers(ix, qualified, outcome, votes, confusion);
  return res;
}

ReportedWorkers reported_workers(const std::string& report_json, const std::string& source) {
  const nlohmann::json j = detail::parse_json(report_json, source);
  detail::JsonFields top(j, source);
  ReportedWorkers w;
  w.workers = top.count(top.require("workers"), "workers");
  if (const nlohmann::json* s = top.find("simulated_workers"))
    w.simulated = top.count(*s, "simulated_workers");
  if (w.simulated > w.workers)
    top.fail("simulated_workers", "more than the " + std::to_string(w.workers) + " workers");
  return w;
}

std::string quality_report_json(const QualityReport& r) {
  nlohmann::ordered_json j;
  j["method"] = r.method;
  j["responses"] = r.responses;
  j["qualification_responses"] = r.qualification_responses;
  j["control_responses"] = r.control_responses;
  j["workers"] = r.workers;
  j["simulated_workers"] = r.simulated_workers;
  j["hits"] = r.hits;
  j["workers_failed_qualification"] = r.workers_failed_qualification;
  j["hits_of_unqualified_workers"] = r.hits_of_unqualified_workers;
  j["hits_judged"] = r.hits_judged;
  j["hits_rejected"] = r.hits_rejected;
  j["hits_rejected_share"] = r.hits_rejected_share;
  j["hits_rejected_response_time"] = r.hits_rejected_response_time;
  j["hits_rejected_controls"] = r.hits_rejected_controls;
  j["hits_rejected_both_rules"] = r.hits_rejected_both_rules;
  j["hits_without_complete_time"] = r.hits_without_complete_time;
  j["hits_with_too_few_controls"] = r.hits_with_too_few_controls;
  auto number = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr; };
  j["hit_time_sd_ms"] = number(r.hit_time_sd_ms);
  j["hit_time_mean_ms"] = number(r.hit_time_mean_ms);
  j["workers_dropped"] = r.workers_dropped;
  j["hits_of_dropped_workers"] = r.hits_of_dropped_workers;
  j["workers_kept"] = r.workers_kept;
  j["hits_accepted"] = r.hits_accepted;
  j["votes"] = r.votes;
  j["triplets"] = r.triplets;
  j["triplets_labeled"] = r.triplets_labeled;
  j["ties"] = r.ties;
  j["triplets_without_votes"] = r.triplets_without_votes;
  j["votes_per_triplet"] = {{"min", r.votes_per_triplet.min},
                            {"mean", r.votes_per_triplet.mean},
                            {"max", r.votes_per_triplet.max}};
  j["agreement_with_majority"] = r.agreement_with_majority;
  j["mean_pairwise_agreement"] = r.mean_pairwise_agreement;
  if (r.method == "dawid-skene") {
    j["em_iterations"] = r.em_iterations;
    j["em_converged"] = r.em_converged;
    j["labels_differing_from_majority"] = r.labels_differing_from_majority;
  }
  nlohmann::ordered_json rules = nlohmann::ordered_json::array();
  for (const RuleStatus& s : r.rules) {
    rules.push_back(
        {{"rule", s.rule}, {"enabled", s.enabled}, {"applied", s.applied}, {"note", s.note}});
  }
  j["rules"] = rules;
  return j.dump(2) + "\n";
}

std::string quality_report_text(const QualityReport& r) {
  std::ostringstream out;
  out << "labels by " << r.method << " vote\n";
  out << "HITs: " << r.hits << " submitted by " << r.workers << " workers"
      << (r.simulated_workers == r.workers && r.workers > 0 ? " (all simulated observers)"
          : r.simulated_workers > 0 ? " (" + std::to_string(r.simulated_workers) + " simulated)"
                                    : std::string())
      << "; " << r.hits_rejected << " of " << r.hits_judged << " judged rejected ("
      << percent(r.hits_rejected_share) << "): response time " << r.hits_rejected_response_time
      << ", controls " << r.hits_rejected_controls << " (" << r.hits_rejected_both_rules
      << " by both)\n";
  out << "workers: " << r.workers_failed_qualification << " failed the qualification ("
      << r.hits_of_unqualified_workers << " HITs), " << r.workers_dropped
      << " dropped for rejected HITs (" << r.hits_of_dropped_workers << " more HITs), "
      << r.workers_kept << " kept\n";
  char mean[32];
  std::snprintf(mean, sizeof mean, "%.1f", r.votes_per_triplet.mean);
  out << "votes: " << r.votes << " on " << r.triplets << " triplets (min "
      << r.votes_per_triplet.min << ", mean " << mean << ", max " << r.votes_per_triplet.max
      << " per triplet); " << r.triplets_labeled << " labeled, " << r.ties << " ties dropped, "
      << r.triplets_without_votes << " without votes\n";
  out << "agreement: " << percent(r.agreement_with_majority)
      << " of votes agree with the majority; "
      << "mean pairwise agreement " << percent(r.mean_pairwise_agreement) << "\n";
  if (r.method == "dawid-skene") {
    out << "Dawid-Skene: " << r.em_iterations << " EM iterations"
        << (r.em_converged ? "" : " (not converged)") << ", " << r.labels_differing_from_majority
        << " labels differ from the majority\n";
  }
  for (const RuleStatus& s : r.rules) {
    if (!s.applied) out << "rule " << s.rule << " not applied: " << s.note << "\n";
  }
  return out.str();
}

void write_quality_report(const std::filesystem::path& path, const QualityReport& report) {
  write_file_atomically(path, [&](std::ostream& out) { out << quality_report_json(report); });
}

}  // namespace blendmetric
