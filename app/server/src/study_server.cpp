#include "blendmetric/server/study_server.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/server/adaptive_composer.h"
#include "blendmetric/server/assignment_policy.h"
#include "blendmetric/server/rate_limiter.h"
#include "blendmetric/server/request_parser.h"
#include "blendmetric/server/secret.h"
#include "blendmetric/server/study_export.h"
#include "blendmetric/server/study_store.h"
#include "blendmetric/study/study_config.h"
#include "blendmetric/study/study_plan.h"

// After Eigen: <resolv.h>, pulled in by httplib, defines a macro `_res` that Eigen uses
// as a parameter name.
#include "blendmetric/server/guarded_http_server.h"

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

// The HTTP status and JSON body of a refused answer or completion.
struct Refusal {
  int status;
  json body;
};

}  // namespace

struct StudyServer::Impl {
  fs::path dir;
  ServerOptions opt;
  StudyConfig config;
  StudyPlan plan;
  StudyStore store;
  AssignmentPolicy policy;
  GuardedHttpServer http;
  RateLimiter address_limit, worker_limit;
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
        policy(config, plan, store, adaptive_features(d / "features.csv", config, plan)),
        http(connection_limits(o)),
        address_limit(rate(), 5 * rate()),
        worker_limit(rate(), 5 * rate()) {
    if (!opt.clock) opt.clock = system_seconds;
    if (opt.researcher_token.empty()) opt.researcher_token = random_hex(16);
  }

  double rate() const {
    return opt.rate_limit_per_second > 0 ? opt.rate_limit_per_second : config.rate_limit_per_second;
  }
  double now() const { return opt.clock(); }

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

