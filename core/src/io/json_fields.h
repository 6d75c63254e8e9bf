// The one reader of JSON fields in core, with one message format: every failure is an
// InputError "<source>: field '<path>': <what>", path the dotted name from the document's
// top ("ranges.min", "weights[3]"). Private to core (nlohmann::json is a private
// dependency): metric.json, study.json, plan.json and feature ranges read through it.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace blendmetric::detail {

// Parses `text`. Bad JSON is InputError "<source>: invalid JSON: <parser's message>".
nlohmann::json parse_json(const std::string& text, const std::string& source);

// Throws InputError "<source>: field '<field>': <what>".
[[noreturn]] void fail_field(const std::string& source, const std::string& field,
                             const std::string& what);

// Typed reads of one JSON object's fields. `where` is the object's own path ("" for the
// top level, "completion", "training"); a key's path is where.key. The object must
// outlive the reader. A value-level read (number(value, field), ...) takes the full path.
class JsonFields {
 public:
  // Throws when `object` is not a JSON object: "<source>: the top level must be a JSON
  // object" for where = "", "<source>: field '<where>': must be an object" otherwise.
  JsonFields(const nlohmann::json& object, std::string source, std::string where = "");

  [[noreturn]] void fail(const std::string& field, const std::string& what) const;
  // where.key (or key at the top level).
  std::string path(const std::string& key) const;

  // The value of `key`, or nullptr; either way `key` counts as read (see finish).
  const nlohmann::json* find(const std::string& key);
  // The value of `key`; "missing" when it is absent.
  const nlohmann::json& require(const std::string& key);
  // The object under `key`, its reader's where = path(key).
  JsonFields object(const std::string& key);

  // Value checks, each naming `field` on failure.
  double number(const nlohmann::json& value, const std::string& field) const;  // finite
  int count(const nlohmann::json& value, const std::string& field) const;      // 0 .. INT_MAX
  std::string text(const nlohmann::json& value, const std::string& field) const;
  bool flag(const nlohmann::json& value, const std::string& field) const;
  std::vector<std::string> texts(const nlohmann::json& value, const std::string& field) const;
  // A finite number array of exactly n entries (nlohmann writes NaN as null, so a
  // non-number entry is the usual way a NaN shows); "has k entries, <of_what> has n".
  Eigen::VectorXd numbers(const nlohmann::json& value, size_t n, const std::string& field,
                          const std::string& of_what) const;

  // Optional fields: when `key` is present, its checked value replaces `out`.
  void text(const std::string& key, std::string& out);
  void flag(const std::string& key, bool& out);
  void number(const std::string& key, double& out, double lo, double hi);  // in [lo, hi]
  void integer(const std::string& key, int& out, int lo, int hi);          // in [lo, hi]

  // Strict objects: fails on the first key nothing asked for ("unknown key").
  void finish() const;

 private:
  const nlohmann::json& j_;
  std::string source_, where_;
  std::vector<std::string> read_;
};

}  // namespace blendmetric::detail
