#include "study_server.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <deque>

#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/features/feature_table.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/study/adaptive_selection.h"
#include "blendmetric/study/hit_balancer.h"
#include "blendmetric/study/study_config.h"
#include "blendmetric/study/study_plan.h"
#include "rate_limiter.h"
#include "request_parser.h"
#include "secret.h"
#include "study_export.h"
#include "study_store.h"

// After Eigen: <resolv.h>, pulled in by httplib, defines a macro `_res` that Eigen uses
// as a parameter name.
#include "guarded_http_server.h"

namespace blendmetric::server {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, status, json{{"error", message}});
}

const char* content_type(const std::string& name) {
  auto ends = [&](const char* ext) {
    const std::string e(ext);
    return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".png")) return "image/png";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".json")) return "application/json";
  return "application/octet-stream";
}

double system_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string format_minutes(double minutes) {
  std::ostringstream o;
  o << minutes << (minutes == 1 ? " minute" : " minutes");
  return o.str();
}

ConnectionLimits connection_limits(const ServerOptions& o) {
  ConnectionLimits c;
  c.request_seconds = o.request_seconds;
  c.connections_per_address = o.trust_proxy ? 0 : o.connections_per_address;
  return c;
}

// Ids of claims withdrawn unanswered, remembered (boundedly) so that a late page is told
// what happened instead of "unknown assignment".
class RecentIds {
 public:
  explicit RecentIds(size_t capacity) : capacity_(capacity) {}
  void add(const std::string& id) {
    if (!set_.insert(id).second) return;
    order_.push_back(id);
    if (order_.size() > capacity_) {
      set_.erase(order_.front());
      order_.pop_front();
    }
  }
  bool contains(const std::string& id) const { return set_.count(id) > 0; }

 private:
  size_t capacity_;
  std::deque<std::string> order_;
  std::unordered_set<std::string> set_;
};

}  // namespace

struct StudyServer::Impl {
  struct Live {
    AssignmentRow row;
    std::map<int, std::string> hit_answers, qual_answers;  // question -> choice
    std::string address;  // the client's, for the per-address limit; empty after a restart
    int answers_in_flight = 0;  // being committed with the state unlocked
    // (qualification, question) of those answers: a page that takes the HIT over meanwhile
    // is told they are answered, so it does not ask them again.
    std::set<std::pair<bool, int>> in_flight;
    // The page load (tab) that holds the HIT: the last one that asked for it. Answers from
    // any other page are refused (409 "moved") so that a stale tab is told instead of
    // answering questions that the holder's page asks too. Not stored: after a restart the
    // first page that answers holds it.
    std::string holder;
    bool unanswered() const { return hit_answers.empty() && qual_answers.empty(); }
  };

  fs::path dir;
  ServerOptions opt;
  StudyConfig config;
  StudyPlan plan;
  StudyStore store;
  GuardedHttpServer http;
  RateLimiter address_limit, worker_limit;

  std::mutex mutex;  // guards everything below
  std::vector<Hit> hits;
  HitBalancer balancer;
  std::unordered_map<std::string, Live> live;
  std::unordered_map<std::string, std::string> active_of;  // worker -> active assignment
  std::set<std::string> qualified, screened;
  std::unordered_map<std::string, int> unanswered_of;  // address -> claims with no answer
  std::unordered_map<std::string, int> completed_of;   // worker -> HITs completed
  RecentIds withdrawn{100000};
  // Adaptive mode.
  Eigen::MatrixXd features;  // normalised, empty when the study has none
  std::vector<int> votes_a, votes_c, assigned_votes;
  std::vector<double> uncertainty;
  long answers_since_fit = 0;
  long judgments = 0;
  // httplib's stop() does nothing until listen has begun, so a stop() racing run() would
  // be lost and run() would block in accept() for ever. run() marks itself listening
  // unless a stop came first; stop() waits for a listening run() to be running.
  std::mutex run_mutex;
  bool listening = false, stopped = false;

