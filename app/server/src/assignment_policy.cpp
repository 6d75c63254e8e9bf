#include "blendmetric/server/assignment_policy.h"

#include <algorithm>
#include <deque>
#include <mutex>
#include <set>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "blendmetric/server/adaptive_composer.h"
#include "blendmetric/server/qualification_gate.h"
#include "blendmetric/server/secret.h"
#include "blendmetric/server/study_export.h"
#include "blendmetric/study/hit_balancer.h"

namespace blendmetric::server {
namespace {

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

// One assignment in memory.
struct Live {
  AssignmentRow row;
  std::map<int, std::string> hit_answers, qual_answers;  // question -> choice
  std::string address;        // the client's, for the per-address limit; empty after a restart
  int answers_in_flight = 0;  // being committed with the state unlocked
  // (qualification, question) of those answers: a page that takes the HIT over meanwhile
  // is told they are answered, so it does not ask them again.
  std::set<std::pair<bool, int>> in_flight;
  // The page load (tab) that holds the HIT: the last one that asked for it. Answers from
  // any other page are refused (moved) so that a stale tab is told instead of answering
  // questions that the holder's page asks too. Not stored: after a restart the first page
  // that answers holds it.
  std::string holder;
  bool unanswered() const { return hit_answers.empty() && qual_answers.empty(); }
};

}  // namespace

struct AssignmentPolicy::State {
  const StudyConfig& config;
  const StudyPlan& plan;
  StudyStore& store;

  mutable std::mutex mutex;  // guards everything below
  std::vector<Hit> hits;
  HitBalancer balancer;
  QualificationGate gate;
  AdaptiveComposer composer;
  std::unordered_map<std::string, Live> live;
  std::unordered_map<std::string, std::string> active_of;  // worker -> active assignment
  std::unordered_map<std::string, int> unanswered_of;      // address -> claims with no answer
  std::unordered_map<std::string, int> completed_of;       // worker -> HITs completed
  RecentIds withdrawn{100000};

  State(const StudyConfig& c, const StudyPlan& p, StudyStore& s, Eigen::MatrixXd features)
      : config(c),
        plan(p),
        store(s),
        hits(all_hits(p, s)),
        balancer(hits, p.items()),
        gate(p),
        composer(c, p, std::move(features)) {
    restore();
  }

  const Hit& hit_of(const Live& l) const { return hits.at(static_cast<size_t>(l.row.hit)); }

  void restore() {
    for (const AssignmentRow& a : store.assignments()) {
      Live l;
      l.row = a;
      const Hit& hit = hits.at(static_cast<size_t>(a.hit));
      balancer.assigned(a.hit, a.worker);
      composer.count_assignment(hit, 1);
      if (a.status == AssignmentStatus::kComplete) {
        balancer.completed(a.hit);
        ++completed_of[a.worker];
      }
      if (a.status == AssignmentStatus::kAbandoned || a.status == AssignmentStatus::kScreenedOut) {
        balancer.released(a.hit);
        composer.count_assignment(hit, -1);
      }
      if (a.status == AssignmentStatus::kActive) active_of[a.worker] = a.id;
      if (a.status == AssignmentStatus::kScreenedOut) gate.screen_out(a.worker);
      for (const AnswerRow& r : store.answers(a.id)) {
        (r.qualification ? l.qual_answers : l.hit_answers)[r.question] = r.choice;
        if (!r.qualification) composer.note_vote(hit, r.question, r.choice);
      }
      if (gate.applies()) {
        if (const auto passed = gate.result(l.qual_answers)) {
          if (*passed) {
            gate.pass(a.worker);
          } else if (!config.qualification_gate) {
            gate.let_through(a.worker);
          }
        }
      }
      live[a.id] = std::move(l);
    }
  }

  // The claim stops counting against its address (answered, released or withdrawn).
  void settle_claim(Live& l) {
    if (l.address.empty()) return;
    auto it = unanswered_of.find(l.address);
    if (it != unanswered_of.end() && --it->second <= 0) unanswered_of.erase(it);
    l.address.clear();
  }

  void release(Live& l, AssignmentStatus status, double now) {
    store.set_status(l.row.id, status, now);
    l.row.status = status;
    balancer.released(l.row.hit);
    composer.count_assignment(hit_of(l), -1);
    active_of.erase(l.row.worker);
    settle_claim(l);
  }

