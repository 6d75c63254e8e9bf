// The assignment policy without HTTP: typed requests in, typed decisions out, the time a
// parameter (no sleeping). Fewest workers first, no triplet twice for one worker, the
// per-address bound on unanswered claims, the claim and HIT timeouts, the qualification
// gate, resuming (across a restart too), completions per worker, adaptive composition,
// and answers durable in the store before they are acknowledged.
#include "blendmetric/server/assignment_policy.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>

#include "blendmetric/server/study_store.h"
#include "blendmetric/study/study_config.h"
#include "blendmetric/study/study_plan.h"
#include "support/cli_runner.h"
#include "support/study_fixture.h"

namespace blendmetric::server {
namespace {

using testing::TempDir;
using Kind = SessionDecision::Kind;

constexpr double kStart = 1000.0;  // seconds

// A study folder's config and plan, its store and a policy over them; `reopen` is a
// server restart.
class Study {
 public:
  explicit Study(const std::function<void(StudyConfig&)>& configure = nullptr, int votes = 3) {
    testing::make_test_study(tmp_ / "s", votes);
    config = read_study_config(tmp_ / "s" / "study.json");
    plan = read_study_plan(tmp_ / "s" / "plan.json");
    if (configure) configure(config);
    open();
  }
  void reopen() {
    policy.reset();
    store.reset();
    open();
  }
  std::string database() const { return (tmp_ / "s" / "responses.sqlite").string(); }

  StudyConfig config;
  StudyPlan plan;
  std::unique_ptr<StudyStore> store;
  std::unique_ptr<AssignmentPolicy> policy;

