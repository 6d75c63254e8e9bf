// The experiment server through real HTTP on loopback: durability across kill -9,
// idempotent resubmission, balanced assignment, reassignment after the timeout,
// resume after a reload or in a second browser (one HIT per participant, a stale tab
// told), the status before consent, the researcher token and participant list, and bad
// requests changing nothing.
#include "blendmetric/server/study_server.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/server/study_export.h"
#include "blendmetric/server/study_store.h"
#include "blendmetric/study/study_config.h"
#include "blendmetric/study/study_plan.h"
#include "support/cli_runner.h"
#include "support/study_fixture.h"

// After Eigen (see study_server.cpp).
#include <httplib.h>

namespace blendmetric::server {
namespace {

using nlohmann::json;
using testing::TempDir;

struct Reply {
  int status = 0;
  json body;
};

Reply call(httplib::Client& c, const std::string& path, const json& body) {
  auto r = c.Post(path.c_str(), body.dump(), "application/json");
  if (!r) return {};
  Reply out{r->status, json::parse(r->body, nullptr, false)};
  return out;
}

// A server on a free loopback port in this process, with a clock the test moves.
class LiveServer {
 public:
  explicit LiveServer(const std::filesystem::path& dir, std::atomic<double>* clock = nullptr,
                      double rate = 1e6,
                      const std::function<void(ServerOptions&)>& configure = nullptr) {
    ServerOptions o;
    o.port = 0;
    o.researcher_token = "secret-token";
    o.rate_limit_per_second = rate;
    if (clock) o.clock = [clock] { return clock->load(); };
    if (configure) configure(o);
    server_ = std::make_unique<StudyServer>(dir, o);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
  }
  ~LiveServer() {
    server_->stop();
    thread_.join();
  }
  httplib::Client client() const { return httplib::Client("127.0.0.1", port_); }
  int port() const { return port_; }