  Impl(const fs::path& d, const ServerOptions& o)
      : dir(d),
        opt(o),
        config(read_study_config(d / "study.json")),
        plan(read_study_plan(d / "plan.json")),
        store((d / "responses.sqlite").string()),
        http(connection_limits(o)),
        address_limit(rate(), 5 * rate()),
        worker_limit(rate(), 5 * rate()),
        hits(all_hits(plan, store)),
        balancer(hits, plan.items()) {
    if (!opt.clock) opt.clock = system_seconds;
    if (opt.researcher_token.empty()) opt.researcher_token = random_hex(16);
    const size_t n = static_cast<size_t>(plan.items());
    votes_a.assign(n, 0);
    votes_c.assign(n, 0);
    assigned_votes.assign(n, 0);
    uncertainty.assign(n, 1.0);
    if (config.adaptive.enabled && plan.type == StudyType::kTriplet &&
        fs::exists(d / "features.csv")) {
      const FeatureTable t = read_feature_table(d / "features.csv");
      Eigen::MatrixXd raw(static_cast<Eigen::Index>(plan.expression_ids.size()), t.values.cols());
      for (size_t i = 0; i < plan.expression_ids.size(); ++i) {
        const int row = t.index_of(plan.expression_ids[i]);
        if (row < 0)
          throw InputError((d / "features.csv").string(), 0,
                           "no row for '" + plan.expression_ids[i] + "'");
        raw.row(static_cast<Eigen::Index>(i)) = t.values.row(row);
      }
      features = normalized_features(raw);
    }
    restore();
  }

  double rate() const {
    return opt.rate_limit_per_second > 0 ? opt.rate_limit_per_second : config.rate_limit_per_second;
  }
  double now() const { return opt.clock(); }

  void count_assignment(const Hit& hit, int delta) {
    for (const HitQuestion& q : hit.questions) {
      if (!q.control) assigned_votes[static_cast<size_t>(q.triplet)] += delta;
    }
  }

  void restore() {
    for (const AssignmentRow& a : store.assignments()) {
      Live l;
      l.row = a;
      balancer.assigned(a.hit, a.worker);
      count_assignment(hits.at(static_cast<size_t>(a.hit)), 1);
      if (a.status == AssignmentStatus::kComplete) {
        balancer.completed(a.hit);
        ++completed_of[a.worker];
      }
      if (a.status == AssignmentStatus::kAbandoned || a.status == AssignmentStatus::kScreenedOut) {
        balancer.released(a.hit);
        count_assignment(hits.at(static_cast<size_t>(a.hit)), -1);
      }
      if (a.status == AssignmentStatus::kActive) active_of[a.worker] = a.id;
      if (a.status == AssignmentStatus::kScreenedOut) screened.insert(a.worker);
      for (const AnswerRow& r : store.answers(a.id)) {
        (r.qualification ? l.qual_answers : l.hit_answers)[r.question] = r.choice;
        if (!r.qualification) note_vote(a, r.question, r.choice);
      }
      live[a.id] = std::move(l);
      judge_qualification(live[a.id]);
    }
  }

  // Canonical vote counts for the adaptive fit.
  void note_vote(const AssignmentRow& a, int question, const std::string& choice) {
    if (plan.type != StudyType::kTriplet) return;
    const HitQuestion& q =
        hits.at(static_cast<size_t>(a.hit)).questions.at(static_cast<size_t>(question - 1));
    if (q.control) return;
    const bool canonical_a = (choice == "a") != q.swapped;
    ++(canonical_a ? votes_a : votes_c)[static_cast<size_t>(q.triplet)];
    ++judgments;
    ++answers_since_fit;
  }

  // nullopt: not all items answered yet.
  std::optional<bool> qualification_result(const Live& l) const {
    if (l.qual_answers.size() < plan.qualification.size()) return std::nullopt;
    for (size_t i = 0; i < plan.qualification.size(); ++i) {
      auto it = l.qual_answers.find(static_cast<int>(i) + 1);
      if (it == l.qual_answers.end() || it->second != std::string(1, plan.qualification[i].answer))
        return false;
    }
    return true;
  }

  void judge_qualification(const Live& l) {
    if (plan.type != StudyType::kTriplet || plan.qualification.empty() || l.qual_answers.empty())
      return;
    if (const auto r = qualification_result(l); r && *r) qualified.insert(l.row.worker);
  }

  // The claim stops counting against its address (answered, released or withdrawn).
  void settle_claim(Live& l) {
    if (l.address.empty()) return;
    auto it = unanswered_of.find(l.address);
    if (it != unanswered_of.end() && --it->second <= 0) unanswered_of.erase(it);
    l.address.clear();
  }

  void release(Live& l, AssignmentStatus status) {
    store.set_status(l.row.id, status, now());
    l.row.status = status;
    balancer.released(l.row.hit);
    count_assignment(hits.at(static_cast<size_t>(l.row.hit)), -1);
    active_of.erase(l.row.worker);
    settle_claim(l);
  }

