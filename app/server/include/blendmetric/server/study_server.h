// `blendmetric serve STUDY`: the self-hosted experiment server (cpp-httplib).
//
//   GET  /                      -> /web/index.html (query string kept: Prolific's
//                                  PROLIFIC_PID, STUDY_ID, SESSION_ID)
//   GET  /web/NAME, /stimuli/NAME   static files of the study folder; NAME is one safe
//                                  path segment, so nothing outside can be reached
//   GET  /api/study             the public texts (title, consent, instructions)
//   POST /api/status            what a worker would meet, before consent, claiming
//                                  nothing: active, complete, screened_out, timed_out,
//                                  full or open
//   POST /api/session           a worker arrives: a balanced HIT (hit_balancer.h), or
//                                  the one they hold again, in whichever tab or browser
//                                  asks last (that page then holds it); after
//                                  hits_per_participant completed HITs, the completion
//   POST /api/answer            one answer, committed before the reply; resending it
//                                  is harmless (idempotent), changing it is refused, and
//                                  one from a page that no longer holds the HIT too
//   POST /api/complete          the HIT is done: the completion code and redirect
//   GET  /researcher            the researcher view (token in the URL fragment)
//   GET  /api/researcher/progress, /api/researcher/participants,
//       /api/researcher/responses.csv   need "Authorization: Bearer TOKEN"
// Bad requests get a 4xx with a one-line JSON error and change nothing. Hostile clients
// are bounded: requests per address and per worker (rate limits), HITs held unanswered
// per address (study.json's max_unanswered_per_address), claims never answered withdrawn
// after claim_timeout_minutes without a trace, and slow or too many connections cut.
// The rules behind the participant routes are assignment_policy.h's; this layer parses
// the requests, applies the rate limits and maps the policy's decisions to HTTP.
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
  int threads = 32;               // connections served at once (slow or idle ones hold one each)
  double rate_limit_per_second = -1;  // < 0: study.json's
  // Slow and greedy clients (guarded_http_server.h): a request must arrive whole within
  // request_seconds of its first byte; one address holds at most connections_per_address
  // connections (0: no limit).
  double request_seconds = 10;
  int connections_per_address = 8;  // a browser opens at most 6 per server
  // Behind a reverse proxy: the client's address is the last X-Forwarded-For entry (the
  // one the proxy added), for the rate limits and the per-address HIT limit, and the
  // connection limit is off (every connection comes from the proxy).
  bool trust_proxy = false;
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