 private:
  std::unique_ptr<StudyServer> server_;
  int port_ = 0;
  std::thread thread_;
};

struct Session {
  std::string assignment, token;
  json hit, qualification;
};

Session start(httplib::Client& c, const std::string& worker, const std::string& token = "") {
  const Reply r = call(c, "/api/session", {{"worker", worker}, {"token", token}});
  EXPECT_EQ(r.status, 200) << r.body.dump();
  return {r.body.value("assignment", ""), r.body.value("token", ""), r.body["hit"],
          r.body["qualification"]};
}

json answer(const Session& s, const std::string& phase, int q, const std::string& choice) {
  return {{"assignment", s.assignment}, {"token", s.token}, {"phase", phase}, {"question", q},
          {"choice", choice},           {"rt_ms", 1000 + q}};
}

// Answers the qualification test correctly, from the study's answer key.
void qualify(httplib::Client& c, const Session& s, const StudyPlan& plan) {
  for (size_t i = 0; i < plan.qualification.size(); ++i) {
    const Reply r = call(c, "/api/answer",
                         answer(s, "qualification", static_cast<int>(i) + 1,
                                std::string(1, plan.qualification[i].answer)));
    ASSERT_EQ(r.status, 200) << r.body.dump();
  }
}

// Answers a whole HIT ('a' on odd questions, 'c' on even) and completes it.
void finish_hit(httplib::Client& c, const Session& s) {
  for (const auto& q : s.hit["questions"]) {
    const int n = q["question"];
    ASSERT_EQ(call(c, "/api/answer", answer(s, "hit", n, n % 2 ? "a" : "c")).status, 200);
  }
  ASSERT_EQ(call(c, "/api/complete", {{"assignment", s.assignment}, {"token", s.token}}).status,
            200);
}

// The server commits an assignment and dies before its reply reaches the page (or the
// reply is lost): the page has no token. An assignment nobody has answered yet goes back
// to the same participant, across a restart too, instead of 409 until it times out.
TEST(StudyServer, AnUnansweredAssignmentWhoseReplyWasLostIsResumed) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  std::string assignment;
  {
    LiveServer srv(tmp / "s");
    auto c = srv.client();
    const Reply lost = call(c, "/api/session", {{"worker", "crashed"}});
    ASSERT_EQ(lost.status, 200);
    assignment = lost.body.value("assignment", "");
  }  // the server stops; the page never saw the token
  LiveServer again(tmp / "s");
  auto c = again.client();
  const Reply resumed = call(c, "/api/session", {{"worker", "crashed"}});
  ASSERT_EQ(resumed.status, 200) << resumed.body.dump();
  EXPECT_EQ(resumed.body.value("assignment", ""), assignment);
  EXPECT_FALSE(resumed.body.value("token", "").empty());
}

Reply call_from(httplib::Client& c, const std::string& address, const std::string& path,
                const json& body) {
  auto r = c.Post(path.c_str(), {{"X-Forwarded-For", address}}, body.dump(), "application/json");
  if (!r) return {};
  return {r->status, json::parse(r->body, nullptr, false)};
}

void trust_proxy(ServerOptions& o) { o.trust_proxy = true; }

// One script claiming HITs under made-up worker ids gets only the address's share of
// empty claims (429 "busy" beyond it), so a real participant arriving next still gets a
// HIT; an answered HIT no longer counts as an empty claim. Behind a trusted proxy the
// address is the proxy's last X-Forwarded-For entry; without trust, the header is ignored.
TEST(StudyServer, OneAddressCannotClaimEveryHit) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  const int cap = StudyConfig{}.max_unanswered_per_address;
  ASSERT_LT(cap + 1, static_cast<int>(plan.hits.hits.size()) * 3) << "the study must have room";
  {
    LiveServer srv(tmp / "s", nullptr, 1e6, trust_proxy);
    auto c = srv.client();
    std::vector<Session> claims;
    int busy = 0;
    for (int i = 0; i < 600; ++i) {
      const Reply r = call_from(c, "10.1.1.1, 198.51.100.66", "/api/session",
                                {{"worker", "bot" + std::to_string(i)}});
      if (r.status == 200 && r.body.value("status", "") == "assigned") {
        claims.push_back({r.body["assignment"], r.body["token"], r.body["hit"], {}});
      } else {
        EXPECT_EQ(r.status, 429) << r.body.dump();
        EXPECT_EQ(r.body.value("status", ""), "busy");
        ++busy;
      }
    }
    EXPECT_EQ(static_cast<int>(claims.size()), cap);
    EXPECT_EQ(busy, 600 - cap);
    // The first entry of X-Forwarded-For is the client's own word: changing it changes nothing.
    EXPECT_EQ(call_from(c, "10.9.9.9, 198.51.100.66", "/api/session", {{"worker", "bot-x"}}).status,
              429);
    const Reply real = call_from(c, "203.0.113.7", "/api/session", {{"worker", "real"}});
    EXPECT_EQ(real.body.value("status", ""), "assigned") << real.body.dump();
    // One of the script's HITs answered: it is a participant's, and one more claim fits.
    ASSERT_EQ(
        call(c, "/api/answer",
             answer(claims[0], "qualification", 1, std::string(1, plan.qualification[0].answer)))
            .status,
        200);
    EXPECT_EQ(call_from(c, "198.51.100.66", "/api/session", {{"worker", "bot-y"}}).status, 200);
  }
  // Without --trust-proxy the header is the client's to forge: every request is loopback's.
  TempDir tmp2;
  testing::make_test_study(tmp2 / "s");
  LiveServer srv(tmp2 / "s");
  auto c = srv.client();
  int assigned = 0;
  for (int i = 0; i < 40; ++i) {
    assigned += call_from(c, "198.51.100." + std::to_string(i), "/api/session",
                          {{"worker", "spoof" + std::to_string(i)}})
                    .status == 200;
  }
  EXPECT_EQ(assigned, cap);
}

// Claims never answered are withdrawn after claim_timeout_minutes, from the database too:
// made-up worker ids leave nothing behind, their HITs go to real participants, and a late
// page is told to reload. A participant who has answered keeps the HIT (hit timeout).
TEST(StudyServer, ClaimsNeverAnsweredAreWithdrawnWithoutATrace) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  const double claim_minutes = StudyConfig{}.claim_timeout_minutes;
  std::atomic<double> clock{1000.0};
  std::string real_assignment;
  {
    LiveServer srv(tmp / "s", &clock, 1e6, trust_proxy);
    auto c = srv.client();
    const Reply real = call_from(c, "203.0.113.7", "/api/session", {{"worker", "real"}});
    ASSERT_EQ(real.status, 200);
    const Session r{real.body["assignment"], real.body["token"], real.body["hit"], {}};
    real_assignment = r.assignment;
    qualify(c, r, plan);
    std::vector<Session> ghosts;
    for (int k = 0; k < 400; ++k) {
      const Reply g = call_from(c, "198.51.100." + std::to_string(k % 50), "/api/session",
                                {{"worker", "ghost" + std::to_string(k)}});
      if (g.body.value("status", "") == "assigned")
        ghosts.push_back({g.body["assignment"], g.body["token"], g.body["hit"], {}});
    }
    ASSERT_FALSE(ghosts.empty());
    EXPECT_EQ(call_from(c, "203.0.113.8", "/api/session", {{"worker", "newcomer"}}).body["status"],
              "full")
        << "the ghosts hold every HIT for now";
    clock = 1000.0 + 60 * claim_minutes + 1;
    const Reply newcomer = call_from(c, "203.0.113.8", "/api/session", {{"worker", "newcomer"}});
    EXPECT_EQ(newcomer.body.value("status", ""), "assigned") << newcomer.body.dump();
    const Reply late =
        call(c, "/api/answer",
             answer(ghosts[0], "qualification", 1, std::string(1, plan.qualification[0].answer)));
    EXPECT_EQ(late.status, 410);
    EXPECT_NE(late.body.value("error", "").find("reload"), std::string::npos) << late.body.dump();
    // The participant who answered still has the same HIT.
    const Session again = start(c, "real", r.token);
    EXPECT_EQ(again.assignment, r.assignment);
  }
  const StudyStore store((tmp / "s" / "responses.sqlite").string());
  std::set<std::string> workers;
  for (const AssignmentRow& a : store.assignments()) workers.insert(a.worker);
  EXPECT_EQ(workers, (std::set<std::string>{"real", "newcomer"}));
}