  // Applies the timeouts to one assignment: a claim never answered within
  // claim_timeout_minutes is withdrawn, deleted from the database too, so sessions that
  // never answer (made-up worker ids) leave nothing (the entry is erased: false); a HIT
  // whose last answer is older than hit_timeout_minutes is released (abandoned).
  bool expire(std::unordered_map<std::string, Live>::iterator it) {
    Live& l = it->second;
    if (l.row.status != AssignmentStatus::kActive || l.answers_in_flight > 0) return true;
    if (l.unanswered() && l.row.last_seen < now() - 60.0 * config.claim_timeout_minutes &&
        store.delete_unanswered(l.row.id)) {
      balancer.withdrawn(l.row.hit, l.row.worker);
      count_assignment(hits.at(static_cast<size_t>(l.row.hit)), -1);
      active_of.erase(l.row.worker);
      settle_claim(l);
      withdrawn.add(l.row.id);
      live.erase(it);
      return false;
    }
    if (l.row.last_seen < now() - 60.0 * config.hit_timeout_minutes)
      release(l, AssignmentStatus::kAbandoned);
    return true;
  }

  void expire_abandoned() {
    for (auto it = live.begin(); it != live.end();) expire(it++);
  }

  // The client's address: the peer's, or behind a trusted reverse proxy the last
  // X-Forwarded-For entry (the one the proxy itself added; earlier ones are the client's
  // word).
  std::string client_address(const httplib::Request& req) const {
    if (opt.trust_proxy && req.has_header("X-Forwarded-For")) {
      std::string v = req.get_header_value("X-Forwarded-For");
      if (const auto comma = v.rfind(','); comma != std::string::npos) v = v.substr(comma + 1);
      const auto b = v.find_first_not_of(" \t");
      const auto e = v.find_last_not_of(" \t");
      if (b != std::string::npos) return v.substr(b, e - b + 1);
    }
    return req.remote_addr;
  }

  bool needs_qualification(const std::string& worker) const {
    return plan.type == StudyType::kTriplet && !plan.qualification.empty() &&
           !qualified.count(worker);
  }

  // Composes an adaptive HIT for `worker`; -1 when none can be made.
  int compose_adaptive(const std::string& worker) {
    const long budget =
        static_cast<long>(plan.hits.votes_per_triplet) * static_cast<long>(plan.triplets.size());
    long planned = 0;
    for (int v : assigned_votes) planned += v;
    if (planned >= budget) return -1;
    if (answers_since_fit >= config.adaptive.refit_every && features.rows() > 0) {
      MetricLearningOptions lo;
      uncertainty = current_uncertainty(features, plan.triplets, votes_a, votes_c, lo);
      answers_since_fit = 0;
    }
    const int per_hit = plan.design.questions_per_hit - plan.design.controls_per_hit;
    std::vector<char> seen(static_cast<size_t>(plan.items()), 0);
    if (const auto* s = balancer.seen(worker)) seen = *s;
    const std::vector<int> picked =
        pick_triplets(uncertainty, assigned_votes, seen, config.adaptive.initial_votes,
                      {per_hit, config.adaptive.max_votes});
    if (static_cast<int>(picked.size()) < per_hit) return -1;
    char id[32];
    const int index = static_cast<int>(hits.size());
    std::snprintf(id, sizeof id, "a%05d", index - static_cast<int>(plan.hits.hits.size()) + 1);
    Hit hit =
        compose_hit(picked, plan.design, plan.design.seed + static_cast<std::uint64_t>(index));
    hit.id = id;
    store.insert_hit(index, hit.id, hit_questions_json(hit));
    hits.push_back(hit);
    balancer.add_hit(hit);
    return index;
  }

  json session_reply(const Live& l) const {
    json answered_hit = json::array(), answered_qual = json::array();
    std::set<int> hit_done, qual_done;
    for (const auto& [q, c] : l.hit_answers) hit_done.insert(q);
    for (const auto& [q, c] : l.qual_answers) qual_done.insert(q);
    for (const auto& [qual, q] : l.in_flight) (qual ? qual_done : hit_done).insert(q);
    for (int q : hit_done) answered_hit.push_back(q);
    for (int q : qual_done) answered_qual.push_back(q);
    // The timeouts travel with the HIT so that the page can warn before its place is given
    // to someone else (the claim's while nothing is answered yet).
    json reply{{"status", "assigned"},
               {"assignment", l.row.id},
               {"token", l.row.token},
               {"worker", l.row.worker},
               {"hit", json::parse(hit_json(plan, hits.at(static_cast<size_t>(l.row.hit))))},
               {"answered", {{"hit", answered_hit}, {"qualification", answered_qual}}},
               {"hit_timeout_seconds", 60.0 * config.hit_timeout_minutes},
               {"claim_timeout_seconds", 60.0 * config.claim_timeout_minutes}};
    reply["qualification"] = needs_qualification(l.row.worker)
                                 ? json::parse(qualification_json(plan, false))
                                 : json::array();
    return reply;
  }

