// The experiment server's durable state in SQLite (STUDY/responses.sqlite): the
// assignments (a worker's go at a HIT, with a secret token), every answer, and the HITs
// composed while the study runs (adaptive mode). WAL journal with synchronous=FULL: a
// call that records an answer returns only after its transaction is committed and
// synced, so an answer the server acknowledged survives a crash or kill -9. Answers
// arriving together share one transaction and one fsync (group commit: a committer
// thread takes every answer queued while the previous commit was syncing). One
// connection, serialised by a mutex (SQLite writes are serial anyway).
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

struct sqlite3;

namespace blendmetric::server {

enum class AssignmentStatus { kActive, kComplete, kAbandoned, kScreenedOut };
const char* to_string(AssignmentStatus s);

struct AssignmentRow {
  std::string id, token, worker;
  int hit = 0;  // index into the plan's HITs, then the composed ones
  AssignmentStatus status = AssignmentStatus::kActive;
  std::string study_id, session_id;
  double created = 0, last_seen = 0, completed = 0;  // seconds since the epoch
};

struct AnswerRow {
  std::string assignment;
  bool qualification = false;
  int question = 0;  // 1-based
  std::string choice;
  double rt_ms = 0, received = 0;
};

enum class AnswerOutcome { kStored, kDuplicate, kConflict };

class StudyStore {
 public:
  // Opens (creating) the database. Throws std::runtime_error naming the file.
  explicit StudyStore(const std::string& path);
  ~StudyStore();
  StudyStore(const StudyStore&) = delete;
  StudyStore& operator=(const StudyStore&) = delete;

  void insert_assignment(const AssignmentRow& row);
  void set_status(const std::string& assignment, AssignmentStatus status, double now);
  void touch(const std::string& assignment, double now);
  // Deletes an assignment that has no answer (a claim withdrawn unanswered); false, and
  // nothing changes, when it has any answer.
  bool delete_unanswered(const std::string& assignment);
  // Records an answer in a committed transaction (and touches the assignment); blocks
  // until that transaction is synced.
  // The same (assignment, phase, question) again: kDuplicate when the choice is the
  // same (nothing changes), kConflict when it differs (the first answer stands).
  AnswerOutcome record_answer(const AnswerRow& row);

  std::vector<AssignmentRow> assignments() const;
  std::optional<AssignmentRow> assignment(const std::string& id) const;
  std::vector<AnswerRow> answers(const std::string& assignment) const;
  std::vector<AnswerRow> all_answers() const;  // ordered by assignment creation, phase, question
  long answer_count() const;

  // Composed HITs: (index, id, questions as JSON).
  void insert_hit(int index, const std::string& id, const std::string& questions_json);
  std::vector<std::tuple<int, std::string, std::string>> hits() const;

  // PRAGMA integrity_check == "ok".
  bool integrity_ok() const;

 private:
  struct Pending {
    AnswerRow row;
    AnswerOutcome outcome = AnswerOutcome::kStored;
    std::exception_ptr error;
    bool done = false;
  };
  void exec(const char* sql) const;
  void commit_loop();
  AnswerOutcome write_answer(const AnswerRow& row);  // inside a transaction, mutex_ held
  sqlite3* db_ = nullptr;
  std::string path_;
  mutable std::mutex mutex_;
  // Group commit.
  std::mutex queue_mutex_;
  std::condition_variable queued_, committed_;
  std::deque<Pending*> queue_;
  bool stopping_ = false;
  std::thread committer_;
};

}  // namespace blendmetric::server
