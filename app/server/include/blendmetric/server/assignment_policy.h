// Who gets which HIT, and what becomes of a worker's answers: the experiment server's
// rules without HTTP. Takes typed requests (request_parser.h), the client's address and
// the time as parameters (seconds; tests move it instead of sleeping) and returns typed
// decisions that the routes (study_server.cpp) turn into HTTP statuses and JSON.
//
// - Assignment: a worker is given a balanced HIT (hit_balancer.h: fewest workers first,
//   never a triplet seen before), or the one they hold again, in whichever page asks last
//   (that page then holds it; answers from other pages are refused as moved). After
//   hits_per_participant completed HITs, the completion instead.
// - Timeouts: a claim never answered within claim_timeout_minutes is withdrawn, deleted
//   from the store too (made-up worker ids leave nothing); a HIT whose last answer is older
//   than hit_timeout_minutes is released (abandoned) for someone else.
// - Per address: at most max_unanswered_per_address claims held unanswered at once.
// - The qualification gate (qualification_gate.h): HIT answers wait for the test; a
//   failed test with the gate on screens the worker out.
// - Adaptive composition (adaptive_composer.h) when the plan's HITs are all taken.
// - Durability: answer() returns only after the answer is committed and synced in the
//   StudyStore, so a decision kStored may be acknowledged. The state is rebuilt from the
//   store at construction.
// Thread-safe: one lock over the state, released while an answer is being committed.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/experiment/hit_design.h"
#include "blendmetric/server/request_parser.h"
#include "blendmetric/server/study_store.h"
#include "blendmetric/study/study_config.h"
#include "blendmetric/study/study_plan.h"

namespace blendmetric::server {

// A HIT held by a worker, as a page needs it to go on.
struct HeldHit {
  AssignmentRow row;              // id, token, worker, status, times
  Hit hit;                        // its questions
  std::vector<int> answered_hit;  // questions answered or being committed, ascending
  std::vector<int> answered_qualification;
  bool needs_qualification = false;  // the worker must still pass the test
};

// POST /api/status: what a worker would meet now, claiming nothing.
struct StatusDecision {
  enum class Kind { kOpen, kFull, kActive, kComplete, kScreenedOut, kTimedOut };
  Kind kind = Kind::kOpen;
  // kTimedOut (the assignment the page held was given away): whether it had answers
  // (released after hit_timeout) rather than being a claim withdrawn unanswered, and
  // whether the worker could start (or resume) a HIT now.
  bool answered = false;
  bool can_restart = false;
};

// POST /api/session: a HIT for the worker, or why not.
struct SessionDecision {
  enum class Kind {
    kAssigned,     // a new claim: `held`
    kResumed,      // the HIT the worker already holds: `held`
    kComplete,     // hits_per_participant HITs completed: the completion
    kScreenedOut,  // failed the qualification test
    kBusy,         // the address holds max_unanswered_per_address unanswered claims
    kFull,         // no HIT the worker may do is left
  };
  Kind kind = Kind::kFull;
  HeldHit held{};
};

// What became of an answer or a completion (answer(), complete()).
enum class Verdict {
  kStored,                       // answer committed and synced: may be acknowledged
  kDuplicate,                    // the same answer again: nothing changed
  kHitComplete,                  // the HIT is complete (complete(): now or before)
  kIncomplete,                   // complete(): not every HIT question is answered
  kWithdrawn,                    // the claim was withdrawn unanswered: reload to restart
  kUnknown,                      // no such assignment, or the wrong token
  kRateLimited,                  // admit_worker refused the worker
  kScreenedOut,                  // the worker failed the qualification test
  kTimedOut,                     // the HIT was released after hit_timeout (abandoned)
  kNoSuchQualificationQuestion,  // not a qualification item (or not a triplet study)
  kNoSuchQuestion,               // not a question of this HIT
  kChoiceNotAOrC,                // a triplet answer other than "a" or "c"
  kChoiceNotASeed,               // a categorisation answer naming no seed face
  kQualificationFirst,           // a HIT answer before the test is passed
  kMoved,                        // another page holds the HIT now
  kChanged,                      // answered differently before: answers are final
};

struct AnswerDecision {
  Verdict verdict = Verdict::kUnknown;
  // kStored qualification answers once every item is answered: whether the test was
  // passed, and whether the worker was screened out by it (the HIT released).
  std::optional<bool> qualified{};
  bool screened_out = false;
};

// The researcher's counts (GET /api/researcher/progress).
struct StudyProgress {
  std::map<std::string, int> assignments;  // status name -> assignments
  size_t workers = 0, workers_screened_out = 0, workers_qualified = 0;
  size_t hits_composed = 0;
  std::vector<int> votes_per_item;          // questions of completed HITs, controls aside
  std::vector<double> minutes_to_complete;  // per completed HIT, ascending
  long answers = 0;                         // every answer stored
};

// One assignment as the researcher's participant list shows it.
struct Participant {
  AssignmentRow row;
  std::string hit;  // the HIT's id
  size_t answers = 0, practice_answers = 0;
};

class AssignmentPolicy {
 public:
  // `config`, `plan` and `store` must outlive the policy; `features` as
  // adaptive_features() returns them. Restores every assignment and answer of `store`.
  AssignmentPolicy(const StudyConfig& config, const StudyPlan& plan, StudyStore& store,
                   Eigen::MatrixXd features = {});
  ~AssignmentPolicy();

  // What `worker` would meet at `now`; `assignment` is the one the page held (may be
  // empty), so a page whose HIT was given away is told so. Applies the timeouts.
  StatusDecision status(const std::string& worker, const std::string& assignment, double now);
  // A HIT for `s.worker` arriving from `address` at `now` (new, or the one held again,
  // then held by `s.page`). Applies the timeouts; a new claim is stored before returning.
  SessionDecision session(const SessionRequest& s, const std::string& address, double now);
  // One answer at `now`. `admit_worker` (may be empty) is asked once the assignment is
  // authenticated, with its worker: false refuses as kRateLimited. Blocks while the
  // answer is committed (other calls go on meanwhile).
  AnswerDecision answer(const AnswerRequest& a, double now,
                        const std::function<bool(const std::string& worker)>& admit_worker = {});
  // The HIT done at `now`: kHitComplete once every question is answered (and again when
  // it was completed before), else why not (kIncomplete, kUnknown, kTimedOut...).
  Verdict complete(const std::string& assignment, const std::string& token, double now);

  // The researcher's views of the state now: counts, and every assignment oldest first.
  StudyProgress progress() const;
  std::vector<Participant> participants() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace blendmetric::server