// A burst from one address (participants behind one proxy, or an attacker) uses up the
// address's budget; the researcher's authenticated requests from that address still pass,
// and a wrong token is still limited.
TEST(StudyServer, TheResearcherIsNotLockedOutByTheParticipantsRateLimit) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  std::atomic<double> clock{1000.0};  // frozen: no tokens come back during the test
  LiveServer server(tmp / "s", &clock, 1.0);
  auto c = server.client();
  int limited = 0;
  for (int i = 0; i < 20; ++i)
    limited += call(c, "/api/session", {{"worker", "w" + std::to_string(i)}}).status == 429;
  EXPECT_GT(limited, 0);
  httplib::Headers good{{"Authorization", "Bearer secret-token"}};
  for (int i = 0; i < 5; ++i) {
    auto r = c.Get("/api/researcher/progress", good);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
  }
  httplib::Headers bad{{"Authorization", "Bearer wrong"}};
  auto r = c.Get("/api/researcher/progress", bad);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 429);
}

TEST(StudyServer, ResubmittingAnAnswerIsIdempotentAndChangingItIsRefused) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  {
    LiveServer srv(tmp / "s");
    auto c = srv.client();
    const Session s = start(c, "worker1");
    qualify(c, s, plan);
    EXPECT_EQ(call(c, "/api/answer", answer(s, "hit", 1, "a")).body["status"], "stored");
    EXPECT_EQ(call(c, "/api/answer", answer(s, "hit", 1, "a")).body["status"], "duplicate");
    EXPECT_EQ(call(c, "/api/answer", answer(s, "hit", 1, "c")).status, 409);
  }
  StudyStore store((tmp / "s" / "responses.sqlite").string());
  int hit_rows = 0;
  for (const AnswerRow& r : store.all_answers()) {
    if (!r.qualification) {
      ++hit_rows;
      EXPECT_EQ(r.choice, "a");
    }
  }
  EXPECT_EQ(hit_rows, 1);
  // And after a restart the stored answer still decides.
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  const Session again = start(c, "worker1", store.assignments()[0].token);
  EXPECT_EQ(again.assignment, store.assignments()[0].id);
  EXPECT_EQ(call(c, "/api/answer", answer(again, "hit", 1, "a")).body["status"], "duplicate");
  EXPECT_EQ(call(c, "/api/answer", answer(again, "hit", 1, "c")).status, 409);
}

// Participants may come back for more here (hits_per_participant 0), to check that
// nobody sees a triplet twice.
void unlimited_hits_per_participant(const std::filesystem::path& study) {
  StudyConfig config = read_study_config(study / "study.json");
  config.hits_per_participant = 0;
  write_study_config(study / "study.json", config);
}

