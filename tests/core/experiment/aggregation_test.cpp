#include "blendmetric/experiment/aggregation.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "blendmetric/io/input_error.h"
#include "support/triplet_lists.h"

namespace blendmetric {
namespace {

// Hand-made study: expressions e0..e7 and all their triplets with ids t0, t1, ...
struct Study {
  ExpressionSet e;
  std::vector<Triplet> ts;
  std::vector<std::string> ids;
  std::vector<Response> rs;
  std::vector<QualificationItem> key;

  Study() : e(testing::numbered_expressions(8)) {
    testing::TripletList l = testing::every_triplet(8);
    ts = std::move(l.triplets);
    ids = std::move(l.ids);
  }

  // One showing of triplet t; `picks_a`: the worker picks the canonical A.
  void show(const std::string& w, const std::string& h, int q, int t, bool swapped, bool picks_a,
            double rt = 10000, bool control = false) {
    const Triplet& x = ts[t];
    Response r;
    r.worker = w;
    r.hit = h;
    r.question = q;
    r.triplet = ids[t];
    r.ref = e.ids[x.ref];
    r.a = e.ids[swapped ? x.c : x.a];
    r.c = e.ids[swapped ? x.a : x.c];
    r.choice = (picks_a != swapped) ? 'a' : 'c';
    r.rt_ms = rt;
    r.control = control;
    rs.push_back(r);
  }

  // A 12-question HIT on triplets first..first+9 (showing t unswapped when t is even),
  // picking canonical A for all; controls at 11 and 12 repeat questions 1 and 2, each
  // consistent or not. Every question takes rt_ms.
  void hit(const std::string& w, const std::string& h, int first, bool control1_ok,
           bool control2_ok, double rt = 10000) {
    for (int q = 0; q < 10; ++q) show(w, h, q + 1, first + q, (first + q) % 2 == 1, true, rt);
    show(w, h, 11, first, first % 2 == 0, control1_ok, rt, true);
    show(w, h, 12, first + 1, (first + 1) % 2 == 0, control2_ok, rt, true);
  }

