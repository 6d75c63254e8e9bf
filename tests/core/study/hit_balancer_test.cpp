#include "blendmetric/study/hit_balancer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace blendmetric {
namespace {

bool share_item(const Hit& x, const Hit& y) {
  for (const HitQuestion& a : x.questions) {
    for (const HitQuestion& b : y.questions) {
      if (a.triplet == b.triplet) return true;
    }
  }
  return false;
}

TEST(HitBalancer, ArrivalsKeepCountsWithinOneAndFillEveryHitToTarget) {
  // 57 triplets: 6 HITs, the last filled from another (so two HITs share triplets).
  const HitPlan plan = plan_hits(57, HitDesignOptions{});
  const int target = 4;
  HitBalancer b(plan.hits, 57);
  std::vector<std::vector<int>> given;  // per worker
  int w = 0;
  for (; w < 1000; ++w) {
    const auto h = b.choose("w" + std::to_string(w), target);
    if (!h) break;
    b.assigned(*h, "w" + std::to_string(w));
    b.completed(*h);
    std::vector<int> staffed;
    for (int k = 0; k < b.hits(); ++k) staffed.push_back(b.done(k));
    // Balanced at every moment, not only at the end.
    EXPECT_LE(*std::max_element(staffed.begin(), staffed.end()) -
                  *std::min_element(staffed.begin(), staffed.end()),
              1);
  }
  EXPECT_EQ(w, static_cast<int>(plan.hits.size()) * target);
  for (int k = 0; k < b.hits(); ++k) EXPECT_EQ(b.done(k), target);
}

TEST(HitBalancer, NoWorkerIsGivenTwoHitsSharingATriplet) {
  const HitPlan plan = plan_hits(57, HitDesignOptions{});
  HitBalancer b(plan.hits, 57);
  // Few workers coming back again and again.
  std::map<std::string, std::vector<int>> history;
  for (int round = 0; round < 50; ++round) {
    for (int w = 0; w < 5; ++w) {
      const std::string id = "w" + std::to_string(w);
      const auto h = b.choose(id, 20);
      if (!h) continue;
      for (int earlier : history[id]) {
        EXPECT_FALSE(
            share_item(plan.hits[static_cast<size_t>(earlier)], plan.hits[static_cast<size_t>(*h)]))
            << id << " got " << plan.hits[static_cast<size_t>(*h)].id << " after "
            << plan.hits[static_cast<size_t>(earlier)].id;
      }
      history[id].push_back(*h);
      b.assigned(*h, id);
      b.completed(*h);
    }
  }
  // Each of the 5 workers could do every HIT except one of the sharing pair.
  for (const auto& [id, hits] : history) EXPECT_EQ(hits.size(), plan.hits.size() - 1) << id;
}

TEST(HitBalancer, ReleasedHitIsGivenToTheNextWorker) {
  const HitPlan plan = plan_hits(20, HitDesignOptions{});  // 2 HITs
  HitBalancer b(plan.hits, 20);
  const auto h1 = b.choose("a", 1);
  ASSERT_TRUE(h1);
  b.assigned(*h1, "a");
  const auto h2 = b.choose("b", 1);
  ASSERT_TRUE(h2);
  EXPECT_NE(*h1, *h2);
  b.assigned(*h2, "b");
  EXPECT_FALSE(b.choose("c", 1)) << "both HITs are taken";
  b.released(*h1);  // "a" abandoned it
  const auto h3 = b.choose("c", 1);
  ASSERT_TRUE(h3);
  EXPECT_EQ(*h3, *h1);
  const auto again = b.choose("a", 2);
  EXPECT_TRUE(!again || *again != *h1) << "a has seen that HIT's triplets";
}

// A claim withdrawn unanswered is as if it never happened: the HIT is free again, the
// worker may be given it again, and a worker with nothing else seen leaves no state.
TEST(HitBalancer, AWithdrawnClaimLeavesNoTraceOfTheWorker) {
  const HitPlan plan = plan_hits(20, HitDesignOptions{});  // 2 HITs
  HitBalancer b(plan.hits, 20);
  const auto h1 = b.choose("ghost", 1);
  ASSERT_TRUE(h1);
  b.assigned(*h1, "ghost");
  EXPECT_EQ(b.workers(), 1u);
  EXPECT_EQ(b.in_progress(*h1), 1);
  b.withdrawn(*h1, "ghost");
  EXPECT_EQ(b.in_progress(*h1), 0);
  EXPECT_EQ(b.workers(), 0u);
  EXPECT_FALSE(b.has_seen("ghost", plan.hits[static_cast<size_t>(*h1)].questions[0].triplet));

  // A worker who finished one HIT keeps it seen when a later claim is withdrawn.
  const auto done = b.choose("real", 1);
  ASSERT_TRUE(done);
  b.assigned(*done, "real");
  b.completed(*done);
  const auto later = b.choose("real", 1);
  ASSERT_TRUE(later);
  ASSERT_NE(*later, *done);
  b.assigned(*later, "real");
  b.withdrawn(*later, "real");
  EXPECT_EQ(b.workers(), 1u);
  EXPECT_TRUE(b.has_seen("real", plan.hits[static_cast<size_t>(*done)].questions[0].triplet));
  EXPECT_FALSE(b.has_seen("real", plan.hits[static_cast<size_t>(*later)].questions[0].triplet));
}

}  // namespace
}  // namespace blendmetric