  std::string redirect_url(const std::string& code) const {
    std::string url = config.completion.redirect_url;
    const auto p = url.find("{code}");
    if (p != std::string::npos) url.replace(p, 6, code);
    return url;
  }

  json completion_reply() const {
    return {{"status", "complete"},
            {"code", config.completion.code},
            {"redirect_url", redirect_url(config.completion.code)},
            {"message", config.completion.message}};
  }

  // The screened-out code goes back to Prolific like the completion code (its own
  // completion code there, with its own payment).
  json screened_reply() const {
    return {{"error", "this participant did not pass the qualification test"},
            {"status", "screened_out"},
            {"screened_out_code", config.completion.screened_out_code},
            {"redirect_url", redirect_url(config.completion.screened_out_code)}};
  }

  static json full_reply() {
    return {{"status", "full"},
            {"message", "this study is full: every place is taken; please return it on Prolific"}};
  }

  bool finished_all(const std::string& worker) const {
    if (config.hits_per_participant <= 0) return false;
    const auto it = completed_of.find(worker);
    return it != completed_of.end() && it->second >= config.hits_per_participant;
  }

  // Whether a HIT could be given to `worker` now, without claiming it (adaptive mode: while
  // the vote budget lasts; the HIT is composed only when claimed).
  bool has_room(const std::string& worker) const {
    const int target =
        config.adaptive.enabled ? config.adaptive.initial_votes : plan.hits.votes_per_triplet;
    if (balancer.choose(worker, target)) return true;
    if (!config.adaptive.enabled || plan.type != StudyType::kTriplet) return false;
    long planned = 0;
    for (int v : assigned_votes) planned += v;
    return planned < static_cast<long>(plan.hits.votes_per_triplet) *
                         static_cast<long>(plan.triplets.size());
  }

  // POST /api/status: what this participant would meet, before consent, claiming nothing:
  // "active" (a HIT to resume), "complete" (with the code), "screened_out" (with its code),
  // "timed_out" (the assignment the page held was given to someone else), "full" or "open".
  void on_status(const SessionRequest& s, httplib::Response& res) {
    if (screened.count(s.worker)) {
      json r = screened_reply();
      r.erase("error");
      return send_json(res, 200, r);
    }
    // The assignment the page held first: a page whose HIT was given away is told so even
    // when the participant holds another one by now (started again in another tab).
    if (!s.assignment.empty()) {
      const auto it = live.find(s.assignment);
      const bool abandoned = it != live.end() && it->second.row.worker == s.worker &&
                             it->second.row.status == AssignmentStatus::kAbandoned;
      if (abandoned || withdrawn.contains(s.assignment)) {
        return send_json(res, 200,
                         {{"status", "timed_out"},
                          {"minutes", abandoned ? config.hit_timeout_minutes
                                                : config.claim_timeout_minutes},
                          {"answered", abandoned},
                          {"can_restart", active_of.count(s.worker) || has_room(s.worker)}});
      }
    }
    if (active_of.count(s.worker)) return send_json(res, 200, {{"status", "active"}});
    if (finished_all(s.worker)) return send_json(res, 200, completion_reply());
    send_json(res, 200, {{"status", has_room(s.worker) ? "open" : "full"}});
  }

  // A participant's arrival (/api/status, /api/session): the request parsed, the worker's
  // rate limit, then `f` under the state lock with the timeouts applied.
  template <class F>
  void arrival(const httplib::Request& req, httplib::Response& res, F&& f) {
    const SessionRequest s = parse_session_request(req.body);
    if (!worker_limit.allow("w:" + s.worker, now()))
      return send_error(res, 429, "too many requests; slow down");
    std::lock_guard lock(mutex);
    expire_abandoned();
    f(s);
  }