  // Applies the timeouts to one assignment: a claim never answered within
  // claim_timeout_minutes is withdrawn, deleted from the store too, so sessions that
  // never answer (made-up worker ids) leave nothing (the entry is erased); a HIT whose
  // last answer is older than hit_timeout_minutes is released (abandoned).
  void expire(std::unordered_map<std::string, Live>::iterator it, double now) {
    Live& l = it->second;
    if (l.row.status != AssignmentStatus::kActive || l.answers_in_flight > 0) return;
    if (l.unanswered() && l.row.last_seen < now - 60.0 * config.claim_timeout_minutes &&
        store.delete_unanswered(l.row.id)) {
      balancer.withdrawn(l.row.hit, l.row.worker);
      composer.count_assignment(hit_of(l), -1);
      active_of.erase(l.row.worker);
      settle_claim(l);
      withdrawn.add(l.row.id);
      live.erase(it);
      return;
    }
    if (l.row.last_seen < now - 60.0 * config.hit_timeout_minutes)
      release(l, AssignmentStatus::kAbandoned, now);
  }

  void expire_all(double now) {
    for (auto it = live.begin(); it != live.end();) expire(it++, now);
  }

  bool finished_all(const std::string& worker) const {
    if (config.hits_per_participant <= 0) return false;
    const auto it = completed_of.find(worker);
    return it != completed_of.end() && it->second >= config.hits_per_participant;
  }

  int target_workers() const {
    return config.adaptive.enabled ? config.adaptive.initial_votes : plan.hits.votes_per_triplet;
  }

  // Whether a HIT could be given to `worker` now, without claiming it (adaptive mode: while
  // the vote budget lasts; the HIT is composed only when claimed).
  bool has_room(const std::string& worker) const {
    if (balancer.choose(worker, target_workers())) return true;
    return composer.enabled() && composer.budget_left();
  }

  // A HIT for `worker`: the plan's by balance, else a composed one; nullopt when none.
  std::optional<int> choose(const std::string& worker) {
    if (const std::optional<int> hit = balancer.choose(worker, target_workers())) return hit;
    if (!composer.enabled()) return std::nullopt;
    const int index = static_cast<int>(hits.size());
    const int composed = index - static_cast<int>(plan.hits.hits.size());
    std::optional<Hit> hit = composer.compose(balancer.seen(worker), index, composed);
    if (!hit) return std::nullopt;
    store.insert_hit(index, hit->id, hit_questions_json(*hit));
    hits.push_back(*hit);
    balancer.add_hit(*hit);
    return index;
  }

  HeldHit held(const Live& l) const {
    HeldHit h;
    h.row = l.row;
    h.hit = hit_of(l);
    std::set<int> hit_done, qual_done;
    for (const auto& [q, c] : l.hit_answers) hit_done.insert(q);
    for (const auto& [q, c] : l.qual_answers) qual_done.insert(q);
    for (const auto& [qual, q] : l.in_flight) (qual ? qual_done : hit_done).insert(q);
    h.answered_hit.assign(hit_done.begin(), hit_done.end());
    h.answered_qualification.assign(qual_done.begin(), qual_done.end());
    h.needs_qualification = gate.required(l.row.worker);
    return h;
  }

  // The assignment a request names, checked against its token: nullopt and `*out` set,
  // or why not.
  std::optional<Verdict> authorise(const std::string& id, const std::string& token, Live** out) {
    auto it = live.find(id);
    if (it == live.end() && withdrawn.contains(id)) return Verdict::kWithdrawn;
    if (it == live.end() || !same_secret(token, it->second.row.token)) return Verdict::kUnknown;
    *out = &it->second;
    return std::nullopt;
  }

  // Why a HIT that is no longer active takes nothing more.
  static Verdict closed(const Live& l) {
    if (l.row.status == AssignmentStatus::kScreenedOut) return Verdict::kScreenedOut;
    if (l.row.status == AssignmentStatus::kComplete) return Verdict::kHitComplete;
    return Verdict::kTimedOut;
  }

