#include "blendmetric/server/study_store.h"

#include <sqlite3.h>

#include <stdexcept>
#include <tuple>

#include "blendmetric/io/input_error.h"

namespace blendmetric::server {
namespace {

// A prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement& text(int i, const std::string& s) {
    sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& real(int i, double v) {
    sqlite3_bind_double(stmt_, i, v);
    return *this;
  }
  Statement& integer(int i, long long v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
  }
  std::string col_text(int i) const {
    const unsigned char* t = sqlite3_column_text(stmt_, i);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double col_real(int i) const { return sqlite3_column_double(stmt_, i); }
  long long col_int(int i) const { return sqlite3_column_int64(stmt_, i); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

AssignmentStatus status_from(const std::string& s) {
  if (s == "complete") return AssignmentStatus::kComplete;
  if (s == "abandoned") return AssignmentStatus::kAbandoned;
  if (s == "screened_out") return AssignmentStatus::kScreenedOut;
  return AssignmentStatus::kActive;
}

const char* kAssignmentColumns =
    "id, token, worker, hit, status, study_id, session_id, created, last_seen, completed";

AssignmentRow assignment_from(const Statement& s) {
  AssignmentRow r;
  r.id = s.col_text(0);
  r.token = s.col_text(1);
  r.worker = s.col_text(2);
  r.hit = static_cast<int>(s.col_int(3));
  r.status = status_from(s.col_text(4));
  r.study_id = s.col_text(5);
  r.session_id = s.col_text(6);
  r.created = s.col_real(7);
  r.last_seen = s.col_real(8);
  r.completed = s.col_real(9);
  return r;
}

AnswerRow answer_from(const Statement& s) {
  AnswerRow r;
  r.assignment = s.col_text(0);
  r.qualification = s.col_text(1) == "qualification";
  r.question = static_cast<int>(s.col_int(2));
  r.choice = s.col_text(3);
  r.rt_ms = s.col_real(4);
  r.received = s.col_real(5);
  return r;
}

}  // namespace

const char* to_string(AssignmentStatus s) {
  switch (s) {
    case AssignmentStatus::kActive:
      return "active";
    case AssignmentStatus::kComplete:
      return "complete";
    case AssignmentStatus::kAbandoned:
      return "abandoned";
    case AssignmentStatus::kScreenedOut:
      return "screened_out";
  }
  return "active";
}

StudyStore::StudyStore(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(path + ": cannot open the database: " + msg);
  }
  sqlite3_busy_timeout(db_, 5000);
  // A file that is not a database (or not ours) is bad input, not an internal error.
  try {
    exec("PRAGMA schema_version");
  } catch (const std::runtime_error&) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(
        path, 0, std::string("not a responses database (") + sqlite3_errstr(SQLITE_NOTADB) + ")");
  }
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=FULL");
  exec("PRAGMA foreign_keys=ON");
  exec(
      "CREATE TABLE IF NOT EXISTS assignments(id TEXT PRIMARY KEY, token TEXT NOT NULL, worker "
      "TEXT NOT NULL, "
      "hit INTEGER NOT NULL, status TEXT NOT NULL, study_id TEXT, session_id TEXT, created REAL, "
      "last_seen REAL, "
      "completed REAL);"
      "CREATE INDEX IF NOT EXISTS assignments_worker ON assignments(worker);"
      "CREATE TABLE IF NOT EXISTS answers(assignment TEXT NOT NULL REFERENCES assignments(id), "
      "phase TEXT NOT NULL, "
      "question INTEGER NOT NULL, choice TEXT NOT NULL, rt_ms REAL, received REAL, "
      "PRIMARY KEY(assignment, phase, question));"
      "CREATE TABLE IF NOT EXISTS composed_hits(idx INTEGER PRIMARY KEY, id TEXT UNIQUE NOT NULL, "
      "questions TEXT NOT NULL);");
  committer_ = std::thread([this] { commit_loop(); });
}

StudyStore::~StudyStore() {
  {
    std::lock_guard lock(queue_mutex_);
    stopping_ = true;
  }
  queued_.notify_all();
  committer_.join();
  sqlite3_close(db_);
}

void StudyStore::commit_loop() {
  std::vector<Pending*> batch;
  for (;;) {
    {
      std::unique_lock lock(queue_mutex_);
      queued_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, nothing left
      batch.assign(queue_.begin(), queue_.end());
      queue_.clear();
    }
    std::exception_ptr error;
    {
      std::lock_guard lock(mutex_);
      try {
        exec("BEGIN IMMEDIATE");
        for (Pending* p : batch) p->outcome = write_answer(p->row);
        exec("COMMIT");  // synced (synchronous=FULL) before anyone is told
      } catch (...) {
        error = std::current_exception();
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      }
    }
    {
      std::lock_guard lock(queue_mutex_);
      for (Pending* p : batch) {
        p->error = error;
        p->done = true;
      }
    }
    committed_.notify_all();
  }
}

void StudyStore::exec(const char* sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error(path_ + ": " + msg);
  }
}