  void on_session(const httplib::Request& req, const SessionRequest& s, httplib::Response& res) {
    if (screened.count(s.worker)) return send_json(res, 403, screened_reply());
    if (auto it = active_of.find(s.worker); it != active_of.end()) {
      Live& l = live.at(it->second);
      // One HIT per participant in any number of tabs and browsers: the page that asks
      // last, with or without the token, resumes it and holds it (the others are told
      // when they answer). The worker id is the participant's credential here: it is all
      // that a second browser (or a page whose reply was lost) has, and a page that knows
      // it could claim a HIT in that name anyway; the token authenticates the answers.
      if (!s.page.empty()) l.holder = s.page;
      l.row.last_seen = now();
      store.touch(l.row.id, l.row.last_seen);
      return send_json(res, 200, session_reply(l));
    }
    if (finished_all(s.worker)) return send_json(res, 200, completion_reply());
    const std::string address = client_address(req);
    if (config.max_unanswered_per_address > 0) {
      auto it = unanswered_of.find(address);
      if (it != unanswered_of.end() && it->second >= config.max_unanswered_per_address) {
        return send_json(
            res, 429,
            {{"error", "too many HITs were started from this network and not answered yet; "
                       "try again in a few minutes"},
             {"status", "busy"}});
      }
    }
    const int target =
        config.adaptive.enabled ? config.adaptive.initial_votes : plan.hits.votes_per_triplet;
    std::optional<int> hit = balancer.choose(s.worker, target);
    if (!hit && config.adaptive.enabled && plan.type == StudyType::kTriplet) {
      const int composed = compose_adaptive(s.worker);
      if (composed >= 0) hit = composed;
    }
    if (!hit) return send_json(res, 200, full_reply());
    AssignmentRow a;
    a.id = random_hex(8);
    a.token = random_hex(16);
    a.worker = s.worker;
    a.hit = *hit;
    a.study_id = s.study_id;
    a.session_id = s.session_id;
    a.created = a.last_seen = now();
    store.insert_assignment(a);
    balancer.assigned(a.hit, a.worker);
    count_assignment(hits.at(static_cast<size_t>(a.hit)), 1);
    active_of[a.worker] = a.id;
    Live& l = live[a.id];
    l.row = a;
    l.address = address;
    l.holder = s.page;
    ++unanswered_of[address];
    send_json(res, 200, session_reply(l));
  }

  // The assignment a request names, checked against its token; null after replying.
  Live* authorised(const std::string& id, const std::string& token, httplib::Response& res) {
    auto it = live.find(id);
    if (it == live.end() && withdrawn.contains(id)) {
      send_json(res, 410,
                {{"error", "this HIT was given back after " +
                               format_minutes(config.claim_timeout_minutes) +
                               " without an answer; reload the page to start again"},
                 {"status", "timed_out"}});
      return nullptr;
    }
    if (it == live.end() || !same_secret(token, it->second.row.token)) {
      send_error(res, 403, "unknown assignment or wrong token");
      return nullptr;
    }
    return &it->second;
  }

  void on_answer(const httplib::Request& req, httplib::Response& res) {
    const AnswerRequest a = parse_answer_request(req.body);
    std::unique_lock lock(mutex);
    // The timeouts hold for this HIT whether or not another participant has arrived since
    // (the sweep runs when one does): an answer after them is refused, always.
    if (auto it = live.find(a.assignment);
        it != live.end() && same_secret(a.token, it->second.row.token)) {
      expire(it);
    }
    Live* l = authorised(a.assignment, a.token, res);
    if (!l) return;
    if (!worker_limit.allow("w:" + l->row.worker, now()))
      return send_error(res, 429, "too many requests; slow down");
    const Hit& hit = hits.at(static_cast<size_t>(l->row.hit));
    if (a.qualification) {
      if (plan.type != StudyType::kTriplet ||
          a.question > static_cast<int>(plan.qualification.size())) {
        return send_error(res, 400, "no such qualification question");
      }
      if (a.choice != "a" && a.choice != "c")
        return send_error(res, 400, "choice must be \"a\" or \"c\"");
    } else {
      if (a.question > static_cast<int>(hit.questions.size()))
        return send_error(res, 400, "no such question in this HIT");
      if (plan.type == StudyType::kTriplet) {
        if (a.choice != "a" && a.choice != "c")
          return send_error(res, 400, "choice must be \"a\" or \"c\"");
      } else if (std::find(plan.seed_names.begin(), plan.seed_names.end(), a.choice) ==
                 plan.seed_names.end()) {
        return send_error(res, 400, "choice must name one of the seed faces");
      }
      if (needs_qualification(l->row.worker))
        return send_error(res, 409, "the qualification test comes first");
    }
    auto& answers = a.qualification ? l->qual_answers : l->hit_answers;
    const auto stored = answers.find(a.question);
    // Idempotent resubmission, decided from the stored answer (also after a restart).
    if (stored != answers.end() && stored->second == a.choice)
      return send_json(res, 200, {{"status", "duplicate"}});
    if (!a.page.empty()) {
      if (l->holder.empty()) l->holder = a.page;
      if (l->holder != a.page) {
        return send_json(res, 409,
                         {{"error", "this HIT continues in another tab or window"},
                          {"status", "moved"}});
      }
    }
    if (stored != answers.end()) {
      return send_error(res, 409,
                        "this question was already answered differently; answers are final");
    }
    if (l->row.status != AssignmentStatus::kActive) return send_closed(*l, res);
    AnswerRow row{l->row.id, a.qualification, a.question, a.choice, a.rt_ms, now()};
    // Commit (and fsync) without holding the state lock, so other requests go on
    // meanwhile; the store decides a race between two copies of one answer.
    ++l->answers_in_flight;  // keeps the claim (and `l`) from being withdrawn meanwhile
    const bool first_copy = l->in_flight.insert({a.qualification, a.question}).second;
    const auto landed = [&] {
      --l->answers_in_flight;
      if (first_copy) l->in_flight.erase({a.qualification, a.question});
    };
    lock.unlock();
    AnswerOutcome outcome;
    try {
      outcome = store.record_answer(row);  // committed and synced here
    } catch (...) {
      lock.lock();
      landed();
      throw;
    }
    lock.lock();
    landed();
    if (outcome == AnswerOutcome::kConflict) {
      return send_error(res, 409,
                        "this question was already answered differently; answers are final");
    }
    l->row.last_seen = std::max(l->row.last_seen, row.received);
    if (outcome == AnswerOutcome::kDuplicate) return send_json(res, 200, {{"status", "duplicate"}});
    answers[a.question] = a.choice;
    settle_claim(*l);  // answered: no longer an empty claim
    json reply{{"status", "stored"}};
    if (a.qualification) {
      if (const auto passed = qualification_result(*l)) {
        reply["qualified"] = *passed;
        if (*passed) {
          qualified.insert(l->row.worker);
        } else if (config.qualification_gate) {
          release(*l, AssignmentStatus::kScreenedOut);
          screened.insert(l->row.worker);
          reply["screened_out_code"] = config.completion.screened_out_code;
          reply["redirect_url"] = redirect_url(config.completion.screened_out_code);
        }
      }
    } else {
      note_vote(l->row, a.question, a.choice);
    }
    send_json(res, 200, reply);
  }