TEST(StudyServer, AssignmentIsBalancedAndNoWorkerSeesATripletTwice) {
  TempDir tmp;
  testing::make_test_study(tmp / "s", 3);
  unlimited_hits_per_participant(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  std::map<std::string, int> per_hit;
  auto take = [&](const std::string& worker, bool first_time) {
    const Reply r = call(c, "/api/session", {{"worker", worker}});
    if (r.body.value("status", "") != "assigned") return false;
    Session s{r.body["assignment"], r.body["token"], r.body["hit"], r.body["qualification"]};
    if (first_time) qualify(c, s, plan);
    finish_hit(c, s);
    ++per_hit[s.hit["id"]];
    return true;
  };
  auto spread = [&] {
    int lo = 1 << 30, hi = 0;
    for (const Hit& h : plan.hits.hits)
      lo = std::min(lo, per_hit[h.id]), hi = std::max(hi, per_hit[h.id]);
    return hi - lo;
  };
  // Fresh participants (one HIT each, as on Prolific): balanced at every moment.
  const int total = static_cast<int>(plan.hits.hits.size()) * 3;
  for (int w = 0; w < total / 2; ++w) {
    ASSERT_TRUE(take("fresh" + std::to_string(w), true));
    EXPECT_LE(spread(), 1) << "after " << w + 1 << " HITs";
  }
  // Three participants coming back for more: only HITs without triplets they saw.
  for (int round = 0; round < 20; ++round) {
    for (int w = 0; w < 3; ++w) take("back" + std::to_string(w), round == 0);
  }
  for (int w = 0; w < total; ++w) {
    if (!take("late" + std::to_string(w), true)) break;
  }
  for (const Hit& h : plan.hits.hits) EXPECT_EQ(per_hit[h.id], 3) << h.id;
  EXPECT_EQ(call(c, "/api/session", {{"worker", "late"}}).body["status"], "full");
  // Exported responses pass the responses checks and every triplet has >= 3 votes,
  // none twice from one worker.
  StudyStore store((tmp / "s" / "responses.sqlite").string());
  const auto rows = export_responses(plan, store);
  check_responses(rows, "export");
  std::map<std::string, std::set<std::string>> voters;
  std::map<std::string, int> votes;
  for (const Response& r : rows) {
    if (r.qualification || r.control) continue;
    EXPECT_TRUE(voters[r.triplet].insert(r.worker).second)
        << r.worker << " saw " << r.triplet << " twice";
    ++votes[r.triplet];
  }
  EXPECT_EQ(votes.size(), plan.triplets.size());
  for (const auto& [t, n] : votes) EXPECT_GE(n, 3) << t;
}

TEST(StudyServer, AbandonedHitIsReassignedAfterTheTimeoutAndLateAnswersAreRefused) {
  TempDir tmp;
  testing::make_test_study(tmp / "s", 1);
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  std::atomic<double> clock{1000.0};
  LiveServer srv(tmp / "s", &clock);
  auto c = srv.client();
  // Participants who start answering (one practice answer each), then go away.
  const std::string key(1, plan.qualification[0].answer);
  std::vector<Session> sessions;
  for (size_t h = 0; h < plan.hits.hits.size(); ++h) {
    sessions.push_back(start(c, "w" + std::to_string(h)));
    ASSERT_EQ(call(c, "/api/answer", answer(sessions.back(), "qualification", 1, key)).status, 200);
  }
  EXPECT_EQ(call(c, "/api/session", {{"worker", "next"}}).body["status"], "full");
  clock = 1000.0 + 29 * 60;  // still within the 30-minute timeout
  EXPECT_EQ(call(c, "/api/session", {{"worker", "next"}}).body["status"], "full");
  clock = 1000.0 + 31 * 60;
  const Session taken = start(c, "next");
  EXPECT_EQ(taken.hit["id"], sessions[0].hit["id"]);  // the first abandoned one, in plan order
  EXPECT_EQ(call(c, "/api/answer", answer(sessions[0], "qualification", 2, "a")).status, 410);
}

// A reload (with the token) and a second browser (the worker id alone, as Prolific hands
// it over) resume the same HIT; another worker's token opens nothing.
TEST(StudyServer, AReloadOrASecondBrowserResumesTheSameHit) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  const Session s = start(c, "reloader");
  qualify(c, s, plan);
  ASSERT_EQ(call(c, "/api/answer", answer(s, "hit", 1, "c")).status, 200);
  ASSERT_EQ(call(c, "/api/answer", answer(s, "hit", 2, "a")).status, 200);
  const Reply resumed = call(c, "/api/session", {{"worker", "reloader"}, {"token", s.token}});
  ASSERT_EQ(resumed.status, 200);
  EXPECT_EQ(resumed.body["assignment"], s.assignment);
  EXPECT_EQ(resumed.body["answered"]["hit"], json::array({1, 2}));
  EXPECT_TRUE(resumed.body["qualification"].empty())
      << "a qualified worker does not repeat the test";
  const Reply elsewhere = call(c, "/api/session", {{"worker", "reloader"}});
  ASSERT_EQ(elsewhere.status, 200) << "without the token";
  EXPECT_EQ(elsewhere.body["assignment"], s.assignment);
  EXPECT_EQ(elsewhere.body["answered"]["hit"], json::array({1, 2}));
  // Another worker's token does not open this assignment.
  const Session other = start(c, "other");
  json forged = answer(s, "hit", 3, "a");
  forged["token"] = other.token;
  EXPECT_EQ(call(c, "/api/answer", forged).status, 403);
}