  // The checks of an answer against the plan and the HIT: nullopt when it may be taken,
  // or why not.
  std::optional<Verdict> check(const AnswerRequest& a, const Live& l) const {
    if (a.qualification) {
      if (plan.type != StudyType::kTriplet ||
          a.question > static_cast<int>(plan.qualification.size()))
        return Verdict::kNoSuchQualificationQuestion;
      if (a.choice != "a" && a.choice != "c") return Verdict::kChoiceNotAOrC;
      return std::nullopt;
    }
    if (a.question > static_cast<int>(hit_of(l).questions.size())) return Verdict::kNoSuchQuestion;
    if (plan.type == StudyType::kTriplet) {
      if (a.choice != "a" && a.choice != "c") return Verdict::kChoiceNotAOrC;
    } else if (std::find(plan.seed_names.begin(), plan.seed_names.end(), a.choice) ==
               plan.seed_names.end()) {
      return Verdict::kChoiceNotASeed;
    }
    if (gate.required(l.row.worker)) return Verdict::kQualificationFirst;
    return std::nullopt;
  }
};

AssignmentPolicy::AssignmentPolicy(const StudyConfig& config, const StudyPlan& plan,
                                   StudyStore& store, Eigen::MatrixXd features)
    : state_(std::make_unique<State>(config, plan, store, std::move(features))) {}

AssignmentPolicy::~AssignmentPolicy() = default;

StatusDecision AssignmentPolicy::status(const std::string& worker, const std::string& assignment,
                                        double now) {
  State& s = *state_;
  std::lock_guard lock(s.mutex);
  s.expire_all(now);
  using Kind = StatusDecision::Kind;
  if (s.gate.screened_out(worker)) return {Kind::kScreenedOut};
  // The assignment the page held first: a page whose HIT was given away is told so even
  // when the participant holds another one by now (started again in another tab).
  if (!assignment.empty()) {
    const auto it = s.live.find(assignment);
    const bool abandoned = it != s.live.end() && it->second.row.worker == worker &&
                           it->second.row.status == AssignmentStatus::kAbandoned;
    if (abandoned || s.withdrawn.contains(assignment))
      return {Kind::kTimedOut, abandoned, s.active_of.count(worker) > 0 || s.has_room(worker)};
  }
  if (s.active_of.count(worker)) return {Kind::kActive};
  if (s.finished_all(worker)) return {Kind::kComplete};
  return {s.has_room(worker) ? Kind::kOpen : Kind::kFull};
}

SessionDecision AssignmentPolicy::session(const SessionRequest& r, const std::string& address,
                                          double now) {
  State& s = *state_;
  std::lock_guard lock(s.mutex);
  s.expire_all(now);
  using Kind = SessionDecision::Kind;
  if (s.gate.screened_out(r.worker)) return {Kind::kScreenedOut};
  if (auto it = s.active_of.find(r.worker); it != s.active_of.end()) {
    Live& l = s.live.at(it->second);
    // One HIT per participant in any number of tabs and browsers: the page that asks
    // last, with or without the token, resumes it and holds it (the others are told when
    // they answer). The worker id is the participant's credential here: it is all that a
    // second browser (or a page whose reply was lost) has, and a page that knows it could
    // claim a HIT in that name anyway; the token authenticates the answers.
    if (!r.page.empty()) l.holder = r.page;
    l.row.last_seen = now;
    s.store.touch(l.row.id, l.row.last_seen);
    return {Kind::kResumed, s.held(l)};
  }
  if (s.finished_all(r.worker)) return {Kind::kComplete};
  if (s.config.max_unanswered_per_address > 0) {
    auto it = s.unanswered_of.find(address);
    if (it != s.unanswered_of.end() && it->second >= s.config.max_unanswered_per_address)
      return {Kind::kBusy};
  }
  const std::optional<int> hit = s.choose(r.worker);
  if (!hit) return {Kind::kFull};
  AssignmentRow a;
  a.id = random_hex(8);
  a.token = random_hex(16);
  a.worker = r.worker;
  a.hit = *hit;
  a.study_id = r.study_id;
  a.session_id = r.session_id;
  a.created = a.last_seen = now;
  s.store.insert_assignment(a);
  s.balancer.assigned(a.hit, a.worker);
  s.composer.count_assignment(s.hits.at(static_cast<size_t>(a.hit)), 1);
  s.active_of[a.worker] = a.id;
  Live& l = s.live[a.id];
  l.row = a;
  l.address = address;
  l.holder = r.page;
  ++s.unanswered_of[address];
  return {Kind::kAssigned, s.held(l)};
}

AnswerDecision AssignmentPolicy::answer(const AnswerRequest& a, double now,
                                        const std::function<bool(const std::string&)>& admit) {
  State& s = *state_;
  std::unique_lock lock(s.mutex);
  // The timeouts hold for this HIT whether or not another participant has arrived since
  // (the sweep runs when one does): an answer after them is refused, always.
  if (auto it = s.live.find(a.assignment);
      it != s.live.end() && same_secret(a.token, it->second.row.token)) {
    s.expire(it, now);
  }
  Live* l = nullptr;
  if (const auto refused = s.authorise(a.assignment, a.token, &l)) return {*refused};
  if (admit && !admit(l->row.worker)) return {Verdict::kRateLimited};
  if (const auto refused = s.check(a, *l)) return {*refused};
  auto& answers = a.qualification ? l->qual_answers : l->hit_answers;
  const auto stored = answers.find(a.question);
  // Idempotent resubmission, decided from the stored answer (also after a restart).
  if (stored != answers.end() && stored->second == a.choice) return {Verdict::kDuplicate};
  if (!a.page.empty()) {
    if (l->holder.empty()) l->holder = a.page;
    if (l->holder != a.page) return {Verdict::kMoved};
  }
  if (stored != answers.end()) return {Verdict::kChanged};
  if (l->row.status != AssignmentStatus::kActive) return {State::closed(*l)};
  const AnswerRow row{l->row.id, a.qualification, a.question, a.choice, a.rt_ms, now};
  // Commit (and fsync) without holding the state lock, so other requests go on meanwhile;
  // the store decides a race between two copies of one answer.
  ++l->answers_in_flight;  // keeps the claim (and `l`) from being withdrawn meanwhile
  const bool first_copy = l->in_flight.insert({a.qualification, a.question}).second;
  const auto landed = [&] {
    --l->answers_in_flight;
    if (first_copy) l->in_flight.erase({a.qualification, a.question});
  };
  lock.unlock();
  AnswerOutcome outcome;
  try {
    outcome = s.store.record_answer(row);  // committed and synced here
  } catch (...) {
    lock.lock();
    landed();
    throw;
  }
  lock.lock();
  landed();
  if (outcome == AnswerOutcome::kConflict) return {Verdict::kChanged};
  l->row.last_seen = std::max(l->row.last_seen, row.received);
  if (outcome == AnswerOutcome::kDuplicate) return {Verdict::kDuplicate};
  answers[a.question] = a.choice;
  s.settle_claim(*l);  // answered: no longer an empty claim
  AnswerDecision d{Verdict::kStored};
  if (a.qualification) {
    if (const auto passed = s.gate.result(l->qual_answers)) {
      d.qualified = *passed;
      if (*passed) {
        s.gate.pass(l->row.worker);
      } else if (s.config.qualification_gate) {
        s.release(*l, AssignmentStatus::kScreenedOut, now);
        s.gate.screen_out(l->row.worker);
        d.screened_out = true;
      } else {
        s.gate.let_through(l->row.worker);  // the gate is off: their answers count, flagged later
      }
    }
  } else {
    s.composer.note_vote(s.hit_of(*l), a.question, a.choice);
  }
  return d;
}

Verdict AssignmentPolicy::complete(const std::string& assignment, const std::string& token,
                                   double now) {
  State& s = *state_;
  std::lock_guard lock(s.mutex);
  Live* l = nullptr;
  if (const auto refused = s.authorise(assignment, token, &l)) return *refused;
  if (l->row.status != AssignmentStatus::kActive) return State::closed(*l);
  if (l->hit_answers.size() != s.hit_of(*l).questions.size()) return Verdict::kIncomplete;
  s.store.set_status(l->row.id, AssignmentStatus::kComplete, now);
  l->row.status = AssignmentStatus::kComplete;
  l->row.completed = now;
  s.balancer.completed(l->row.hit);
  s.active_of.erase(l->row.worker);
  ++s.completed_of[l->row.worker];
  return Verdict::kHitComplete;
}

StudyProgress AssignmentPolicy::progress() const {
  const State& s = *state_;
  std::lock_guard lock(s.mutex);
  StudyProgress p;
  std::set<std::string> workers;
  p.votes_per_item.assign(static_cast<size_t>(s.plan.items()), 0);
  for (const auto& [id, l] : s.live) {
    ++p.assignments[to_string(l.row.status)];
    workers.insert(l.row.worker);
    if (l.row.status == AssignmentStatus::kComplete) {
      p.minutes_to_complete.push_back((l.row.completed - l.row.created) / 60.0);
      for (const HitQuestion& q : s.hit_of(l).questions) {
        if (!q.control) ++p.votes_per_item[static_cast<size_t>(q.triplet)];
      }
    }
  }
  std::sort(p.minutes_to_complete.begin(), p.minutes_to_complete.end());
  p.workers = workers.size();
  p.workers_screened_out = s.gate.screened_count();
  p.workers_qualified = s.gate.qualified_count();
  p.hits_composed = s.hits.size() - s.plan.hits.hits.size();
  p.answers = s.store.answer_count();
  return p;
}

std::vector<Participant> AssignmentPolicy::participants() const {
  const State& s = *state_;
  std::lock_guard lock(s.mutex);
  std::vector<const Live*> all;
  for (const auto& [id, l] : s.live) all.push_back(&l);
  std::sort(all.begin(), all.end(), [](const Live* x, const Live* y) {
    return std::tie(x->row.created, x->row.id) < std::tie(y->row.created, y->row.id);
  });
  std::vector<Participant> list;
  for (const Live* l : all)
    list.push_back({l->row, s.hit_of(*l).id, l->hit_answers.size(), l->qual_answers.size()});
  return list;
}

}  // namespace blendmetric::server