  // The reply to a request for a HIT that is no longer open.
  void send_closed(const Live& l, httplib::Response& res) const {
    if (l.row.status == AssignmentStatus::kScreenedOut) return send_json(res, 403, screened_reply());
    if (l.row.status == AssignmentStatus::kComplete)
      return send_error(res, 410, "this HIT is already complete");
    send_json(res, 410,
              {{"error", "this HIT timed out after " + format_minutes(config.hit_timeout_minutes) +
                             " without an answer and was given to someone else"},
               {"status", "timed_out"}});
  }

  void on_complete(const httplib::Request& req, httplib::Response& res) {
    const CompleteRequest c = parse_complete_request(req.body);
    std::lock_guard lock(mutex);
    Live* l = authorised(c.assignment, c.token, res);
    if (!l) return;
    if (l->row.status == AssignmentStatus::kComplete) return send_json(res, 200, completion_reply());
    if (l->row.status != AssignmentStatus::kActive) return send_closed(*l, res);
    const Hit& hit = hits.at(static_cast<size_t>(l->row.hit));
    if (l->hit_answers.size() != hit.questions.size()) {
      return send_error(res, 409, "not every question of the HIT is answered yet");
    }
    store.set_status(l->row.id, AssignmentStatus::kComplete, now());
    l->row.status = AssignmentStatus::kComplete;
    l->row.completed = now();
    balancer.completed(l->row.hit);
    active_of.erase(l->row.worker);
    ++completed_of[l->row.worker];
    send_json(res, 200, completion_reply());
  }

  bool researcher(const httplib::Request& req, httplib::Response& res) const {
    const std::string auth = req.get_header_value("Authorization");
    const std::string expected = "Bearer " + opt.researcher_token;
    if (!same_secret(auth, expected)) {
      send_error(res, 401, "the researcher token is missing or wrong");
      return false;
    }
    return true;
  }

