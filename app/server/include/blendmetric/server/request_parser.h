// Defensive parsing of the experiment server's JSON request bodies. Everything a
// worker's browser sends passes through here before it touches the database: the body
// is bounded, must be one JSON object with only the known keys, every field has its
// type, length and character set checked. A bad request throws RequestError with an
// HTTP status (400, 413) and a one-line message safe to send back as text (it quotes
// no input).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace blendmetric::server {

inline constexpr size_t kMaxBodyBytes = 16 * 1024;

class RequestError : public std::runtime_error {
 public:
  RequestError(int status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

// POST /api/session: a worker arrives (or comes back after a reload); POST /api/status
// takes the same fields and claims nothing.
struct SessionRequest {
  std::string worker;      // PROLIFIC_PID, or a lab/local participant id
  std::string study_id;    // Prolific STUDY_ID (may be empty)
  std::string session_id;  // Prolific SESSION_ID (may be empty)
  std::string token;       // the assignment token kept by the page, to resume
  std::string assignment;  // the assignment the page last held (to be told it timed out)
  std::string page;        // a random id of this page load: the tab that holds the HIT
};

// POST /api/answer: one answer; resubmitting the same answer is harmless.
struct AnswerRequest {
  std::string assignment, token;
  std::string page;            // the page load sending it (empty: not checked)
  bool qualification = false;  // phase "qualification" or "hit"
  int question = 0;            // 1-based
  std::string choice;          // "a" / "c", or a seed name in a categorisation study
  double rt_ms = 0;
};

// POST /api/complete.
struct CompleteRequest {
  std::string assignment, token;
};

// An id: 1..64 characters of [A-Za-z0-9_.-], not starting with '.'.
bool is_safe_id(std::string_view s);

SessionRequest parse_session_request(std::string_view body);
AnswerRequest parse_answer_request(std::string_view body);
CompleteRequest parse_complete_request(std::string_view body);

}  // namespace blendmetric::server