  json session_reply(const HeldHit& h) const {
    // The timeouts travel with the HIT so that the page can warn before its place is given
    // to someone else (the claim's while nothing is answered yet).
    json reply{{"status", "assigned"},
               {"assignment", h.row.id},
               {"token", h.row.token},
               {"worker", h.row.worker},
               {"hit", json::parse(hit_json(plan, h.hit))},
               {"answered", {{"hit", h.answered_hit}, {"qualification", h.answered_qualification}}},
               {"hit_timeout_seconds", 60.0 * config.hit_timeout_minutes},
               {"claim_timeout_seconds", 60.0 * config.claim_timeout_minutes}};
    reply["qualification"] =
        h.needs_qualification ? json::parse(qualification_json(plan, false)) : json::array();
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

  // The HTTP status and body of a verdict that refuses an answer or a completion.
  Refusal refusal(Verdict v) const {
    const auto error = [](int status, const char* message) {
      return Refusal{status, json{{"error", message}}};
    };
    const auto timed_out = [](const std::string& message) {
      return Refusal{410, json{{"error", message}, {"status", "timed_out"}}};
    };
    switch (v) {
      case Verdict::kWithdrawn:
        return timed_out("this HIT was given back after " +
                         format_minutes(config.claim_timeout_minutes) +
                         " without an answer; reload the page to start again");
      case Verdict::kUnknown:
        return error(403, "unknown assignment or wrong token");
      case Verdict::kRateLimited:
        return error(429, "too many requests; slow down");
      case Verdict::kScreenedOut:
        return {403, screened_reply()};
      case Verdict::kHitComplete:
        return error(410, "this HIT is already complete");
      case Verdict::kTimedOut:
        return timed_out("this HIT timed out after " + format_minutes(config.hit_timeout_minutes) +
                         " without an answer and was given to someone else");
      case Verdict::kNoSuchQualificationQuestion:
        return error(400, "no such qualification question");
      case Verdict::kNoSuchQuestion:
        return error(400, "no such question in this HIT");
      case Verdict::kChoiceNotAOrC:
        return error(400, "choice must be \"a\" or \"c\"");
      case Verdict::kChoiceNotASeed:
        return error(400, "choice must name one of the seed faces");
      case Verdict::kQualificationFirst:
        return error(409, "the qualification test comes first");
      case Verdict::kMoved:
        return {409,
                {{"error", "this HIT continues in another tab or window"}, {"status", "moved"}}};
      case Verdict::kChanged:
        return error(409, "this question was already answered differently; answers are final");
      case Verdict::kIncomplete:
        return error(409, "not every question of the HIT is answered yet");
      case Verdict::kStored:
      case Verdict::kDuplicate:
        break;
    }
    return error(500, "internal error");
  }

  void send_refusal(httplib::Response& res, Verdict v) const {
    const Refusal r = refusal(v);
    send_json(res, r.status, r.body);
  }

  // POST /api/status: what this participant would meet, before consent, claiming nothing:
  // "active" (a HIT to resume), "complete" (with the code), "screened_out" (with its code),
  // "timed_out" (the assignment the page held was given to someone else), "full" or "open".
  void on_status(const SessionRequest& s, httplib::Response& res) {
    using Kind = StatusDecision::Kind;
    const StatusDecision d = policy.status(s.worker, s.assignment, now());
    switch (d.kind) {
      case Kind::kScreenedOut: {
        json r = screened_reply();
        r.erase("error");
        return send_json(res, 200, r);
      }
      case Kind::kTimedOut:
        return send_json(
            res, 200,
            {{"status", "timed_out"},
             {"minutes", d.answered ? config.hit_timeout_minutes : config.claim_timeout_minutes},
             {"answered", d.answered},
             {"can_restart", d.can_restart}});
      case Kind::kActive:
        return send_json(res, 200, {{"status", "active"}});
      case Kind::kComplete:
        return send_json(res, 200, completion_reply());
      case Kind::kOpen:
        return send_json(res, 200, {{"status", "open"}});
      case Kind::kFull:
        return send_json(res, 200, {{"status", "full"}});
    }
  }

  void on_session(const httplib::Request& req, const SessionRequest& s, httplib::Response& res) {
    using Kind = SessionDecision::Kind;
    const SessionDecision d = policy.session(s, client_address(req), now());
    switch (d.kind) {
      case Kind::kAssigned:
      case Kind::kResumed:
        return send_json(res, 200, session_reply(d.held));
      case Kind::kComplete:
        return send_json(res, 200, completion_reply());
      case Kind::kScreenedOut:
        return send_json(res, 403, screened_reply());
      case Kind::kBusy:
        return send_json(res, 429,
                         {{"error",
                           "too many HITs were started from this network and not answered yet; "
                           "try again in a few minutes"},
                          {"status", "busy"}});
      case Kind::kFull:
        return send_json(res, 200, full_reply());
    }
  }

  // A participant's arrival (/api/status, /api/session): the request parsed and the
  // worker's rate limit, then `f`.
  template <class F>
  void arrival(const httplib::Request& req, httplib::Response& res, F&& f) {
    const SessionRequest s = parse_session_request(req.body);
    if (!worker_limit.allow("w:" + s.worker, now()))
      return send_error(res, 429, "too many requests; slow down");
    f(s);
  }

  // The reply is sent only after the policy returns, so only once the answer is committed.
  void on_answer(const httplib::Request& req, httplib::Response& res) {
    const AnswerRequest a = parse_answer_request(req.body);
    const AnswerDecision d = policy.answer(a, now(), [&](const std::string& worker) {
      return worker_limit.allow("w:" + worker, now());
    });
    if (d.verdict == Verdict::kDuplicate) return send_json(res, 200, {{"status", "duplicate"}});
    if (d.verdict != Verdict::kStored) return send_refusal(res, d.verdict);
    json reply{{"status", "stored"}};
    if (d.qualified) reply["qualified"] = *d.qualified;
    if (d.screened_out) {
      reply["screened_out_code"] = config.completion.screened_out_code;
      reply["redirect_url"] = redirect_url(config.completion.screened_out_code);
    }
    send_json(res, 200, reply);
  }

  void on_complete(const httplib::Request& req, httplib::Response& res) {
    const CompleteRequest c = parse_complete_request(req.body);
    const Verdict v = policy.complete(c.assignment, c.token, now());
    if (v == Verdict::kHitComplete) return send_json(res, 200, completion_reply());
    send_refusal(res, v);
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

  json progress() const {
    const StudyProgress p = policy.progress();
    const std::vector<int>& votes = p.votes_per_item;
    std::map<int, int> histogram;
    long total = 0;
    for (int v : votes) ++histogram[v], total += v;
    json hist = json::object();
    for (const auto& [v, n] : histogram) hist[std::to_string(v)] = n;
    const std::vector<double>& minutes = p.minutes_to_complete;
    return {{"type", to_string(plan.type)},
            {"hits_planned", plan.hits.hits.size()},
            {"hits_composed", p.hits_composed},
            {"workers_per_hit", plan.hits.votes_per_triplet},
            {"adaptive", config.adaptive.enabled},
            {"assignments", p.assignments},
            {"workers", p.workers},
            {"workers_screened_out", p.workers_screened_out},
            {"workers_qualified", p.workers_qualified},
            {"answers", p.answers},
            {"items", votes.size()},
            {"votes_per_item",
             {{"min", votes.empty() ? 0 : *std::min_element(votes.begin(), votes.end())},
              {"mean", votes.empty() ? 0.0 : static_cast<double>(total) / votes.size()},
              {"max", votes.empty() ? 0 : *std::max_element(votes.begin(), votes.end())},
              {"histogram", hist}}},
            {"minutes_to_complete_median",
             minutes.empty() ? json(nullptr) : json(minutes[minutes.size() / 2])}};
  }

  // Every assignment, oldest first, with the ids a researcher checks Prolific's
  // submissions against (PROLIFIC_PID, SESSION_ID) and the code the participant was shown.
  json participants() const {
    json list = json::array();
    for (const Participant& p : policy.participants()) {
      const AssignmentRow& r = p.row;
      std::string code;
      if (r.status == AssignmentStatus::kComplete) code = config.completion.code;
      if (r.status == AssignmentStatus::kScreenedOut) code = config.completion.screened_out_code;
      list.push_back({{"worker", r.worker},
                      {"study_id", r.study_id},
                      {"session_id", r.session_id},
                      {"status", to_string(r.status)},
                      {"hit", p.hit},
                      {"answers", p.answers},
                      {"practice_answers", p.practice_answers},
                      {"started", r.created},
                      {"last_seen", r.last_seen},
                      {"completed",
                       r.status == AssignmentStatus::kComplete ? json(r.completed) : json(nullptr)},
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
        send_json(
            res, 200,
            {{"type", to_string(config.type)},
             {"title", config.title},
             {"consent", config.consent},
             {"instructions", config.instructions},
             {"payment_note", config.payment_note},
             // The practice intro says whether a wrong practice answer ends the study.
             {"practice_decides", config.qualification_gate && plan.type == StudyType::kTriplet &&
                                      !plan.qualification.empty()}});
      });
    });
    http.Post("/api/status", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(req, res,
              [&] { arrival(req, res, [&](const SessionRequest& s) { on_status(s, res); }); });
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