TEST(StudyServer, ResearcherEndpointsNeedTheTokenAndBadRequestsChangeNothing) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  EXPECT_EQ(c.Get("/api/researcher/progress")->status, 401);
  EXPECT_EQ(c.Get("/api/researcher/progress", {{"Authorization", "Bearer wrong"}})->status, 401);
  EXPECT_EQ(
      c.Get("/api/researcher/responses.csv", {{"Authorization", "Bearer secret-token-"}})->status,
      401);
  const Session s = start(c, "w");
  qualify(c, s, plan);
  const long before = StudyStore((tmp / "s" / "responses.sqlite").string()).answer_count();
  const std::vector<std::string> bad = {
      "{",
      "[]",
      R"({"assignment":"nope","token":"x","phase":"hit","question":1,"choice":"a","rt_ms":1})",
      answer(s, "hit", 99, "a").dump(),
      answer(s, "hit", 1, "b").dump(),
      answer(s, "qualification", 9, "a").dump(),
      std::string(20000, 'x')};
  for (const std::string& body : bad) {
    auto r = c.Post("/api/answer", body, "application/json");
    ASSERT_TRUE(r);
    EXPECT_GE(r->status, 400) << body.substr(0, 80);
    EXPECT_LT(r->status, 500) << body.substr(0, 80);
  }
  EXPECT_EQ(StudyStore((tmp / "s" / "responses.sqlite").string()).answer_count(), before);
  for (const char* path : {"/web/..%2Fplan.json", "/stimuli/..%2F..%2Fetc%2Fpasswd",
                           "/web/study-data.js", "/web/.hidden", "/stimuli/%2e%2e"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << path;
  }
  EXPECT_EQ(c.Get("/web/index.html")->status, 200);
  auto p = c.Get("/api/researcher/progress", {{"Authorization", "Bearer secret-token"}});
  ASSERT_EQ(p->status, 200);
  const json progress = json::parse(p->body);
  EXPECT_EQ(progress["answers"], before);
  EXPECT_EQ(progress["workers"], 1);
  auto csv = c.Get("/api/researcher/responses.csv", {{"Authorization", "Bearer secret-token"}});
  ASSERT_EQ(csv->status, 200);
  EXPECT_EQ(csv->body.rfind(kResponsesHeader, 0), 0u);
}

TEST(StudyServer, CategorisationAnswersNameASeedAndExportAsClusters) {
  TempDir tmp;
  testing::make_test_study(tmp / "s", 2, StudyType::kCategorisation);
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  ASSERT_EQ(plan.seed_names, (std::vector<std::string>{"happy", "angry", "surprised", "sad"}));
  ASSERT_EQ(plan.faces.size(), 8u);
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  for (int w = 0; w < 2; ++w) {
    const Session s = start(c, "cat" + std::to_string(w));
    EXPECT_TRUE(s.qualification.empty());
    ASSERT_EQ(s.hit["questions"].size(), 8u);
    EXPECT_EQ(call(c, "/api/answer", answer(s, "hit", 1, "a")).status, 400) << "'a' is no seed";
    for (const auto& q : s.hit["questions"]) {
      ASSERT_EQ(q["choices"].size(), 4u);
      const int n = q["question"];
      ASSERT_EQ(call(c, "/api/answer", answer(s, "hit", n, n <= 3 ? "angry" : "sad")).status, 200);
    }
    ASSERT_EQ(call(c, "/api/complete", {{"assignment", s.assignment}, {"token", s.token}}).status,
              200);
  }
  StudyStore store((tmp / "s" / "responses.sqlite").string());
  const auto rows = export_categorisation(plan, store);
  EXPECT_EQ(rows.size(), 16u);
  const std::string clusters = clusters_csv(plan, rows);
  EXPECT_EQ(clusters.rfind("id,cluster,votes\n", 0), 0u);
  // Both workers saw the same HIT (the only one) in the same order: faces 1-3 angry.
  int angry = 0, sad = 0;
  for (size_t p = clusters.find('\n'); p != std::string::npos && p + 1 < clusters.size();
       p = clusters.find('\n', p + 1)) {
    angry += clusters.compare(clusters.find(',', p) + 1, 6, "angry,") == 0;
    sad += clusters.compare(clusters.find(',', p) + 1, 4, "sad,") == 0;
  }
  EXPECT_EQ(angry, 3);
  EXPECT_EQ(sad, 5);
}