  json progress() {
    std::lock_guard lock(mutex);
    std::map<std::string, int> by_status;
    std::set<std::string> workers;
    std::vector<double> minutes;
    std::vector<int> votes(static_cast<size_t>(plan.items()), 0);
    for (const auto& [id, l] : live) {
      ++by_status[to_string(l.row.status)];
      workers.insert(l.row.worker);
      if (l.row.status == AssignmentStatus::kComplete) {
        minutes.push_back((l.row.completed - l.row.created) / 60.0);
        for (const HitQuestion& q : hits.at(static_cast<size_t>(l.row.hit)).questions) {
          if (!q.control) ++votes[static_cast<size_t>(q.triplet)];
        }
      }
    }
    std::sort(minutes.begin(), minutes.end());
    std::map<int, int> histogram;
    long total = 0;
    for (int v : votes) ++histogram[v], total += v;
    json hist = json::object();
    for (const auto& [v, n] : histogram) hist[std::to_string(v)] = n;
    json p{{"type", to_string(plan.type)},
           {"hits_planned", plan.hits.hits.size()},
           {"hits_composed", hits.size() - plan.hits.hits.size()},
           {"workers_per_hit", plan.hits.votes_per_triplet},
           {"adaptive", config.adaptive.enabled},
           {"assignments", by_status},
           {"workers", workers.size()},
           {"workers_screened_out", screened.size()},
           {"workers_qualified", qualified.size()},
           {"answers", store.answer_count()},
           {"items", votes.size()},
           {"votes_per_item",
            {{"min", votes.empty() ? 0 : *std::min_element(votes.begin(), votes.end())},
             {"mean", votes.empty() ? 0.0 : static_cast<double>(total) / votes.size()},
             {"max", votes.empty() ? 0 : *std::max_element(votes.begin(), votes.end())},
             {"histogram", hist}}},
           {"minutes_to_complete_median",
            minutes.empty() ? json(nullptr) : json(minutes[minutes.size() / 2])}};
    return p;
  }

  // Every assignment, oldest first, with the ids a researcher checks Prolific's
  // submissions against (PROLIFIC_PID, SESSION_ID) and the code the participant was shown.
  json participants() {
    std::lock_guard lock(mutex);
    std::vector<const Live*> all;
    for (const auto& [id, l] : live) all.push_back(&l);
    std::sort(all.begin(), all.end(), [](const Live* x, const Live* y) {
      return std::tie(x->row.created, x->row.id) < std::tie(y->row.created, y->row.id);
    });
    json list = json::array();
    for (const Live* l : all) {
      const AssignmentRow& r = l->row;
      std::string code;
      if (r.status == AssignmentStatus::kComplete) code = config.completion.code;
      if (r.status == AssignmentStatus::kScreenedOut) code = config.completion.screened_out_code;
      list.push_back({{"worker", r.worker},
                      {"study_id", r.study_id},
                      {"session_id", r.session_id},
                      {"status", to_string(r.status)},
                      {"hit", hits.at(static_cast<size_t>(r.hit)).id},
                      {"answers", l->hit_answers.size()},
                      {"practice_answers", l->qual_answers.size()},
                      {"started", r.created},
                      {"last_seen", r.last_seen},
                      {"completed", r.status == AssignmentStatus::kComplete ? json(r.completed)
                                                                             : json(nullptr)},
                      {"code", code}});
    }
    return json{{"participants", list}};
  }

