#include "blendmetric/experiment/hit_design.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "blendmetric/io/input_error.h"
#include "support/cli_runner.h"
#include "support/triplet_lists.h"

namespace blendmetric {
namespace {

TEST(HitDesign, TwelveQuestionsTwoControlsRepeatingEarlierOnesSwapped) {
  for (int num_triplets : {10, 57, 2905}) {
    HitDesignOptions o;
    o.seed = 7;
    const HitPlan plan = plan_hits(num_triplets, o);
    EXPECT_EQ(static_cast<int>(plan.hits.size()), (num_triplets + 9) / 10);
    std::map<int, int> originals;  // triplet -> times an original question
    std::set<std::string> ids;
    for (const Hit& h : plan.hits) {
      EXPECT_TRUE(ids.insert(h.id).second);
      ASSERT_EQ(h.questions.size(), 12u);
      int controls = 0;
      std::set<int> in_hit, repeated;
      for (size_t p = 0; p < h.questions.size(); ++p) {
        const HitQuestion& q = h.questions[p];
        ASSERT_GE(q.triplet, 0);
        ASSERT_LT(q.triplet, num_triplets);
        if (!q.control) {
          EXPECT_TRUE(in_hit.insert(q.triplet).second) << "a triplet twice as original in " << h.id;
          ++originals[q.triplet];
          EXPECT_EQ(q.repeats, -1);
          continue;
        }
        ++controls;
        ASSERT_GE(q.repeats, 0);
        ASSERT_LT(q.repeats + 2, static_cast<int>(p) + 1);  // at least 2 positions earlier
        const HitQuestion& orig = h.questions[q.repeats];
        EXPECT_FALSE(orig.control);
        EXPECT_EQ(orig.triplet, q.triplet);
        EXPECT_NE(orig.swapped, q.swapped);
        EXPECT_TRUE(repeated.insert(q.repeats).second) << "two controls repeat one question";
      }
      EXPECT_EQ(controls, 2);
    }
    // Every triplet is an original somewhere; only fillers of the last HIT twice.
    ASSERT_EQ(static_cast<int>(originals.size()), num_triplets);
    int twice = 0;
    for (const auto& [t, n] : originals) {
      EXPECT_LE(n, 2);
      twice += n == 2;
    }
    EXPECT_EQ(twice, static_cast<int>(plan.hits.size()) * 10 - num_triplets);
  }
}

TEST(HitDesign, EveryTripletGetsKVotesAndNoWorkerSeesATripletTwice) {
  const int num_triplets = 203, workers = 40;
  HitDesignOptions o;
  o.votes_per_triplet = 20;
  o.seed = 3;
  const HitPlan plan = plan_hits(num_triplets, o);
  std::vector<double> activity(workers);
  for (int w = 0; w < workers; ++w) activity[w] = 1.0 + (w % 7);  // uneven activity
  const std::vector<HitAssignment> as = assign_workers(plan, activity, 11);
  ASSERT_EQ(as.size(), plan.hits.size() * 20);
  std::vector<int> votes(num_triplets, 0);
  std::map<std::pair<int, int>, int> seen;  // (worker, triplet) -> HITs showing it
  std::map<int, std::set<int>> hit_workers;
  for (const HitAssignment& a : as) {
    EXPECT_TRUE(hit_workers[a.hit].insert(a.worker).second) << "worker twice on a HIT";
    std::set<int> triplets;
    for (const HitQuestion& q : plan.hits[a.hit].questions) {
      if (!q.control) ++votes[q.triplet];
      triplets.insert(q.triplet);
    }
    for (int t : triplets) ++seen[{a.worker, t}];
  }
  for (int t = 0; t < num_triplets; ++t) EXPECT_GE(votes[t], 20) << "triplet " << t;
  for (const auto& [wt, n] : seen)
    EXPECT_EQ(n, 1) << "worker " << wt.first << " triplet " << wt.second;
  // The more active workers take more HITs.
  std::vector<int> per_worker(workers, 0);
  for (const HitAssignment& a : as) ++per_worker[a.worker];
  int low = 0, high = 0;
  for (int w = 0; w < workers; ++w) {
    if (w % 7 == 0) low += per_worker[w];
    if (w % 7 == 6) high += per_worker[w];
  }
  EXPECT_GT(high, low);
}

TEST(HitDesign, TooSmallPoolIsAnError) {
  const HitPlan plan = plan_hits(30, {});
  EXPECT_THROW(assign_workers(plan, std::vector<double>(19, 1.0), 1), InputError);
  EXPECT_NO_THROW(assign_workers(plan, std::vector<double>(20, 1.0), 1));
}

TEST(HitDesign, DeterministicFromTheSeed) {
  HitDesignOptions o;
  o.seed = 99;
  const HitPlan a = plan_hits(500, o), b = plan_hits(500, o);
  o.seed = 100;
  const HitPlan c = plan_hits(500, o);
  auto flat = [](const HitPlan& p) {
    std::vector<int> v;
    for (const Hit& h : p.hits) {
      for (const HitQuestion& q : h.questions) {
        v.insert(v.end(), {q.triplet, q.swapped, q.control, q.repeats});
      }
    }
    return v;
  };
  EXPECT_EQ(flat(a), flat(b));
  EXPECT_NE(flat(a), flat(c));
  const std::vector<double> act(30, 1.0);
  auto workers = [](const std::vector<HitAssignment>& as) {
    std::vector<int> v;
    for (const auto& x : as) v.push_back(x.worker);
    return v;
  };
  const HitPlan small = plan_hits(40, {});
  EXPECT_EQ(workers(assign_workers(small, act, 5)), workers(assign_workers(small, act, 5)));
  EXPECT_NE(workers(assign_workers(small, act, 5)), workers(assign_workers(small, act, 6)));
}

TEST(HitDesign, BadOptionsAreErrors) {
  HitDesignOptions o;
  o.controls_per_hit = 12;
  EXPECT_THROW(plan_hits(100, o), InputError);
  o = {};
  o.questions_per_hit = 3;  // one original, two controls
  EXPECT_THROW(plan_hits(100, o), InputError);
  o = {};
  o.min_control_gap = 11;
  EXPECT_THROW(plan_hits(100, o), InputError);
  EXPECT_THROW(plan_hits(5, {}), InputError);  // cannot fill one HIT
  EXPECT_THROW(plan_hits(0, {}), InputError);
  o = {};
  o.controls_per_hit = 0;
  const HitPlan p = plan_hits(25, o);
  ASSERT_EQ(p.hits.size(), 3u);
  for (const Hit& h : p.hits) {
    for (const HitQuestion& q : h.questions) EXPECT_FALSE(q.control);
  }
}

// Distances of points on a line: |x_i - x_j|.
Eigen::MatrixXd line_distances(const std::vector<double>& x) {
  const int m = static_cast<int>(x.size());
  Eigen::MatrixXd d(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) d(i, j) = std::abs(x[i] - x[j]);
  }
  return d;
}

TEST(HitDesign, QualificationItemsAreEasyWithTheCloserAnswer) {
  const std::vector<double> x = {0, 0.1, 0.15, 1, 1.2, 3, 3.05, 7};
  const Eigen::MatrixXd d = line_distances(x);
  QualificationOptions o;
  o.items = 6;
  o.max_ratio = 0.3;
  const auto items = qualification_test(d, o);
  ASSERT_EQ(items.size(), 6u);
  std::set<std::string> ids;
  int closer_in_a = 0;
  for (const QualificationItem& q : items) {
    EXPECT_TRUE(ids.insert(q.id).second);
    const double da = std::abs(x[q.ref] - x[q.a]), dc = std::abs(x[q.ref] - x[q.c]);
    const double closer = std::min(da, dc), farther = std::max(da, dc);
    EXPECT_LE(closer, 0.3 * farther);
    EXPECT_GT(closer, 0);
    EXPECT_EQ(q.answer, da < dc ? 'a' : 'c');
    EXPECT_NEAR(q.ratio, closer / farther, 1e-12);
    closer_in_a += q.answer == 'a';
  }
  // Six items over eight references: six distinct references.
  std::set<int> refs;
  for (const auto& q : items) refs.insert(q.ref);
  EXPECT_EQ(refs.size(), 6u);
  o.seed = 2;
  const auto again = qualification_test(d, o);
  EXPECT_EQ(again.size(), 6u);
  // Not enough easy triplets: equally spaced points have ratio >= 1/(m-2).
  o.items = 3;
  o.max_ratio = 0.05;
  EXPECT_THROW(qualification_test(line_distances({0, 1, 2, 3, 4}), o), InputError);
  EXPECT_THROW(qualification_test(Eigen::MatrixXd::Zero(3, 4), {}), InputError);
}

TEST(HitDesign, QualificationFileRoundTrip) {
  ExpressionSet e;
  e.ids = {"n", "x", "y", "z"};
  e.weights = Eigen::MatrixXd::Zero(4, 1);
  std::vector<QualificationItem> items = {{"qual01", 0, 1, 2, 'c', 0.1},
                                          {"qual02", 3, 2, 0, 'a', 0.2}};
  testing::TempDir dir;
  write_qualification(dir / "q.csv", e, items);
  const auto back = read_qualification(dir / "q.csv", e);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].id, "qual02");
  EXPECT_EQ(back[1].ref, 3);
  EXPECT_EQ(back[1].a, 2);
  EXPECT_EQ(back[1].c, 0);
  EXPECT_EQ(back[0].answer, 'c');
  EXPECT_EQ(back[0].closer(), 2);
  testing::write_text(dir / "bad.csv", "item,ref,a,c,answer\nq1,n,x,y,b\n");
  try {
    read_qualification(dir / "bad.csv", e);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("bad.csv:2: column 'answer'"), std::string::npos);
  }
}

TEST(HitDesign, PlanFileListsShownOrientation) {
  const ExpressionSet e = testing::numbered_expressions(5);
  const testing::TripletList l = testing::every_triplet(5, "q");
  const std::vector<Triplet>& ts = l.triplets;
  const std::vector<std::string>& ids = l.ids;
  const HitPlan plan = plan_hits(static_cast<int>(ts.size()), {});
  testing::TempDir dir;
  write_hit_plan(dir / "plan.csv", plan, e, ts, ids);
  const std::string text = testing::read_text(dir / "plan.csv");
  EXPECT_EQ(text.rfind("hit,question,triplet,ref,a,c,control,repeats\n", 0), 0u);
  const HitQuestion& q = plan.hits[0].questions[0];
  const Triplet& t = ts[q.triplet];
  const std::string a = e.ids[q.swapped ? t.c : t.a], c = e.ids[q.swapped ? t.a : t.c];
  EXPECT_NE(
      text.find("h0001,1," + ids[q.triplet] + "," + e.ids[t.ref] + "," + a + "," + c + ",0,\n"),
      std::string::npos);
}

}  // namespace
}  // namespace blendmetric