  AggregationResult run(const AggregationOptions& o = {}) const {
    return aggregate_responses(rs, e, ts, ids, key, o);
  }
};

int votes_of(const AggregationResult& r, int t) { return r.votes_a[t] + r.votes_c[t]; }

const RuleStatus& rule_of(const QualityReport& r, const std::string& name) {
  for (const RuleStatus& s : r.rules) {
    if (s.rule == name) return s;
  }
  throw std::logic_error("no rule " + name);
}

TEST(Aggregation, QualificationExcludesExactlyTheWorkersWhoFailIt) {
  Study s;
  s.key = {{"qual01", 0, 1, 2, 'a', 0.1}, {"qual02", 3, 4, 5, 'c', 0.1}};
  auto qualify = [&](const std::string& w, bool first_ok, bool second_ok) {
    Response r;
    r.worker = w;
    r.hit = "qualification";
    r.qualification = true;
    r.question = 1;
    r.triplet = "qual01";
    r.ref = "e0";
    r.a = "e2";  // shown the other way round from the key: the answer is e1, now in C
    r.c = "e1";
    r.choice = first_ok ? 'c' : 'a';
    s.rs.push_back(r);
    r.question = 2;
    r.triplet = "qual02";
    r.ref = "e3";
    r.a = "e4";
    r.c = "e5";
    r.choice = second_ok ? 'c' : 'a';
    s.rs.push_back(r);
  };
  qualify("good1", true, true);
  qualify("good2", true, true);
  qualify("wrong", true, false);
  s.hit("good1", "h1", 0, true, true);
  s.hit("good2", "h1", 0, true, true);
  s.hit("wrong", "h1", 0, true, true);
  s.hit("absent", "h1", 0, true, true);  // never took the test
  const AggregationResult r = s.run();
  EXPECT_EQ(r.report.workers, 4);
  EXPECT_EQ(r.report.workers_failed_qualification, 2);
  EXPECT_EQ(r.report.hits_of_unqualified_workers, 2);
  EXPECT_EQ(r.report.hits_judged, 2);
  EXPECT_EQ(r.report.hits_rejected, 0);
  EXPECT_EQ(r.report.workers_dropped, 0);
  EXPECT_TRUE(rule_of(r.report, "qualification").applied);
  for (int t = 0; t < 10; ++t) EXPECT_EQ(votes_of(r, t), 2) << t;
  for (const WorkerSummary& w : r.workers) {
    EXPECT_EQ(w.qualified, w.worker == "good1" || w.worker == "good2") << w.worker;
  }
  AggregationOptions off;
  off.require_qualification = false;
  const AggregationResult all = s.run(off);
  EXPECT_EQ(all.report.workers_failed_qualification, 0);
  for (int t = 0; t < 10; ++t) EXPECT_EQ(votes_of(all, t), 4) << t;
  EXPECT_FALSE(rule_of(all.report, "qualification").applied);
  // Without a key the rule cannot run and says so.
  s.key.clear();
  const AggregationResult nokey = s.run();
  EXPECT_FALSE(rule_of(nokey.report, "qualification").applied);
  EXPECT_NE(rule_of(nokey.report, "qualification").note.find("no qualification answer key"),
            std::string::npos);
}

TEST(Aggregation, ResponseTimeRuleRejectsHitsFasterThanTheStandardDeviation) {
  Study s;
  // HIT totals (12 questions each): 120 s, 132 s, 108 s, 126 s, and 6 s.
  const double per_question[] = {10000, 11000, 9000, 10500, 500};
  for (int i = 0; i < 5; ++i) s.hit("w" + std::to_string(i), "h1", 0, true, true, per_question[i]);
  // A fast HIT with one unknown time is not judged by the rule.
  s.hit("w5", "h1", 0, true, true, 400);
  s.rs.back().rt_ms = NAN;
  double mean = 0, ss = 0;
  for (double q : per_question) mean += 12 * q / 5;
  for (double q : per_question) ss += (12 * q - mean) * (12 * q - mean);
  const double sd = std::sqrt(ss / 4);
  ASSERT_GT(sd, 6000);
  ASSERT_LT(sd, 108000);
  const AggregationResult r = s.run();
  EXPECT_NEAR(r.report.hit_time_sd_ms, sd, 1e-6);
  EXPECT_NEAR(r.report.hit_time_mean_ms, mean, 1e-6);
  EXPECT_EQ(r.report.hits, 6);
  EXPECT_EQ(r.report.hits_without_complete_time, 1);
  EXPECT_EQ(r.report.hits_rejected_response_time, 1);
  EXPECT_EQ(r.report.hits_rejected_controls, 0);
  EXPECT_EQ(r.report.hits_rejected, 1);
  EXPECT_NEAR(r.report.hits_rejected_share, 1.0 / 6.0, 1e-12);
  for (const WorkerSummary& w : r.workers) EXPECT_EQ(w.hits_rejected, w.worker == "w4" ? 1 : 0);
  EXPECT_EQ(votes_of(r, 0), 5);
  AggregationOptions off;
  off.reject_fast_hits = false;
  EXPECT_EQ(votes_of(s.run(off), 0), 6);
}

TEST(Aggregation, ResponseTimeRuleIsSkippedWhenTimesAreUnknown) {
  Study s;
  s.hit("w0", "h1", 0, true, true, 10000);
  s.hit("w1", "h1", 0, true, true, 10);
  for (Response& r : s.rs) r.rt_ms = NAN;
  const AggregationResult r = s.run();
  EXPECT_FALSE(rule_of(r.report, "response_time").applied);
  EXPECT_NE(rule_of(r.report, "response_time").note.find("unknown"), std::string::npos);
  EXPECT_TRUE(std::isnan(r.report.hit_time_sd_ms));
  EXPECT_EQ(r.report.hits_rejected, 0);
  EXPECT_EQ(r.report.hits_without_complete_time, 2);
  EXPECT_NE(quality_report_text(r.report).find("rule response_time not applied"),
            std::string::npos);
}

TEST(Aggregation, ControlRuleRejectsOnlyHitsWithBothControlsInconsistent) {
  Study s;
  s.hit("w0", "h1", 0, false, false);  // both inconsistent: rejected
  s.hit("w1", "h1", 0, true, false);   // one inconsistent: kept
  s.hit("w2", "h1", 0, false, true);   // one inconsistent: kept
  s.hit("w3", "h1", 0, true, true);
  const AggregationResult r = s.run();
  EXPECT_EQ(r.report.control_responses, 8);
  EXPECT_EQ(r.report.hits_rejected_controls, 1);
  EXPECT_EQ(r.report.hits_rejected_response_time, 0);
  EXPECT_EQ(r.report.hits_rejected, 1);
  for (const WorkerSummary& w : r.workers) EXPECT_EQ(w.hits_rejected, w.worker == "w0" ? 1 : 0);
  // Controls are not votes; 3 accepted HITs give 3 votes per original.
  for (int t = 0; t < 10; ++t) EXPECT_EQ(votes_of(r, t), 3);
  EXPECT_EQ(r.report.votes, 30);
  AggregationOptions strict;
  strict.inconsistent_controls_to_reject = 1;
  EXPECT_EQ(s.run(strict).report.hits_rejected_controls, 3);
}

TEST(Aggregation, ControlRuleIsNotApplicableWithoutControls) {
  Study s;
  for (int q = 0; q < 10; ++q) s.show("w0", "h1", q + 1, q, false, true);
  const AggregationResult r = s.run();
  EXPECT_FALSE(rule_of(r.report, "controls").applied);
  EXPECT_NE(rule_of(r.report, "controls").note.find("no control questions"), std::string::npos);
  EXPECT_EQ(r.report.hits_with_too_few_controls, 1);
  EXPECT_EQ(r.report.votes, 10);
}

TEST(Aggregation, WorkersWithThreeRejectedHitsAreDroppedEntirely) {
  Study s;
  // x: 3 rejected HITs and one good one; y: 2 rejected and one good; z: good.
  for (int h = 0; h < 3; ++h) s.hit("x", "bad" + std::to_string(h), 10 * h, false, false);
  s.hit("x", "good", 30, true, true);
  for (int h = 0; h < 2; ++h) s.hit("y", "bad" + std::to_string(h), 10 * h, false, false);
  s.hit("y", "good", 30, true, true);
  s.hit("z", "good", 30, true, true);
  const AggregationResult r = s.run();
  EXPECT_EQ(r.report.hits_rejected, 5);
  EXPECT_EQ(r.report.workers_dropped, 1);
  EXPECT_EQ(r.report.hits_of_dropped_workers, 1);
  EXPECT_EQ(r.report.hits_accepted, 2);
  EXPECT_EQ(r.report.workers_kept, 2);
  for (const WorkerSummary& w : r.workers) EXPECT_EQ(w.dropped, w.worker == "x") << w.worker;
  for (int t = 30; t < 40; ++t) EXPECT_EQ(votes_of(r, t), 2) << t;  // y and z, not x
  for (int t = 0; t < 30; ++t) EXPECT_EQ(votes_of(r, t), 0) << t;
  AggregationOptions off;
  off.drop_unreliable_workers = false;
  const AggregationResult kept = s.run(off);
  EXPECT_EQ(kept.report.workers_dropped, 0);
  for (int t = 30; t < 40; ++t) EXPECT_EQ(votes_of(kept, t), 3);
  // With every rule off, all HITs count.
  AggregationOptions none;
  none.require_qualification = none.reject_fast_hits = none.reject_inconsistent_controls =
      none.drop_unreliable_workers = false;
  EXPECT_EQ(s.run(none).report.votes, 80);  // 8 HITs of 10 originals
}

TEST(Aggregation, SwappedShowingsCountForOneCanonicalTriplet) {
  Study s;
  s.show("w1", "h1", 1, 5, false, true);  // shown as listed, picks canonical A (panel A)
  s.show("w2", "h2", 1, 5, true, true);   // shown swapped, picks canonical A (panel C)
  s.show("w3", "h3", 1, 5, true, true);   // shown swapped, picks canonical A (panel C)
  s.show("w4", "h4", 1, 5, true, false);  // shown swapped, picks canonical C (panel A)
  ASSERT_EQ(s.rs[1].choice, 'c');
  ASSERT_EQ(s.rs[2].choice, 'c');
  ASSERT_EQ(s.rs[3].choice, 'a');
  ASSERT_EQ(s.rs[3].a, s.e.ids[s.ts[5].c]);
  const AggregationResult r = s.run();
  ASSERT_EQ(r.labels.size(), 1u);
  EXPECT_EQ(r.label_triplet[0], 5);
  EXPECT_EQ(r.labels[0].ref, s.ts[5].ref);
  EXPECT_EQ(r.labels[0].a, s.ts[5].a);
  EXPECT_EQ(r.labels[0].c, s.ts[5].c);
  EXPECT_EQ(r.labels[0].votes_a, 3);  // panel letters alone would give 2:2
  EXPECT_EQ(r.labels[0].votes_c, 1);
  EXPECT_EQ(r.labels[0].r, 1);
}

TEST(Aggregation, TiesAreDroppedAndCounted) {
  Study s;
  s.show("w1", "h", 1, 0, false, true);
  s.show("w2", "h", 1, 0, true, false);  // 1:1 on t0
  s.show("w1", "h", 2, 1, false, false);
  s.show("w2", "h", 2, 1, false, false);
  s.show("w3", "h", 2, 1, true, true);  // 1:2 on t1: C
  const AggregationResult r = s.run();
  EXPECT_EQ(r.report.ties, 1);
  ASSERT_EQ(r.labels.size(), 1u);
  EXPECT_EQ(r.label_triplet[0], 1);
  EXPECT_EQ(r.labels[0].r, 0);
  EXPECT_EQ(r.report.triplets_labeled, 1);
  EXPECT_EQ(r.report.triplets_without_votes, static_cast<int>(s.ts.size()) - 2);
  EXPECT_EQ(r.report.votes_per_triplet.min, 0);
  EXPECT_EQ(r.report.votes_per_triplet.max, 3);
  // Agreement over the labeled triplet t1: 2 of 3 votes; pairs agreeing: 1 of 3.
  EXPECT_NEAR(r.report.agreement_with_majority, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.report.mean_pairwise_agreement, 1.0 / 3.0, 1e-12);
}

TEST(Aggregation, MajorityMatchesAnIndependentCount) {
  Study s;
  std::mt19937 gen(5);
  // 30 workers, one HIT each of 10 random triplets in random orientation and answers.
  for (int w = 0; w < 30; ++w) {
    std::vector<int> pool(s.ts.size());
    for (size_t i = 0; i < pool.size(); ++i) pool[i] = static_cast<int>(i % 40);  // 40 triplets
    std::shuffle(pool.begin(), pool.end(), gen);
    std::vector<int> chosen;
    for (int t : pool) {
      if (std::find(chosen.begin(), chosen.end(), t) == chosen.end()) chosen.push_back(t);
      if (chosen.size() == 10) break;
    }
    for (int q = 0; q < 10; ++q) {
      s.show("w" + std::to_string(w), "h", q + 1, chosen[q], gen() % 2, gen() % 3 != 0);
    }
  }
  // Count from the rows: the chosen id against the canonical A id of the listed triplet.
  std::map<std::string, std::pair<int, int>> count;
  for (const Response& r : s.rs) {
    const int t = std::stoi(r.triplet.substr(1));
    const std::string chosen_id = r.choice == 'a' ? r.a : r.c;
    if (chosen_id == s.e.ids[s.ts[t].a]) {
      ++count[r.triplet].first;
    } else {
      ++count[r.triplet].second;
    }
  }
  AggregationOptions o;
  o.reject_inconsistent_controls = false;
  const AggregationResult res = s.run(o);
  int ties = 0;
  size_t labels = 0;
  for (const auto& [id, ac] : count) {
    const int t = std::stoi(id.substr(1));
    EXPECT_EQ(res.votes_a[t], ac.first) << id;
    EXPECT_EQ(res.votes_c[t], ac.second) << id;
    if (ac.first == ac.second) {
      ++ties;
      continue;
    }
    ASSERT_LT(labels, res.labels.size());
    const auto it = std::find(res.label_triplet.begin(), res.label_triplet.end(), t);
    ASSERT_NE(it, res.label_triplet.end());
    EXPECT_EQ(res.labels[it - res.label_triplet.begin()].r, ac.first > ac.second ? 1 : 0);
    ++labels;
  }
  EXPECT_EQ(res.labels.size(), labels);
  EXPECT_EQ(res.report.ties, ties);
}

TEST(Aggregation, InconsistentInputIsAnInputError) {
  Study s;
  s.show("w", "h", 1, 0, false, true);
  s.rs[0].triplet = "nope";
  EXPECT_THROW(s.run(), InputError);
  s.rs[0].triplet = "t0";
  s.rs[0].ref = "e7";  // t0 is (e0; e1, e2)
  EXPECT_THROW(s.run(), InputError);
  s.rs[0].ref = "e0";
  EXPECT_NO_THROW(s.run());
  Response q = s.rs[0];
  q.qualification = true;
  q.hit = "qualification";
  q.triplet = "qual09";
  s.rs.push_back(q);
  s.key = {{"qual01", 0, 1, 2, 'a', 0.1}};
  EXPECT_THROW(s.run(), InputError);
}

TEST(Aggregation, ReportSerialisesToJsonAndText) {
  Study s;
  s.hit("w0", "h1", 0, false, false);
  s.hit("w1", "h1", 0, true, true);
  const AggregationResult r = s.run();
  const nlohmann::json j = nlohmann::json::parse(quality_report_json(r.report));
  EXPECT_EQ(j["method"], "majority");
  EXPECT_EQ(j["hits"], 2);
  EXPECT_EQ(j["hits_rejected"], 1);
  EXPECT_EQ(j["hits_rejected_controls"], 1);
  EXPECT_DOUBLE_EQ(j["hits_rejected_share"].get<double>(), 0.5);
  EXPECT_EQ(j["votes_per_triplet"]["max"], 1);
  EXPECT_EQ(j["rules"].size(), 4u);
  EXPECT_EQ(j["rules"][0]["rule"], "qualification");
  EXPECT_EQ(j["rules"][0]["applied"], false);
  EXPECT_TRUE(j["hit_time_sd_ms"].is_number());
  const std::string text = quality_report_text(r.report);
  EXPECT_NE(text.find("1 of 2 judged rejected (50.0%)"), std::string::npos) << text;
  EXPECT_NE(text.find("rule qualification not applied"), std::string::npos) << text;
}

// The report counts the simulated observers among the workers (ids beginning
// "simulated-"), says so, and reported_workers reads the counts back from its JSON, from a
// report older than the field (0) and refuses impossible ones naming the field.
TEST(Aggregation, ReportCountsSimulatedWorkersAndReadsThemBack) {
  Study s;
  s.hit("simulated-001", "h1", 0, true, true);
  s.hit("simulated-002", "h1", 0, true, true);
  s.hit("W7", "h1", 0, true, true);
  AggregationResult r = s.run();
  EXPECT_EQ(r.report.workers, 3);
  EXPECT_EQ(r.report.simulated_workers, 2);
  EXPECT_NE(quality_report_text(r.report).find("3 workers (2 simulated)"), std::string::npos)
      << quality_report_text(r.report);
  ReportedWorkers w = reported_workers(quality_report_json(r.report), "q.json");
  EXPECT_EQ(w.workers, 3);
  EXPECT_EQ(w.simulated, 2);

  Study all;
  all.hit("simulated-001", "h1", 0, true, true);
  all.hit("simulated-009", "h2", 10, true, true);
  r = all.run();
  EXPECT_EQ(r.report.simulated_workers, 2);
  EXPECT_NE(quality_report_text(r.report).find("2 workers (all simulated observers)"),
            std::string::npos);

  w = reported_workers(R"({"workers": 4, "hits": 9})", "old.json");
  EXPECT_EQ(w.workers, 4);
  EXPECT_EQ(w.simulated, 0);
  for (const char* bad :
       {R"({"workers": 2, "simulated_workers": 3})", R"({"workers": 2, "simulated_workers": -1})",
        R"({"workers": "2"})", R"({"hits": 2})", "[1, 2]", "{"}) {
    try {
      reported_workers(bad, "q.json");
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("q.json", 0), 0u) << e.what();
    }
  }
}

TEST(Aggregation, DawidSkeneThroughTheResponses) {
  Study s;
  // Truth: canonical A everywhere. w0..w2 always right; w3..w5 wrong on every odd
  // triplet (3:3 ties for majority vote) and each on a third of the even ones.
  for (int w = 0; w < 6; ++w) {
    for (int t = 0; t < 40; ++t) {
      bool picks_a = true;
      if (w >= 3) picks_a = t % 2 == 0 && t % 6 != 2 * (w - 3);
      s.show("w" + std::to_string(w), "h" + std::to_string(t / 10), t % 10 + 1, t, t % 3 == 0,
             picks_a);
    }
  }
  const AggregationResult mv = s.run();
  EXPECT_EQ(mv.report.ties, 20);
  EXPECT_EQ(mv.labels.size(), 20u);
  EXPECT_TRUE(std::isnan(mv.workers[0].accuracy));
  AggregationOptions o;
  o.method = LabelMethod::kDawidSkene;
  const AggregationResult r = s.run(o);
  EXPECT_EQ(r.report.method, "dawid-skene");
  EXPECT_EQ(r.report.ties, 0);
  ASSERT_EQ(r.labels.size(), 40u);
  for (const LabeledTriplet& l : r.labels) EXPECT_EQ(l.r, 1);
  ASSERT_EQ(r.workers.size(), 6u);
  for (const WorkerSummary& w : r.workers) EXPECT_EQ(w.votes, 40);
  for (int w = 0; w < 3; ++w) EXPECT_GT(r.workers[w].accuracy, r.workers[w + 3].accuracy + 0.2);
  const nlohmann::json j = nlohmann::json::parse(quality_report_json(r.report));
  EXPECT_EQ(j["labels_differing_from_majority"], 0);
  EXPECT_TRUE(j["em_converged"].get<bool>());
}

#if defined(__SANITIZE_ADDRESS__)
#define BLENDMETRIC_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BLENDMETRIC_SANITIZED 1
#endif
#endif

}  // namespace
}  // namespace blendmetric
