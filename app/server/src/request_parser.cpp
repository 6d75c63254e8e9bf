#include "blendmetric/server/request_parser.h"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>

namespace blendmetric::server {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& what) { throw RequestError(400, what); }

json parse_object(std::string_view body, std::initializer_list<const char*> allowed) {
  if (body.size() > kMaxBodyBytes) throw RequestError(413, "request body too large");
  if (body.empty()) bad("empty request body: a JSON object is expected");
  json j;
  try {
    j = json::parse(body.begin(), body.end());
  } catch (const json::exception&) {
    bad("the request body is not valid JSON");
  }
  if (!j.is_object()) bad("the request body must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : allowed) known = known || it.key() == k;
    if (!known) bad("unknown field in the request (allowed: the documented fields only)");
  }
  return j;
}

std::string id_field(const json& j, const char* key, bool required) {
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) {
    if (required) bad(std::string("missing field '") + key + "'");
    return {};
  }
  if (!it->is_string()) bad(std::string("field '") + key + "' must be a string");
  const std::string s = it->get<std::string>();
  if (s.empty() && !required) return s;
  if (!is_safe_id(s))
    bad(std::string("field '") + key + "' must be 1-64 characters of A-Z a-z 0-9 _ . -");
  return s;
}

}  // namespace

bool is_safe_id(std::string_view s) {
  if (s.empty() || s.size() > 64 || s[0] == '.') return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

SessionRequest parse_session_request(std::string_view body) {
  const json j =
      parse_object(body, {"worker", "study_id", "session_id", "token", "assignment", "page"});
  SessionRequest r;
  r.worker = id_field(j, "worker", true);
  r.study_id = id_field(j, "study_id", false);
  r.session_id = id_field(j, "session_id", false);
  r.token = id_field(j, "token", false);
  r.assignment = id_field(j, "assignment", false);
  r.page = id_field(j, "page", false);
  return r;
}

AnswerRequest parse_answer_request(std::string_view body) {
  const json j =
      parse_object(body, {"assignment", "token", "phase", "question", "choice", "rt_ms", "page"});
  AnswerRequest r;
  r.assignment = id_field(j, "assignment", true);
  r.token = id_field(j, "token", true);
  r.page = id_field(j, "page", false);
  const std::string phase = id_field(j, "phase", true);
  if (phase != "hit" && phase != "qualification")
    bad("field 'phase' must be \"hit\" or \"qualification\"");
  r.qualification = phase == "qualification";
  auto q = j.find("question");
  if (q == j.end()) bad("missing field 'question'");
  if (!q->is_number_integer()) bad("field 'question' must be an integer");
  const long long qn = q->get<long long>();
  if (qn < 1 || qn > 1000) bad("field 'question' must be between 1 and 1000");
  r.question = static_cast<int>(qn);
  r.choice = id_field(j, "choice", true);
  auto rt = j.find("rt_ms");
  if (rt == j.end()) bad("missing field 'rt_ms'");
  if (!rt->is_number()) bad("field 'rt_ms' must be a number");
  r.rt_ms = rt->get<double>();
  if (!std::isfinite(r.rt_ms) || r.rt_ms < 0 || r.rt_ms > 3.6e6) {
    bad("field 'rt_ms' must be between 0 and 3600000 milliseconds");
  }
  return r;
}

CompleteRequest parse_complete_request(std::string_view body) {
  const json j = parse_object(body, {"assignment", "token"});
  return {id_field(j, "assignment", true), id_field(j, "token", true)};
}

}  // namespace blendmetric::server