 private:
  void open() {
    store = std::make_unique<StudyStore>(database());
    policy = std::make_unique<AssignmentPolicy>(config, plan, *store);
  }
  TempDir tmp_;
};

SessionDecision arrive(Study& s, const std::string& worker, double now = kStart,
                       const std::string& address = "198.51.100.1", const std::string& page = "") {
  SessionRequest r;
  r.worker = worker;
  r.page = page;
  return s.policy->session(r, address, now);
}

AnswerDecision answer(Study& s, const HeldHit& h, bool qualification, int question,
                      const std::string& choice, double now = kStart,
                      const std::string& page = "") {
  AnswerRequest a;
  a.assignment = h.row.id;
  a.token = h.row.token;
  a.page = page;
  a.qualification = qualification;
  a.question = question;
  a.choice = choice;
  return s.policy->answer(a, now);
}

std::string key(const StudyPlan& plan, size_t item) {
  return std::string(1, plan.qualification.at(item).answer);
}
std::string wrong(const StudyPlan& plan, size_t item) { return key(plan, item) == "a" ? "c" : "a"; }

void qualify(Study& s, const HeldHit& h, double now = kStart) {
  for (size_t i = 0; i < s.plan.qualification.size(); ++i)
    ASSERT_EQ(answer(s, h, true, static_cast<int>(i) + 1, key(s.plan, i), now).verdict,
              Verdict::kStored);
}

void finish(Study& s, const HeldHit& h, double now = kStart) {
  for (size_t i = 0; i < h.hit.questions.size(); ++i)
    ASSERT_EQ(answer(s, h, false, static_cast<int>(i) + 1, i % 2 ? "c" : "a", now).verdict,
              Verdict::kStored);
  ASSERT_EQ(s.policy->complete(h.row.id, h.row.token, now), Verdict::kHitComplete);
}

TEST(AssignmentPolicy, ArrivingWorkersGetTheHitWithFewestWorkersFirst) {
  Study s([](StudyConfig& c) { c.max_unanswered_per_address = 0; });
  const size_t hits = s.plan.hits.hits.size();
  std::map<std::string, int> per_hit;
  for (size_t w = 0; w < 3 * hits; ++w) {
    const SessionDecision d = arrive(s, "w" + std::to_string(w));
    ASSERT_EQ(d.kind, Kind::kAssigned) << w;
    ++per_hit[d.held.hit.id];
    int lo = 1 << 30, hi = 0;
    for (const Hit& h : s.plan.hits.hits)
      lo = std::min(lo, per_hit[h.id]), hi = std::max(hi, per_hit[h.id]);
    EXPECT_LE(hi - lo, 1) << "after " << w + 1 << " claims";
  }
  EXPECT_EQ(arrive(s, "one-too-many").kind, Kind::kFull);
  EXPECT_EQ(s.policy->status("one-too-many", "", kStart).kind, StatusDecision::Kind::kFull);
}

TEST(AssignmentPolicy, AWorkerNeverSeesATripletTwice) {
  Study s([](StudyConfig& c) { c.hits_per_participant = 0; });
  std::set<int> seen;
  int done = 0;
  for (;; ++done) {
    const SessionDecision d = arrive(s, "keen");
    if (d.kind == Kind::kFull) break;
    ASSERT_EQ(d.kind, Kind::kAssigned);
    if (done == 0) qualify(s, d.held);
    std::set<int> here;
    for (const HitQuestion& q : d.held.hit.questions) {
      if (!q.control) here.insert(q.triplet);
    }
    for (int t : here) EXPECT_TRUE(seen.insert(t).second) << "triplet " << t << " again";
    finish(s, d.held);
  }
  EXPECT_GT(done, 1) << "the worker must have been given several HITs";
}

TEST(AssignmentPolicy, OneAddressHoldsAtMostItsShareOfUnansweredClaims) {
  Study s([](StudyConfig& c) { c.max_unanswered_per_address = 3; });
  std::vector<HeldHit> claims;
  for (int i = 0; i < 3; ++i) {
    const SessionDecision d = arrive(s, "bot" + std::to_string(i), kStart, "10.0.0.1");
    ASSERT_EQ(d.kind, Kind::kAssigned);
    claims.push_back(d.held);
  }
  EXPECT_EQ(arrive(s, "bot3", kStart, "10.0.0.1").kind, Kind::kBusy);
  EXPECT_EQ(arrive(s, "real", kStart, "10.0.0.2").kind, Kind::kAssigned);
  // An answered claim is a participant's: it no longer counts, and one more fits.
  ASSERT_EQ(answer(s, claims[0], true, 1, key(s.plan, 0)).verdict, Verdict::kStored);
  EXPECT_EQ(arrive(s, "bot3", kStart, "10.0.0.1").kind, Kind::kAssigned);
  EXPECT_EQ(arrive(s, "bot4", kStart, "10.0.0.1").kind, Kind::kBusy);
}

TEST(AssignmentPolicy, AClaimNeverAnsweredIsWithdrawnAfterTheClaimTimeout) {
  Study s;
  const double timeout = 60 * s.config.claim_timeout_minutes;
  const SessionDecision d = arrive(s, "ghost");
  ASSERT_EQ(d.kind, Kind::kAssigned);
  EXPECT_EQ(s.policy->status("ghost", d.held.row.id, kStart + timeout - 1).kind,
            StatusDecision::Kind::kActive);
  const StatusDecision st = s.policy->status("ghost", d.held.row.id, kStart + timeout + 1);
  EXPECT_EQ(st.kind, StatusDecision::Kind::kTimedOut);
  EXPECT_FALSE(st.answered);
  EXPECT_TRUE(st.can_restart);
  EXPECT_FALSE(s.store->assignment(d.held.row.id)) << "withdrawn from the database too";
  EXPECT_EQ(answer(s, d.held, true, 1, key(s.plan, 0), kStart + timeout + 2).verdict,
            Verdict::kWithdrawn);
  const SessionDecision again = arrive(s, "ghost", kStart + timeout + 3);
  EXPECT_EQ(again.kind, Kind::kAssigned);
  EXPECT_NE(again.held.row.id, d.held.row.id);
}

TEST(AssignmentPolicy, AnAnsweredHitIsKeptPastTheClaimTimeoutAndReleasedAfterTheHitTimeout) {
  Study s;
  const double claim = 60 * s.config.claim_timeout_minutes;
  const double hit = 60 * s.config.hit_timeout_minutes;
  ASSERT_LT(claim, hit);
  const SessionDecision d = arrive(s, "slow");
  ASSERT_EQ(answer(s, d.held, true, 1, key(s.plan, 0)).verdict, Verdict::kStored);
  const SessionDecision kept = arrive(s, "slow", kStart + claim + 1);
  EXPECT_EQ(kept.kind, Kind::kResumed);
  EXPECT_EQ(kept.held.row.id, d.held.row.id);
  EXPECT_EQ(kept.held.answered_qualification, std::vector<int>{1});
  // The resume counts as being seen: the HIT timeout runs from there.
  const double late = kStart + claim + 1 + hit + 1;
  EXPECT_EQ(answer(s, d.held, true, 2, key(s.plan, 1), late).verdict, Verdict::kTimedOut);
  const StatusDecision st = s.policy->status("slow", d.held.row.id, late);
  EXPECT_EQ(st.kind, StatusDecision::Kind::kTimedOut);
  EXPECT_TRUE(st.answered);
  EXPECT_EQ(s.store->assignment(d.held.row.id)->status, AssignmentStatus::kAbandoned);
}

TEST(AssignmentPolicy, TheQualificationGateComesFirstAndScreensOutAWrongAnswer) {
  Study s;
  ASSERT_GE(s.plan.qualification.size(), 2u);
  const SessionDecision d = arrive(s, "careless");
  EXPECT_TRUE(d.held.needs_qualification);
  EXPECT_EQ(answer(s, d.held, false, 1, "a").verdict, Verdict::kQualificationFirst);
  const size_t last = s.plan.qualification.size() - 1;
  for (size_t i = 0; i < last; ++i) {
    const AnswerDecision a = answer(s, d.held, true, static_cast<int>(i) + 1, key(s.plan, i));
    EXPECT_EQ(a.verdict, Verdict::kStored);
    EXPECT_FALSE(a.qualified) << "not decided before every item is answered";
  }
  const AnswerDecision a = answer(s, d.held, true, static_cast<int>(last) + 1, wrong(s.plan, last));
  EXPECT_EQ(a.verdict, Verdict::kStored);
  EXPECT_EQ(a.qualified, std::optional<bool>(false));
  EXPECT_TRUE(a.screened_out);
  EXPECT_EQ(s.store->assignment(d.held.row.id)->status, AssignmentStatus::kScreenedOut);
  EXPECT_EQ(arrive(s, "careless").kind, Kind::kScreenedOut);
  EXPECT_EQ(s.policy->status("careless", "", kStart).kind, StatusDecision::Kind::kScreenedOut);
  EXPECT_EQ(answer(s, d.held, false, 1, "a").verdict, Verdict::kQualificationFirst);
  // Screened out across a restart too; one who passes goes on to the HIT.
  s.reopen();
  EXPECT_EQ(arrive(s, "careless").kind, Kind::kScreenedOut);
  const SessionDecision good = arrive(s, "careful");
  qualify(s, good.held);
  EXPECT_EQ(answer(s, good.held, false, 1, "a").verdict, Verdict::kStored);
  EXPECT_FALSE(arrive(s, "careful").held.needs_qualification);
}

// With the gate off a wrong practice answer does not end the session: the HIT goes on (the
// qualification rule of aggregation flags the worker later), also after a restart.
TEST(AssignmentPolicy, WithTheGateOffAFailedTestStillLetsTheWorkerAnswer) {
  Study s([](StudyConfig& c) { c.qualification_gate = false; });
  const SessionDecision d = arrive(s, "careless");
  const size_t last = s.plan.qualification.size() - 1;
  for (size_t i = 0; i < last; ++i)
    answer(s, d.held, true, static_cast<int>(i) + 1, key(s.plan, i));
  const AnswerDecision a = answer(s, d.held, true, static_cast<int>(last) + 1, wrong(s.plan, last));
  EXPECT_EQ(a.qualified, std::optional<bool>(false));
  EXPECT_FALSE(a.screened_out);
  EXPECT_EQ(answer(s, d.held, false, 1, "a").verdict, Verdict::kStored);
  s.reopen();
  EXPECT_EQ(answer(s, d.held, false, 2, "a").verdict, Verdict::kStored);
  EXPECT_EQ(s.policy->progress().workers_qualified, 0u);
}

TEST(AssignmentPolicy, TheSameWorkerResumesTheirHitInTheLastPageAndAfterARestart) {
  Study s;
  const SessionDecision first = arrive(s, "p", kStart, "198.51.100.1", "tab1");
  ASSERT_EQ(first.kind, Kind::kAssigned);
  ASSERT_EQ(answer(s, first.held, true, 1, key(s.plan, 0), kStart, "tab1").verdict,
            Verdict::kStored);
  const SessionDecision second = arrive(s, "p", kStart + 1, "203.0.113.9", "tab2");
  EXPECT_EQ(second.kind, Kind::kResumed);
  EXPECT_EQ(second.held.row.id, first.held.row.id);
  EXPECT_EQ(second.held.row.token, first.held.row.token);
  EXPECT_EQ(answer(s, first.held, true, 2, key(s.plan, 1), kStart + 2, "tab1").verdict,
            Verdict::kMoved);
  EXPECT_EQ(answer(s, first.held, true, 2, key(s.plan, 1), kStart + 2, "tab2").verdict,
            Verdict::kStored);
  EXPECT_EQ(answer(s, first.held, true, 2, key(s.plan, 1), kStart + 3, "tab2").verdict,
            Verdict::kDuplicate);
  EXPECT_EQ(answer(s, first.held, true, 2, wrong(s.plan, 1), kStart + 3, "tab2").verdict,
            Verdict::kChanged);
  s.reopen();
  const SessionDecision after = arrive(s, "p", kStart + 4);
  EXPECT_EQ(after.kind, Kind::kResumed);
  EXPECT_EQ(after.held.row.id, first.held.row.id);
  EXPECT_EQ(after.held.answered_qualification, (std::vector<int>{1, 2}));
  HeldHit forged = first.held;
  forged.row.token = std::string(forged.row.token.size(), '0');
  EXPECT_EQ(answer(s, forged, true, 3, key(s.plan, 2), kStart + 5).verdict, Verdict::kUnknown);
}

TEST(AssignmentPolicy, AParticipantWhoCompletedTheirHitsIsShownTheCompletion) {
  Study s;  // hits_per_participant 1
  ASSERT_EQ(s.config.hits_per_participant, 1);
  const SessionDecision d = arrive(s, "done");
  qualify(s, d.held);
  EXPECT_EQ(s.policy->complete(d.held.row.id, d.held.row.token, kStart), Verdict::kIncomplete);
  finish(s, d.held);
  EXPECT_EQ(s.policy->complete(d.held.row.id, d.held.row.token, kStart), Verdict::kHitComplete)
      << "completing again is harmless";
  EXPECT_EQ(answer(s, d.held, false, 1, "c").verdict, Verdict::kChanged);
  EXPECT_EQ(arrive(s, "done").kind, Kind::kComplete);
  EXPECT_EQ(s.policy->status("done", "", kStart).kind, StatusDecision::Kind::kComplete);
  s.reopen();
  EXPECT_EQ(arrive(s, "done").kind, Kind::kComplete);
  const StudyProgress p = s.policy->progress();
  EXPECT_EQ(p.assignments.at("complete"), 1);
  EXPECT_EQ(p.workers_qualified, 1u);
}

TEST(AssignmentPolicy, AnAnswerIsCommittedBeforeItIsAcknowledged) {
  Study s;
  const SessionDecision d = arrive(s, "w");
  ASSERT_EQ(answer(s, d.held, true, 1, key(s.plan, 0)).verdict, Verdict::kStored);
  const StudyStore other(s.database());  // another connection sees only what is committed
  const std::vector<AnswerRow> rows = other.answers(d.held.row.id);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].qualification);
  EXPECT_EQ(rows[0].choice, key(s.plan, 0));
}