void StudyStore::insert_assignment(const AssignmentRow& r) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT INTO assignments(id, token, worker, hit, status, study_id, session_id, "
              "created, last_seen, "
              "completed) VALUES(?,?,?,?,?,?,?,?,?,?)");
  s.text(1, r.id).text(2, r.token).text(3, r.worker).integer(4, r.hit).text(5, to_string(r.status));
  s.text(6, r.study_id)
      .text(7, r.session_id)
      .real(8, r.created)
      .real(9, r.last_seen)
      .real(10, r.completed);
  s.step();
}

void StudyStore::set_status(const std::string& id, AssignmentStatus status, double now) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "UPDATE assignments SET status=?, last_seen=?, completed=? WHERE id=?");
  s.text(1, to_string(status))
      .real(2, now)
      .real(3, status == AssignmentStatus::kComplete ? now : 0)
      .text(4, id);
  s.step();
}

void StudyStore::touch(const std::string& id, double now) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "UPDATE assignments SET last_seen=? WHERE id=?");
  s.real(1, now).text(2, id);
  s.step();
}

bool StudyStore::delete_unanswered(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "DELETE FROM assignments WHERE id=? AND NOT EXISTS (SELECT 1 FROM answers WHERE "
              "assignment=?)");
  s.text(1, id).text(2, id);
  s.step();
  return sqlite3_changes(db_) > 0;
}

AnswerOutcome StudyStore::record_answer(const AnswerRow& r) {
  Pending p{r, AnswerOutcome::kStored, nullptr, false};
  {
    std::unique_lock lock(queue_mutex_);
    queue_.push_back(&p);
    queued_.notify_one();
    committed_.wait(lock, [&] { return p.done; });
  }
  if (p.error) std::rethrow_exception(p.error);
  return p.outcome;
}

AnswerOutcome StudyStore::write_answer(const AnswerRow& r) {
  const std::string phase = r.qualification ? "qualification" : "hit";
  Statement q(db_, "SELECT choice FROM answers WHERE assignment=? AND phase=? AND question=?");
  q.text(1, r.assignment).text(2, phase).integer(3, r.question);
  AnswerOutcome outcome = AnswerOutcome::kStored;
  if (q.step()) {
    outcome = q.col_text(0) == r.choice ? AnswerOutcome::kDuplicate : AnswerOutcome::kConflict;
  } else {
    Statement ins(db_,
                  "INSERT INTO answers(assignment, phase, question, choice, rt_ms, received) "
                  "VALUES(?,?,?,?,?,?)");
    ins.text(1, r.assignment)
        .text(2, phase)
        .integer(3, r.question)
        .text(4, r.choice)
        .real(5, r.rt_ms);
    ins.real(6, r.received);
    ins.step();
  }
  Statement t(db_, "UPDATE assignments SET last_seen=? WHERE id=?");
  t.real(1, r.received).text(2, r.assignment);
  t.step();
  return outcome;
}

std::vector<AssignmentRow> StudyStore::assignments() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, (std::string("SELECT ") + kAssignmentColumns +
                    " FROM assignments ORDER BY created, rowid")
                       .c_str());
  std::vector<AssignmentRow> out;
  while (s.step()) out.push_back(assignment_from(s));
  return out;
}

std::optional<AssignmentRow> StudyStore::assignment(const std::string& id) const {
  std::lock_guard lock(mutex_);
  Statement s(
      db_, (std::string("SELECT ") + kAssignmentColumns + " FROM assignments WHERE id=?").c_str());
  s.text(1, id);
  if (!s.step()) return std::nullopt;
  return assignment_from(s);
}

std::vector<AnswerRow> StudyStore::answers(const std::string& id) const {
  std::lock_guard lock(mutex_);
  Statement s(
      db_,
      "SELECT assignment, phase, question, choice, rt_ms, received FROM answers WHERE assignment=? "
      "ORDER BY phase DESC, question");
  s.text(1, id);
  std::vector<AnswerRow> out;
  while (s.step()) out.push_back(answer_from(s));
  return out;
}

std::vector<AnswerRow> StudyStore::all_answers() const {
  std::lock_guard lock(mutex_);
  Statement s(
      db_,
      "SELECT a.assignment, a.phase, a.question, a.choice, a.rt_ms, a.received FROM answers a JOIN "
      "assignments s ON s.id = a.assignment ORDER BY s.created, s.rowid, a.phase DESC, a.question");
  std::vector<AnswerRow> out;
  while (s.step()) out.push_back(answer_from(s));
  return out;
}

long StudyStore::answer_count() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT COUNT(*) FROM answers");
  s.step();
  return static_cast<long>(s.col_int(0));
}

void StudyStore::insert_hit(int index, const std::string& id, const std::string& questions) {
  std::lock_guard lock(mutex_);
  Statement s(db_, "INSERT INTO composed_hits(idx, id, questions) VALUES(?,?,?)");
  s.integer(1, index).text(2, id).text(3, questions);
  s.step();
}

std::vector<std::tuple<int, std::string, std::string>> StudyStore::hits() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT idx, id, questions FROM composed_hits ORDER BY idx");
  std::vector<std::tuple<int, std::string, std::string>> out;
  while (s.step()) out.emplace_back(static_cast<int>(s.col_int(0)), s.col_text(1), s.col_text(2));
  return out;
}

bool StudyStore::integrity_ok() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "PRAGMA integrity_check");
  return s.step() && s.col_text(0) == "ok";
}

}  // namespace blendmetric::server
