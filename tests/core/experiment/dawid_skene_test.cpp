#include "blendmetric/experiment/dawid_skene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace blendmetric {
namespace {

// Workers with known accuracies answer items with known truth in random orientation.
struct Crowd {
  std::vector<int> truth;  // 1: canonical A closer
  std::vector<BinaryVote> votes;
};

Crowd make_crowd(const std::vector<double>& accuracy, int items, int votes_per_item,
                 unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Crowd c;
  const int workers = static_cast<int>(accuracy.size());
  for (int i = 0; i < items; ++i) {
    c.truth.push_back(u(gen) < 0.5);
    std::vector<int> ws(workers);
    for (int w = 0; w < workers; ++w) ws[w] = w;
    std::shuffle(ws.begin(), ws.end(), gen);
    for (int k = 0; k < votes_per_item; ++k) {
      const int w = ws[k];
      const bool correct = u(gen) < accuracy[w];
      const bool picks_canonical_a = correct == static_cast<bool>(c.truth[i]);
      const bool swapped = u(gen) < 0.5;
      c.votes.push_back({i, w, swapped, picks_canonical_a != swapped});
    }
  }
  return c;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<int> idx(v.size());
    for (size_t i = 0; i < v.size(); ++i) idx[i] = static_cast<int>(i);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return v[a] < v[b]; });
    std::vector<double> r(v.size());
    for (size_t i = 0; i < idx.size(); ++i) r[idx[i]] = static_cast<double>(i);
    return r;
  };
  const auto rx = ranks(x), ry = ranks(y);
  const double n = static_cast<double>(x.size());
  double d2 = 0;
  for (size_t i = 0; i < x.size(); ++i) d2 += (rx[i] - ry[i]) * (rx[i] - ry[i]);
  return 1 - 6 * d2 / (n * (n * n - 1));
}

TEST(DawidSkene, RecoversWorkerAccuracies) {
  std::vector<double> acc;
  for (int w = 0; w < 20; ++w) acc.push_back(0.55 + 0.4 * w / 19.0);
  const Crowd c = make_crowd(acc, 1500, 9, 1);
  for (bool two_coin : {false, true}) {
    DawidSkeneOptions o;
    o.two_coin = two_coin;
    const DawidSkeneResult r = dawid_skene(1500, 20, c.votes, o);
    EXPECT_TRUE(r.converged);
    std::vector<double> est;
    for (int w = 0; w < 20; ++w) {
      est.push_back(r.workers[w].accuracy());
      // About 675 votes each: binomial sd <= 0.02; allow 3 sd plus EM error.
      EXPECT_NEAR(r.workers[w].accuracy(), acc[w], 0.07) << "worker " << w;
    }
    EXPECT_GT(spearman(acc, est), 0.9);
  }
}

TEST(DawidSkene, TwoCoinModelRecoversAPositionBias) {
  // Worker 0 is right 95% of the time when the closer face is in panel A, 65% in C.
  const int items = 3000;
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<BinaryVote> votes;
  const double p_first[] = {0.95, 0.85, 0.8, 0.9, 0.8};
  const double p_second[] = {0.65, 0.85, 0.8, 0.9, 0.8};
  for (int i = 0; i < items; ++i) {
    const bool truth_a = u(gen) < 0.5;
    for (int w = 0; w < 5; ++w) {
      const bool swapped = u(gen) < 0.5;
      const bool closer_in_panel_a = truth_a != swapped;
      const bool correct = u(gen) < (closer_in_panel_a ? p_first[w] : p_second[w]);
      votes.push_back({i, w, swapped, correct == closer_in_panel_a});
    }
  }
  const DawidSkeneResult r = dawid_skene(items, 5, votes);
  EXPECT_NEAR(r.workers[0].p_first, 0.95, 0.03);
  EXPECT_NEAR(r.workers[0].p_second, 0.65, 0.04);
  EXPECT_NEAR(r.workers[1].p_first, 0.85, 0.04);
}

TEST(DawidSkene, BeatsMajorityWhenFewWorkersAreReliable) {
  std::vector<double> acc(20, 0.56);
  acc[0] = acc[1] = acc[2] = 0.95;
  const Crowd c = make_crowd(acc, 2000, 20, 4);  // every worker votes on every item
  const DawidSkeneResult r = dawid_skene(2000, 20, c.votes);
  std::vector<int> for_a(2000, 0), n(2000, 0);
  for (const BinaryVote& v : c.votes) {
    for_a[v.item] += v.chose_a != v.swapped;
    ++n[v.item];
  }
  int ds_right = 0, mv_right = 0;
  for (int i = 0; i < 2000; ++i) {
    ds_right += (r.posterior_a[i] > 0.5) == static_cast<bool>(c.truth[i]);
    // Majority of 20; a tie counts as half right.
    if (2 * for_a[i] == n[i]) {
      mv_right += i % 2;
    } else {
      mv_right += (2 * for_a[i] > n[i]) == static_cast<bool>(c.truth[i]);
    }
  }
  const double ds_acc = ds_right / 2000.0, mv_acc = mv_right / 2000.0;
  EXPECT_GT(ds_acc, mv_acc + 0.05) << "DS " << ds_acc << " MV " << mv_acc;
  EXPECT_GT(ds_acc, 0.97);
  for (int w = 0; w < 3; ++w) EXPECT_GT(r.workers[w].accuracy(), 0.9);
  for (int w = 3; w < 20; ++w) EXPECT_LT(r.workers[w].accuracy(), 0.65);
}

TEST(DawidSkene, RelabellingTheCanonicalOrientationMirrorsThePosteriors) {
  std::vector<double> acc = {0.9, 0.7, 0.6, 0.8, 0.55, 0.75};
  Crowd c = make_crowd(acc, 300, 4, 2);
  const DawidSkeneResult r = dawid_skene(300, 6, c.votes);
  for (BinaryVote& v : c.votes) v.swapped = !v.swapped;  // canonical A and C exchanged
  const DawidSkeneResult m = dawid_skene(300, 6, c.votes);
  for (int i = 0; i < 300; ++i) EXPECT_NEAR(m.posterior_a[i], 1 - r.posterior_a[i], 1e-9);
  for (int w = 0; w < 6; ++w) {
    EXPECT_NEAR(m.workers[w].p_first, r.workers[w].p_first, 1e-9);
    EXPECT_NEAR(m.workers[w].p_second, r.workers[w].p_second, 1e-9);
  }
}

}  // namespace
}  // namespace blendmetric
