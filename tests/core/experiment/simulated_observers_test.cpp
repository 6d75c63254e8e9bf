#include "blendmetric/experiment/simulated_observers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/io/input_error.h"
#include "support/triplet_lists.h"

namespace blendmetric {
namespace {

const std::vector<std::string> kEmotions = {"happy", "angry", "sad", "surprised", "bored"};

// `m` faces on the 5-emotion simplex: the neutral, the five emotions at 0.5 and random
// mixtures (weights on a 0.1 grid, sum <= 1).
ExpressionSet faces(int m, unsigned seed) {
  std::mt19937 gen(seed);
  ExpressionSet e;
  e.weights = Eigen::MatrixXd::Zero(m, 5);
  for (int i = 0; i < m; ++i) {
    e.ids.push_back("f" + std::to_string(i));
    if (i == 0) continue;
    if (i <= 5) {
      e.weights(i, i - 1) = 0.5;
      continue;
    }
    int left = 10;
    for (int k = 0; k < 5 && left > 0; ++k) {
      const int take = static_cast<int>(gen() % (left + 1));
      e.weights(i, static_cast<int>(gen() % 5)) += take / 10.0;
      left -= take;
    }
  }
  return e;
}

TEST(SimulatedObservers, PerceptionModelIsSalienceTimesCompressedWeight) {
  const PerceptionModel m = make_perception_model({"Happy", "ANGRY", "other"});
  ASSERT_EQ(m.salience.size(), 3);
  EXPECT_EQ(m.salience[0], 1.1);
  EXPECT_EQ(m.salience[1], 1.5);  // angry is the most salient, case-insensitive
  EXPECT_EQ(m.salience[2], 1.0);
  EXPECT_EQ(m.gamma, 0.6);
  const Eigen::Vector3d w(0.25, 0.5, 0.0), v(0.0, 0.2, 0.3);
  const Eigen::VectorXd p = m.perceive(w);
  EXPECT_NEAR(p[0], 1.1 * std::pow(0.25, 0.6), 1e-12);
  EXPECT_NEAR(p[1], 1.5 * std::pow(0.5, 0.6), 1e-12);
  EXPECT_EQ(p[2], 0.0);
  const double dx = 1.1 * std::pow(0.25, 0.6), dy = 1.5 * (std::pow(0.5, 0.6) - std::pow(0.2, 0.6)),
               dz = std::pow(0.3, 0.6);
  EXPECT_NEAR(m.distance(w, v), std::sqrt(dx * dx + dy * dy + dz * dz), 1e-12);
  // Compressive: half the weight is seen as more than half.
  EXPECT_GT(m.perceive(Eigen::Vector3d(0.5, 0, 0))[0],
            0.5 * m.perceive(Eigen::Vector3d(1, 0, 0))[0]);
  EXPECT_EQ(model_choice(m, w, w * 0.9, v), 'a');
  EXPECT_EQ(model_choice(m, w, v, w * 0.9), 'c');
  EXPECT_EQ(model_choice(m, w, v, v), 0);
  PerceptionOptions bad;
  bad.gamma = 0;
  EXPECT_THROW(make_perception_model(kEmotions, bad), InputError);
}

struct Simulated {
  ExpressionSet e;
  testing::TripletList list;
  PerceptionModel model;
  std::vector<QualificationItem> qual;
  SimulatedStudy study;
};

Simulated simulate(int m, const SimulationOptions& o) {
  Simulated s;
  s.e = faces(m, 17);
  s.list = testing::every_triplet(m, "q");
  s.model = make_perception_model(kEmotions);
  QualificationOptions q;
  q.items = 5;
  q.max_ratio = 0.35;
  s.qual = qualification_test(s.model.distances(s.e.weights), q);
  s.study = simulate_triplet_study(s.e, s.model, s.list.triplets, s.list.ids, s.qual, o);
  return s;
}

TEST(SimulatedObservers, ReproducibleFromTheSeedAndNamedSimulated) {
  SimulationOptions o;
  o.observers = 40;
  o.seed = 5;
  const Simulated a = simulate(9, o), b = simulate(9, o);
  o.seed = 6;
  const Simulated c = simulate(9, o);
  ASSERT_EQ(a.study.responses.size(), b.study.responses.size());
  auto same = [](const Response& x, const Response& y) {
    return x.worker == y.worker && x.hit == y.hit && x.question == y.question &&
           x.triplet == y.triplet && x.a == y.a && x.c == y.c && x.choice == y.choice &&
           x.rt_ms == y.rt_ms && x.control == y.control && x.qualification == y.qualification;
  };
  for (size_t i = 0; i < a.study.responses.size(); ++i) {
    ASSERT_TRUE(same(a.study.responses[i], b.study.responses[i])) << i;
  }
  size_t differ = 0;
  for (size_t i = 0; i < std::min(a.study.responses.size(), c.study.responses.size()); ++i) {
    differ += !same(a.study.responses[i], c.study.responses[i]);
  }
  EXPECT_GT(differ, a.study.responses.size() / 2);
  for (const SimulatedObserver& ob : a.study.observers) EXPECT_EQ(ob.id.rfind("simulated-", 0), 0u);
  for (const Response& r : a.study.responses) EXPECT_EQ(r.worker.rfind("simulated-", 0), 0u);
  // The rows pass the reader's structural checks and carry controls and qualification.
  EXPECT_NO_THROW(check_responses(a.study.responses, "simulated"));
  long controls = 0, qual = 0;
  for (const Response& r : a.study.responses) {
    controls += r.control;
    qual += r.qualification;
  }
  EXPECT_EQ(qual, 40 * 5);
  EXPECT_EQ(controls, static_cast<long>(a.study.assignments.size()) * 2);
}

TEST(SimulatedObservers, JudgmentsAgreeWithTheNoiselessModel) {
  SimulationOptions o;
  o.observers = 60;
  o.observer.careless_share = o.observer.too_fast_share = 0;
  const Simulated s = simulate(12, o);
  std::map<std::string, int> index;
  for (int i = 0; i < s.e.size(); ++i) index[s.e.ids[i]] = i;
  auto w = [&](const std::string& id) -> Eigen::VectorXd {
    return s.e.weights.row(index.at(id)).transpose();
  };
  long agree = 0, n = 0;
  for (const Response& r : s.study.responses) {
    if (r.control || r.qualification) continue;
    const char truth = model_choice(s.model, w(r.ref), w(r.a), w(r.c));
    if (truth == 0) continue;
    agree += r.choice == truth;
    ++n;
  }
  const double rate = static_cast<double>(agree) / n;
  EXPECT_GT(rate, 0.7) << n << " answers";  // chance: 0.5
  EXPECT_LT(rate, 0.98);                    // the observers are noisy, not the model itself
  // Majority labels agree with the model better still.
  const AggregationResult agg =
      aggregate_responses(s.study.responses, s.e, s.list.triplets, s.list.ids, s.qual);
  long lab_agree = 0, lab_n = 0;
  for (const LabeledTriplet& l : agg.labels) {
    const char truth =
        model_choice(s.model, s.e.weights.row(l.ref).transpose(), s.e.weights.row(l.a).transpose(),
                     s.e.weights.row(l.c).transpose());
    if (truth == 0) continue;
    lab_agree += (truth == 'a') == (l.r == 1);
    ++lab_n;
  }
  EXPECT_GT(static_cast<double>(lab_agree) / lab_n, 0.88);
  EXPECT_GT(static_cast<double>(lab_agree) / lab_n, rate);
}

TEST(SimulatedObservers, CarelessAndTooFastObserversAreCaughtByTheRules) {
  SimulationOptions o;
  o.observers = 100;
  o.observer.careless_share = 0.1;
  o.observer.too_fast_share = 0.1;
  o.seed = 21;
  const Simulated s = simulate(18, o);  // 18 * C(17, 2) = 2448 triplets, 245 HITs x 20
  int careless = 0, fast = 0;
  for (const auto& ob : s.study.observers) {
    careless += ob.kind == ObserverKind::kCareless;
    fast += ob.kind == ObserverKind::kTooFast;
  }
  EXPECT_EQ(careless, 10);
  EXPECT_EQ(fast, 10);
  const AggregationResult agg =
      aggregate_responses(s.study.responses, s.e, s.list.triplets, s.list.ids, s.qual);
  std::map<std::string, const WorkerSummary*> by_id;
  for (const WorkerSummary& w : agg.workers) by_id[w.worker] = &w;
  int normal = 0, normal_failed_qual = 0, normal_removed = 0;
  int bad_active = 0, bad_active_removed = 0, fast_hits = 0, fast_hits_rejected = 0;
  for (const SimulatedObserver& ob : s.study.observers) {
    const auto it = by_id.find(ob.id);
    ASSERT_NE(it, by_id.end()) << ob.id;
    const WorkerSummary& w = *it->second;
    const bool removed = !w.qualified || w.dropped;
    if (ob.kind == ObserverKind::kNormal) {
      ++normal;
      normal_failed_qual += !w.qualified;
      normal_removed += removed;
      continue;
    }
    if (!w.qualified) continue;  // (by chance; they answer the test like normal observers)
    if (ob.kind == ObserverKind::kTooFast) {
      fast_hits += w.hits;
      fast_hits_rejected += w.hits_rejected;
    }
    // With 12 or more HITs a careless worker has >= 3 rejected (both controls wrong with
    // probability 1/4 each HIT) with high probability; a too-fast worker with 3 HITs.
    if (w.hits >= (ob.kind == ObserverKind::kTooFast ? 3 : 12)) {
      ++bad_active;
      bad_active_removed += removed;
    }
  }
  ASSERT_GT(bad_active, 8);
  EXPECT_GE(bad_active_removed, bad_active - 1);
  ASSERT_GT(fast_hits, 0);
  EXPECT_EQ(fast_hits_rejected, fast_hits);  // every too-fast HIT is below the SD
  // Normal observers fail the 5-item test by a lapse or noise now and then (a few
  // percent), and rule (d) drops some of the most active ones: about 2% of normal HITs
  // have both controls wrong, so a worker with 150 HITs expects 3 rejections.
  EXPECT_LE(normal_failed_qual, normal / 8);
  EXPECT_LE(normal_removed, normal / 5);
  // Removed workers: roughly the configured 20% plus those normal ones.
  const int removed_total = agg.report.workers_failed_qualification + agg.report.workers_dropped;
  EXPECT_GE(removed_total, 14);
  EXPECT_LE(removed_total, 20 + normal / 5);
  // Rejected HITs: the too-fast workers' share of the HITs and a quarter of the careless ones'.
  EXPECT_GT(agg.report.hits_rejected_share, 0.03);
  EXPECT_LT(agg.report.hits_rejected_share, 0.25);
  for (const RuleStatus& r : agg.report.rules) EXPECT_TRUE(r.applied) << r.rule << ": " << r.note;
}

TEST(SimulatedObservers, CategorisationFollowsTheModelAndFavoursAngry) {
  const PerceptionModel m = make_perception_model(kEmotions);
  const Eigen::MatrixXd seeds = seed_faces(kEmotions);  // happy, angry, surprised, sad
  ASSERT_EQ(seeds.rows(), 4);
  EXPECT_EQ(seeds(1, 1), 1.0);
  EXPECT_EQ(seeds(2, 3), 1.0);
  EXPECT_EQ(seeds.sum(), 4.0);
  EXPECT_THROW(seed_faces(kEmotions, {"happy", "disgust"}), InputError);
  const ExpressionSet e = faces(28, 3);
  CategorisationOptions o;
  o.seed = 4;
  const CategorisationResult r = simulate_categorisation(e.weights, seeds, m, o);
  ASSERT_EQ(r.assignments.rows(), 50);
  ASSERT_EQ(r.votes.rows(), 28);
  EXPECT_EQ(r.votes.sum(), 50 * 28);
  for (const std::string& id : r.observer_ids) EXPECT_EQ(id.rfind("simulated-", 0), 0u);
  // Independent nearest seed by the model's formula.
  int agree = 0;
  for (int f = 0; f < 28; ++f) {
    int best = 0;
    double dbest = 1e300;
    for (int k = 0; k < 4; ++k) {
      double d2 = 0;
      for (int t = 0; t < 5; ++t) {
        const double p = m.salience[t] * std::pow(e.weights(f, t), 0.6);
        const double q = m.salience[t] * seeds(k, t);
        d2 += (p - q) * (p - q);
      }
      if (d2 < dbest) {
        dbest = d2;
        best = k;
      }
    }
    agree += r.clusters[f] == best;
    EXPECT_EQ(r.votes.row(f).maxCoeff(), r.votes(f, r.clusters[f]));
  }
  EXPECT_GE(agree, 22);
  // The seeds themselves are categorised as themselves.
  const CategorisationResult self = simulate_categorisation(seeds, seeds, m, o);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(self.clusters[k], k);
  // Even mixes of angry with another emotion look angry (angry is the most salient).
  Eigen::MatrixXd mixes = Eigen::MatrixXd::Zero(3, 5);
  mixes(0, 0) = mixes(0, 1) = 0.5;  // happy + angry
  mixes(1, 1) = mixes(1, 2) = 0.5;  // angry + sad
  mixes(2, 1) = mixes(2, 3) = 0.5;  // angry + surprised
  const CategorisationResult mix = simulate_categorisation(mixes, seeds, m, o);
  for (int f = 0; f < 3; ++f) EXPECT_EQ(mix.clusters[f], 1) << "mix " << f;
  // Reproducible.
  const CategorisationResult again = simulate_categorisation(e.weights, seeds, m, o);
  EXPECT_EQ(again.assignments, r.assignments);
  o.seed = 5;
  EXPECT_NE(simulate_categorisation(e.weights, seeds, m, o).assignments, r.assignments);
}

}  // namespace
}  // namespace blendmetric
