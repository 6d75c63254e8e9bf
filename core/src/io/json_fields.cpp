#include "json_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "blendmetric/io/input_error.h"

namespace blendmetric::detail {

using nlohmann::json;

json parse_json(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(source, 0, std::string("invalid JSON: ") + e.what());
  }
}

void fail_field(const std::string& source, const std::string& field, const std::string& what) {
  throw InputError(source, 0, "field '" + field + "': " + what);
}

JsonFields::JsonFields(const json& object, std::string source, std::string where)
    : j_(object), source_(std::move(source)), where_(std::move(where)) {
  if (j_.is_object()) return;
  if (where_.empty()) throw InputError(source_, 0, "the top level must be a JSON object");
  fail(where_, "must be an object");
}

void JsonFields::fail(const std::string& field, const std::string& what) const {
  fail_field(source_, field, what);
}

std::string JsonFields::path(const std::string& key) const {
  return where_.empty() ? key : where_ + "." + key;
}

const json* JsonFields::find(const std::string& key) {
  read_.push_back(key);
  auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

const json& JsonFields::require(const std::string& key) {
  const json* v = find(key);
  if (v == nullptr) fail(path(key), "missing");
  return *v;
}

JsonFields JsonFields::object(const std::string& key) {
  return JsonFields(require(key), source_, path(key));
}

double JsonFields::number(const json& v, const std::string& field) const {
  if (!v.is_number()) fail(field, "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(field, "must be finite");
  return x;
}

int JsonFields::count(const json& v, const std::string& field) const {
  if (!v.is_number_integer() || v.get<long long>() < 0 ||
      v.get<long long>() > std::numeric_limits<int>::max()) {
    fail(field, "must be a non-negative integer");
  }
  return static_cast<int>(v.get<long long>());
}

std::string JsonFields::text(const json& v, const std::string& field) const {
  if (!v.is_string()) fail(field, "must be a string");
  return v.get<std::string>();
}

bool JsonFields::flag(const json& v, const std::string& field) const {
  if (!v.is_boolean()) fail(field, "must be true or false");
  return v.get<bool>();
}

std::vector<std::string> JsonFields::texts(const json& v, const std::string& field) const {
  if (!v.is_array()) fail(field, "must be an array of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < v.size(); ++i)
    out.push_back(text(v[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

Eigen::VectorXd JsonFields::numbers(const json& v, size_t n, const std::string& field,
                                    const std::string& of_what) const {
  if (!v.is_array()) fail(field, "must be an array of numbers");
  if (v.size() != n) {
    fail(field,
         "has " + std::to_string(v.size()) + " entries, " + of_what + " has " + std::to_string(n));
  }
  Eigen::VectorXd out(static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i)
    out[static_cast<Eigen::Index>(i)] = number(v[i], field + "[" + std::to_string(i) + "]");
  return out;
}

void JsonFields::text(const std::string& key, std::string& out) {
  if (const json* v = find(key)) out = text(*v, path(key));
}

void JsonFields::flag(const std::string& key, bool& out) {
  if (const json* v = find(key)) out = flag(*v, path(key));
}

void JsonFields::number(const std::string& key, double& out, double lo, double hi) {
  if (const json* v = find(key)) {
    const double x = number(*v, path(key));
    if (x < lo || x > hi)
      fail(path(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = x;
  }
}

void JsonFields::integer(const std::string& key, int& out, int lo, int hi) {
  if (const json* v = find(key)) {
    if (!v->is_number_integer()) fail(path(key), "must be an integer");
    const long long x = v->get<long long>();
    if (x < lo || x > hi)
      fail(path(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = static_cast<int>(x);
  }
}

void JsonFields::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (std::find(read_.begin(), read_.end(), it.key()) == read_.end())
      fail(path(it.key()), "unknown key");
  }
}

}  // namespace blendmetric::detail