TEST(StudyServer, AdaptiveModeComposesHitsFromUnseenTripletsAfterTheBalancedVotes) {
  TempDir tmp;
  testing::make_test_study(tmp / "s", 3);
  auto config = json::parse(testing::read_text(tmp / "s" / "study.json"));
  config["adaptive"] = {
      {"enabled", true}, {"initial_votes", 1}, {"max_votes", 3}, {"refit_every", 20}};
  config["hits_per_participant"] = 0;  // base0 comes back for an adaptive HIT
  testing::write_text(tmp / "s" / "study.json", config.dump());
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  std::string adaptive_id;
  {
    LiveServer srv(tmp / "s");
    auto c = srv.client();
    // The balanced phase: every plan HIT once.
    for (size_t h = 0; h < plan.hits.hits.size(); ++h) {
      const Session s = start(c, "base" + std::to_string(h));
      EXPECT_EQ(s.hit["id"].get<std::string>()[0], 'h');
      qualify(c, s, plan);
      finish_hit(c, s);
    }
    // Then HITs composed from the metric's least sure triplets, none the worker saw.
    const Session first = start(c, "base0");  // base0 did h0001 already
    adaptive_id = first.hit["id"];
    EXPECT_EQ(adaptive_id[0], 'a') << first.hit.dump();
    ASSERT_EQ(first.hit["questions"].size(), 12u);
    std::set<std::string> seen;
    for (const HitQuestion& q : plan.hits.hits[0].questions)
      seen.insert(plan.triplet_ids[static_cast<size_t>(q.triplet)]);
    int controls = 0;
    for (const auto& q : first.hit["questions"]) {
      EXPECT_FALSE(seen.count(q["triplet"])) << q["triplet"];
      controls += q["control"].get<bool>();
    }
    EXPECT_EQ(controls, 2);
    finish_hit(c, first);
  }
  // The composed HIT is part of the study after a restart, and its answers export.
  LiveServer srv(tmp / "s");
  StudyStore store((tmp / "s" / "responses.sqlite").string());
  const auto rows = export_responses(plan, store);
  check_responses(rows, "export");
  int adaptive_rows = 0;
  for (const Response& r : rows) adaptive_rows += r.hit == adaptive_id;
  EXPECT_EQ(adaptive_rows, 12);
}

// The real `blendmetric serve` process, killed with SIGKILL right after its replies:
// every acknowledged answer is in the database afterwards and the database is sound.
TEST(StudyServer, AcknowledgedAnswersSurviveKillNine) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  const int port = 20000 + static_cast<int>(::getpid() % 20000);
  auto launch = [&] {
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string p = std::to_string(port), dir = (tmp / "s").string();
      execl(BLENDMETRIC_CLI, BLENDMETRIC_CLI, "serve", dir.c_str(), "--port", p.c_str(),
            "--rate-limit", "100000", static_cast<char*>(nullptr));
      _exit(127);
    }
    httplib::Client c("127.0.0.1", port);
    for (int i = 0; i < 100 && !c.Get("/api/study"); ++i) usleep(50000);
    return pid;
  };
  long acknowledged = 0;
  std::vector<std::pair<std::string, int>> acked;  // (assignment, question)
  for (int round = 0; round < 3; ++round) {
    const pid_t pid = launch();
    httplib::Client c("127.0.0.1", port);
    const Session s = start(c, "k" + std::to_string(round));
    ASSERT_FALSE(s.assignment.empty());
    qualify(c, s, plan);
    acknowledged += static_cast<long>(plan.qualification.size());
    for (int q = 1; q <= 7; ++q) {
      if (call(c, "/api/answer", answer(s, "hit", q, "a")).status == 200) {
        ++acknowledged;
        acked.emplace_back(s.assignment, q);
      }
    }
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
  }
  StudyStore store((tmp / "s" / "responses.sqlite").string());
  EXPECT_TRUE(store.integrity_ok());
  EXPECT_EQ(store.answer_count(), acknowledged);
  for (const auto& [a, q] : acked) {
    bool found = false;
    for (const AnswerRow& r : store.answers(a))
      found = found || (!r.qualification && r.question == q);
    EXPECT_TRUE(found) << a << " question " << q;
  }
}

Reply status_of(httplib::Client& c, const json& body) { return call(c, "/api/status", body); }

json paged(json body, const std::string& page) {
  body["page"] = page;
  return body;
}

