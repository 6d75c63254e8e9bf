// `blendmetric serve STUDY`: the self-hosted experiment server (cpp-httplib).
//
//   GET  /                      -> /web/index.html (query string kept: Prolific's
//                                  PROLIFIC_PID, STUDY_ID, SESSION_ID)
//   GET  /web/NAME, /stimuli/NAME   static files of the study folder; NAME is one safe
//                                  path segment, so nothing outside can be reached
//   GET  /api/study             the public texts (title, consent, instructions)
//   POST /api/session           a worker arrives: a balanced HIT (hit_balancer.h), or
//                                  the same one again when the page's token resumes it
//   POST /api/answer            one answer, committed before the reply; resending it
//                                  is harmless (idempotent), changing it is refused
//   POST /api/complete          the HIT is done: the completion code and redirect
//   GET  /researcher            the researcher view (token in the URL fragment)
//   GET  /api/researcher/progress, /api/researcher/responses.csv
//                               need "Authorization: Bearer TOKEN"
// Bad requests get a 4xx with a one-line JSON error and change nothing.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

namespace blendmetric::server {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                // 0: any free port (see bound_port)
  std::string researcher_token;   // empty: a random one
  std::function<double()> clock;  // seconds; empty: the system clock (tests inject one)
  int threads = 8;
  double rate_limit_per_second = -1;  // < 0: study.json's
};

class StudyServer {
 public:
  // Loads STUDY/plan.json and study.json and opens STUDY/responses.sqlite, restoring
  // every assignment. Throws InputError on a bad study folder.
  StudyServer(const std::filesystem::path& study_dir, const ServerOptions& options);
  ~StudyServer();

  // Binds; returns the port. Throws InputError when the address cannot be bound.
  int bind();
  void run();  // serves until stop()
  void stop();
  const std::string& researcher_token() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace blendmetric::server