  json quality(const std::vector<Response>& rows) const {
    if (plan.type != StudyType::kTriplet) return nullptr;
    ExpressionSet e;
    e.ids = plan.expression_ids;
    e.weights = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(e.ids.size()), 0);
    try {
      const AggregationResult r =
          aggregate_responses(rows, e, plan.triplets, plan.triplet_ids, plan.qualification);
      return json::parse(quality_report_json(r.report));
    } catch (const std::exception& ex) {
      return json{{"note", std::string("quality rules not applicable yet: ") + ex.what()}};
    }
  }

  void serve_file(const fs::path& folder, const std::string& name, httplib::Response& res) {
    if (!is_safe_id(name)) return send_error(res, 404, "not found");
    const fs::path p = folder / name;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) return send_error(res, 404, "not found");
    std::ifstream in(p, std::ios::binary);
    std::ostringstream buf;
    buf << in.rdbuf();
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'; "
                   "script-src 'self'; "
                   "frame-ancestors 'none'");
    res.set_content(buf.str(), content_type(name));
  }

  template <class F>
  void guarded(const httplib::Request& req, httplib::Response& res, F&& f) {
    // The researcher, once authenticated, is not one of the participants an address limit
    // is for (a burst of them, or a reverse proxy, would lock the researcher out); a wrong
    // token still counts against the address.
    const bool authenticated =
        same_secret(req.get_header_value("Authorization"), "Bearer " + opt.researcher_token);
    if (!authenticated && !address_limit.allow("a:" + client_address(req), now()))
      return send_error(res, 429, "too many requests; slow down");
    try {
      f();
    } catch (const RequestError& e) {
      send_error(res, e.status(), e.what());
    }
  }

  void routes() {
    http.set_payload_max_length(kMaxBodyBytes);
    // Read and write timeouts, keep-alive and slow clients: guarded_http_server.h.
    const int threads = std::max(2, opt.threads);
    http.new_task_queue = [threads] {
      return new httplib::ThreadPool(static_cast<size_t>(threads));
    };
    http.set_exception_handler([](const httplib::Request&, httplib::Response& res,
                                  std::exception_ptr) { send_error(res, 500, "internal error"); });
    http.Get("/", [](const httplib::Request& req, httplib::Response& res) {
      std::string q;
      for (const auto& [k, v] : req.params) {
        if (!is_safe_id(k) || !is_safe_id(v)) continue;  // only plain ids travel on
        q += (q.empty() ? "?" : "&") + k + "=" + v;
      }
      res.set_redirect("/web/index.html" + q);
    });
    http.Get(R"(/web/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res, [&] {
        // The offline page's data holds the qualification answers: never served.
        if (req.matches[1] == "study-data.js") return send_error(res, 404, "not found");
        serve_file(dir / "web", req.matches[1], res);
      });
    });
    http.Get(R"(/stimuli/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res, [&] { serve_file(dir / "stimuli", req.matches[1], res); });
    });
    http.Get("/researcher", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res, [&] { serve_file(dir / "web", "researcher.html", res); });
    });
    http.Get("/api/study", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res, [&] {
        send_json(res, 200,
                  {{"type", to_string(config.type)},
                   {"title", config.title},
                   {"consent", config.consent},
                   {"instructions", config.instructions},
                   {"payment_note", config.payment_note},
                   // The practice intro says whether a wrong practice answer ends the study.
                   {"practice_decides", config.qualification_gate &&
                                            plan.type == StudyType::kTriplet &&
                                            !plan.qualification.empty()}});
      });
    });
    http.Post("/api/status", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res, [&] {
        arrival(req, res, [&](const SessionRequest& s) { on_status(s, res); });
      });
    });
    http.Post("/api/session", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res, [&] {
        arrival(req, res, [&](const SessionRequest& s) { on_session(req, s, res); });
      });
    });
    http.Post("/api/answer", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res, [&] { on_answer(req, res); });
    });
    http.Post("/api/complete", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res, [&] { on_complete(req, res); });
    });
    http.Get("/api/researcher/progress",
             [this](const httplib::Request& req, httplib::Response& res) {
               guarded(req, res, [&] {
                 if (!researcher(req, res)) return;
                 json p = progress();
                 p["quality"] = quality(export_responses(plan, store));
                 send_json(res, 200, p);
               });
             });
    http.Get("/api/researcher/participants",
             [this](const httplib::Request& req, httplib::Response& res) {
               guarded(req, res, [&] {
                 if (researcher(req, res)) send_json(res, 200, participants());
               });
             });
    http.Get("/api/researcher/responses.csv", [this](const httplib::Request& req,
                                                     httplib::Response& res) {
      guarded(req, res, [&] {
        if (!researcher(req, res)) return;
        res.set_header("Cache-Control", "no-store");
        res.set_header("Content-Disposition", "attachment; filename=\"responses.csv\"");
        if (plan.type == StudyType::kTriplet) {
          res.set_content(responses_csv(export_responses(plan, store)), "text/csv; charset=utf-8");
        } else {
          res.set_content(categorisation_csv(export_categorisation(plan, store)),
                          "text/csv; charset=utf-8");
        }
      });
    });
  }
};

StudyServer::StudyServer(const fs::path& study_dir, const ServerOptions& options)
    : impl_(std::make_unique<Impl>(study_dir, options)) {
  impl_->routes();
}

StudyServer::~StudyServer() = default;

int StudyServer::bind() {
  const int port = impl_->http.bind(impl_->opt.host, impl_->opt.port);
  if (port < 0) {
    throw InputError("serve: cannot listen on " + impl_->opt.host + ":" +
                     std::to_string(impl_->opt.port));
  }
  return port;
}

void StudyServer::run() {
  {
    std::lock_guard<std::mutex> lock(impl_->run_mutex);
    if (impl_->stopped) return;
    impl_->listening = true;
  }
  impl_->http.listen_after_bind();
  std::lock_guard<std::mutex> lock(impl_->run_mutex);
  impl_->listening = false;
}

void StudyServer::stop() {
  {
    std::lock_guard<std::mutex> lock(impl_->run_mutex);
    impl_->stopped = true;
  }
  while (true) {
    {
      std::lock_guard<std::mutex> lock(impl_->run_mutex);
      if (!impl_->listening) return;  // never started, or already returned
    }
    if (impl_->http.is_running()) {
      impl_->http.stop();
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

const std::string& StudyServer::researcher_token() const { return impl_->opt.researcher_token; }

}  // namespace blendmetric::server