// Before consent the page asks what the participant would meet; nothing is claimed. A
// full study says so then (not after consent and instructions), a participant holding a
// HIT resumes it, one who finished sees the completion and its code again, one screened
// out the screened-out code, both with the redirect to Prolific.
TEST(StudyServer, StatusBeforeConsentClaimsNothingAndNamesWhatComes) {
  TempDir tmp;
  testing::make_test_study(tmp / "s", 1);
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  const StudyConfig config = read_study_config(tmp / "s" / "study.json");
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  EXPECT_EQ(status_of(c, {{"worker", "first"}}).body["status"], "open");
  EXPECT_TRUE(StudyStore((tmp / "s" / "responses.sqlite").string()).assignments().empty())
      << "asking claims nothing";
  const Session done = start(c, "first");
  EXPECT_EQ(status_of(c, {{"worker", "first"}}).body["status"], "active");
  qualify(c, done, plan);
  finish_hit(c, done);
  const Reply again = status_of(c, {{"worker", "first"}});
  EXPECT_EQ(again.body["status"], "complete");
  EXPECT_EQ(again.body["code"], config.completion.code);
  EXPECT_NE(again.body.value("redirect_url", "").find(config.completion.code), std::string::npos);
  // Screened out: a wrong practice answer.
  const Session wrong = start(c, "wrong");
  const std::string bad(1, plan.qualification[0].answer == 'a' ? 'c' : 'a');
  for (size_t q = 1; q <= plan.qualification.size(); ++q)
    call(c, "/api/answer", answer(wrong, "qualification", static_cast<int>(q), bad));
  const Reply screened = status_of(c, {{"worker", "wrong"}});
  EXPECT_EQ(screened.body["status"], "screened_out");
  EXPECT_EQ(screened.body["screened_out_code"], config.completion.screened_out_code);
  EXPECT_NE(screened.body.value("redirect_url", "").find(config.completion.screened_out_code),
            std::string::npos);
  // Fill the study; a newcomer is told before consent.
  for (int w = 0; status_of(c, {{"worker", "newcomer"}}).body["status"] == "open"; ++w) {
    ASSERT_LT(w, 100);
    const Session s = start(c, "filler" + std::to_string(w));
    qualify(c, s, plan);
  }
  EXPECT_EQ(status_of(c, {{"worker", "newcomer"}}).body["status"], "full");
  EXPECT_EQ(call(c, "/api/session", {{"worker", "newcomer"}}).body["status"], "full");
  EXPECT_EQ(status_of(c, {{"bogus", 1}}).status, 400);
}

// On Prolific a participant is paid once: reopening the link after finishing shows the
// completion (and its code) again instead of starting a new, unpaid HIT. A study may
// allow more (hits_per_participant).
TEST(StudyServer, AParticipantWhoFinishedIsShownTheCompletionNotANewHit) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  {
    LiveServer srv(tmp / "s");
    auto c = srv.client();
    const Session s = start(c, "once");
    qualify(c, s, plan);
    finish_hit(c, s);
    const Reply back = call(c, "/api/session", {{"worker", "once"}});
    EXPECT_EQ(back.status, 200);
    EXPECT_EQ(back.body["status"], "complete");
    EXPECT_FALSE(back.body.contains("assignment"));
  }
  {
    LiveServer srv(tmp / "s");  // remembered across a restart
    auto c = srv.client();
    EXPECT_EQ(call(c, "/api/session", {{"worker", "once"}}).body["status"], "complete");
  }
  EXPECT_EQ(StudyStore((tmp / "s" / "responses.sqlite").string()).assignments().size(), 1u);
  StudyConfig config = read_study_config(tmp / "s" / "study.json");
  config.hits_per_participant = 2;
  write_study_config(tmp / "s" / "study.json", config);
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  EXPECT_EQ(call(c, "/api/session", {{"worker", "once"}}).body["status"], "assigned");
}

// Two tabs (or browsers) of one participant: the page that asked last holds the HIT; the
// other is refused with "moved" before its answer is stored, so it can tell the
// participant, and the holder is told which questions are answered. The HIT ends with
// every question answered once and nothing acknowledged lost.
TEST(StudyServer, TheLastPageToAskHoldsTheHitAndAStaleTabIsTold) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  const Reply r1 = call(c, "/api/session", {{"worker", "twotabs"}, {"page", "tab1"}});
  ASSERT_EQ(r1.status, 200);
  const Session s{r1.body["assignment"], r1.body["token"], r1.body["hit"],
                  r1.body["qualification"]};
  for (size_t i = 0; i < plan.qualification.size(); ++i) {
    ASSERT_EQ(call(c, "/api/answer",
                   paged(answer(s, "qualification", static_cast<int>(i) + 1,
                                std::string(1, plan.qualification[i].answer)),
                         "tab1"))
                  .status,
              200);
  }
  ASSERT_EQ(call(c, "/api/answer", paged(answer(s, "hit", 1, "a"), "tab1")).body["status"],
            "stored");
  // A second browser (no token) takes over.
  const Reply r2 = call(c, "/api/session", {{"worker", "twotabs"}, {"page", "tab2"}});
  ASSERT_EQ(r2.status, 200);
  EXPECT_EQ(r2.body["assignment"], s.assignment);
  EXPECT_EQ(r2.body["answered"]["hit"], json::array({1}));
  const Reply stale = call(c, "/api/answer", paged(answer(s, "hit", 2, "c"), "tab1"));
  EXPECT_EQ(stale.status, 409);
  EXPECT_EQ(stale.body["status"], "moved");
  EXPECT_EQ(call(c, "/api/answer", paged(answer(s, "hit", 1, "a"), "tab1")).body["status"],
            "duplicate")
      << "a stale tab resending what was stored is still acknowledged";
  for (const auto& q : s.hit["questions"]) {
    const int n = q["question"];
    if (n == 1) continue;
    ASSERT_EQ(call(c, "/api/answer", paged(answer(s, "hit", n, n % 2 ? "a" : "c"), "tab2")).status,
              200);
  }
  ASSERT_EQ(call(c, "/api/complete", {{"assignment", s.assignment}, {"token", s.token}}).status,
            200);
  StudyStore store((tmp / "s" / "responses.sqlite").string());
  ASSERT_EQ(store.assignments().size(), 1u);
  std::map<int, std::string> hit;
  for (const AnswerRow& a : store.answers(s.assignment)) {
    if (a.qualification) continue;
    EXPECT_TRUE(hit.emplace(a.question, a.choice).second) << "question " << a.question << " twice";
  }
  EXPECT_EQ(hit.size(), s.hit["questions"].size());
  EXPECT_EQ(hit[2], "c") << "question 2 is the holder's answer, not the stale tab's";
}