TEST(AssignmentPolicy, AdaptiveModeComposesHitsOfUnseenTripletsOnceThePlanIsTaken) {
  Study s(
      [](StudyConfig& c) {
        c.adaptive.enabled = true;
        c.adaptive.initial_votes = 1;
        c.max_unanswered_per_address = 0;
        c.hits_per_participant = 0;
      },
      3);
  const size_t hits = s.plan.hits.hits.size();
  for (size_t w = 0; w < hits; ++w) {
    const SessionDecision d = arrive(s, "w" + std::to_string(w));
    ASSERT_EQ(d.kind, Kind::kAssigned);
    EXPECT_EQ(d.held.hit.id, s.plan.hits.hits[w].id) << "plan HITs first, in plan order";
  }
  const SessionDecision d = arrive(s, "w0");  // resumes: w0 still holds a HIT
  qualify(s, d.held);
  finish(s, d.held);
  const SessionDecision composed = arrive(s, "w0");
  ASSERT_EQ(composed.kind, Kind::kAssigned);
  EXPECT_EQ(composed.held.hit.id, "a00001");
  std::set<int> before;
  for (const HitQuestion& q : d.held.hit.questions) before.insert(q.triplet);
  for (const HitQuestion& q : composed.held.hit.questions)
    EXPECT_FALSE(before.count(q.triplet)) << "triplet " << q.triplet << " again";
  EXPECT_EQ(s.policy->progress().hits_composed, 1u);
  s.reopen();
  EXPECT_EQ(arrive(s, "w0").held.hit.id, "a00001") << "composed HITs are stored";
}

}  // namespace
}  // namespace blendmetric::server