// Past hit_timeout_minutes without an answer, the HIT is closed for its page even when no
// other participant has arrived since (the sweep runs on arrivals): 410 "timed_out", and
// the page asking before consent is told so, with whether a new HIT could start.
TEST(StudyServer, AnAnswerAfterTheTimeoutIsRefusedAndThePageIsToldWhy) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  const StudyConfig config = read_study_config(tmp / "s" / "study.json");
  std::atomic<double> clock{1000.0};
  LiveServer srv(tmp / "s", &clock);
  auto c = srv.client();
  const Reply r = call(c, "/api/session", {{"worker", "breaker"}});
  EXPECT_EQ(r.body["hit_timeout_seconds"], 60 * config.hit_timeout_minutes);
  EXPECT_EQ(r.body["claim_timeout_seconds"], 60 * config.claim_timeout_minutes);
  const Session s{r.body["assignment"], r.body["token"], r.body["hit"], r.body["qualification"]};
  qualify(c, s, plan);
  clock = 1000.0 + 60 * config.hit_timeout_minutes - 1;
  ASSERT_EQ(call(c, "/api/answer", answer(s, "hit", 1, "a")).status, 200) << "just in time";
  clock = clock + 60 * config.hit_timeout_minutes + 1;
  const Reply late = call(c, "/api/answer", answer(s, "hit", 2, "a"));
  EXPECT_EQ(late.status, 410);
  EXPECT_EQ(late.body["status"], "timed_out");
  const Reply st = status_of(c, {{"worker", "breaker"}, {"assignment", s.assignment}});
  EXPECT_EQ(st.body["status"], "timed_out");
  EXPECT_EQ(st.body["can_restart"], true);
  EXPECT_EQ(
      call(c, "/api/complete", {{"assignment", s.assignment}, {"token", s.token}}).body["status"],
      "timed_out");
}

// The researcher's list of participants: the ids Prolific's submissions are checked
// against (PROLIFIC_PID, SESSION_ID), each assignment's status and the code it was shown.
TEST(StudyServer, TheParticipantListNamesSessionIdsStatusesAndCodes) {
  TempDir tmp;
  testing::make_test_study(tmp / "s");
  const StudyPlan plan = read_study_plan(tmp / "s" / "plan.json");
  const StudyConfig config = read_study_config(tmp / "s" / "study.json");
  LiveServer srv(tmp / "s");
  auto c = srv.client();
  const Reply r =
      call(c, "/api/session", {{"worker", "p1"}, {"study_id", "st1"}, {"session_id", "se1"}});
  const Session s{r.body["assignment"], r.body["token"], r.body["hit"], r.body["qualification"]};
  qualify(c, s, plan);
  finish_hit(c, s);
  start(c, "p2");
  EXPECT_EQ(c.Get("/api/researcher/participants")->status, 401);
  auto got = c.Get("/api/researcher/participants", {{"Authorization", "Bearer secret-token"}});
  ASSERT_TRUE(got);
  const json list = json::parse(got->body)["participants"];
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0]["worker"], "p1");
  EXPECT_EQ(list[0]["session_id"], "se1");
  EXPECT_EQ(list[0]["study_id"], "st1");
  EXPECT_EQ(list[0]["status"], "complete");
  EXPECT_EQ(list[0]["code"], config.completion.code);
  EXPECT_EQ(list[0]["answers"], s.hit["questions"].size());
  EXPECT_EQ(list[1]["worker"], "p2");
  EXPECT_EQ(list[1]["status"], "active");
  EXPECT_EQ(list[1]["code"], "");
}

}  // namespace
}  // namespace blendmetric::server
