#include "blendmetric/metric/learned_metric.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"

namespace blendmetric {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "blendmetric-metric";

// Field access that reports "<file>: field '<name>': <what>".
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(file_, 0, "field '" + field + "': " + what);
  }

  const json& require(const json& obj, const std::string& key, const std::string& field) const {
    if (!obj.contains(key)) fail(field, "missing");
    return obj.at(key);
  }

  double number(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, "must be finite");
    return v;
  }

  int count(const json& j, const std::string& field) const {
    if (!j.is_number_integer() || j.get<long long>() < 0 ||
        j.get<long long>() > std::numeric_limits<int>::max()) {
      fail(field, "must be a non-negative integer");
    }
    return static_cast<int>(j.get<long long>());
  }

  std::string text(const json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, "must be a string");
    return j.get<std::string>();
  }

  // A finite number array of exactly n entries (nlohmann parses NaN/Infinity as errors
  // and null for non-finite output, so a non-number entry is the usual way NaN shows).
  Eigen::VectorXd vector(const json& j, size_t n, const std::string& field) const {
    if (!j.is_array()) fail(field, "must be an array of numbers");
    if (j.size() != n) {
      fail(field,
           "has " + std::to_string(j.size()) + " entries, feature_names has " + std::to_string(n));
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    for (size_t i = 0; i < n; ++i) {
      v[static_cast<Eigen::Index>(i)] = number(j[i], field + "[" + std::to_string(i) + "]");
    }
    return v;
  }

 private:
  std::string file_;
};

// The consistency rules shared by saving and loading.
void validate(const LearnedMetric& m, const Reader& in) {
  const auto f = static_cast<Eigen::Index>(m.feature_names.size());
  if (f == 0) in.fail("feature_names", "must not be empty");
  std::set<std::string> seen;
  for (const auto& name : m.feature_names) {
    if (name.empty()) in.fail("feature_names", "names must not be empty");
    if (!seen.insert(name).second) in.fail("feature_names", "repeated name '" + name + "'");
  }
  if (m.weights.size() != f) in.fail("weights", "length differs from feature_names");
  if (m.ranges.min.size() != f || m.ranges.max.size() != f)
    in.fail("ranges", "length differs from feature_names");
  for (Eigen::Index j = 0; j < f; ++j) {
    const std::string at = "[" + std::to_string(j) + "]";
    if (!std::isfinite(m.weights[j])) in.fail("weights" + at, "must be finite");
    if (m.weights[j] < 0) in.fail("weights" + at, "must be >= 0");
    if (!std::isfinite(m.ranges.min[j]) || !std::isfinite(m.ranges.max[j]))
      in.fail("ranges" + at, "must be finite");
    if (m.ranges.min[j] > m.ranges.max[j]) in.fail("ranges" + at, "min is greater than max");
  }
  if (!std::isfinite(m.lambda) || m.lambda < 0) in.fail("lambda", "must be finite and >= 0");
  if (!std::isfinite(m.training.objective)) in.fail("objective", "must be finite");
  if (!std::isfinite(m.training.seconds) || m.training.seconds < 0) {
    in.fail("training.seconds", "must be finite and >= 0");
  }
}

Eigen::VectorXd check_length(const LearnedMetric& m, const Eigen::VectorXd& v, const char* which) {
  if (v.size() != m.num_features()) {
    throw InputError(std::string("metric distance: ") + which + " has " + std::to_string(v.size()) +
                     " features, the metric has " + std::to_string(m.num_features()));
  }
  return v;
}

json to_array(const Eigen::VectorXd& v) {
  return json(std::vector<double>(v.data(), v.data() + v.size()));
}

}  // namespace

double LearnedMetric::distance_normalized(const Eigen::VectorXd& fa,
                                          const Eigen::VectorXd& fb) const {
  check_length(*this, fa, "first vector");
  check_length(*this, fb, "second vector");
  return std::sqrt(weights.dot((fa - fb).array().square().matrix()));
}

double LearnedMetric::distance(const Eigen::VectorXd& fa_raw, const Eigen::VectorXd& fb_raw) const {
  Eigen::VectorXd a = check_length(*this, fa_raw, "first vector");
  Eigen::VectorXd b = check_length(*this, fb_raw, "second vector");
  apply_ranges(ranges, a);
  apply_ranges(ranges, b);
  return distance_normalized(a, b);
}

void save_metric(const LearnedMetric& m, const std::filesystem::path& path) {
  validate(m, Reader(path.string()));
  const MetricTraining& t = m.training;
  json j = {
      {"format", kFormat},
      {"version", m.ranges.scaling == FeatureScaling::kRigSpan ? kMetricFormatVersion : 1},
      {"scaling", m.ranges.scaling == FeatureScaling::kRigSpan ? "rig-span" : "min-max"},
      {"feature_names", m.feature_names},
      {"ranges", {{"min", to_array(m.ranges.min)}, {"max", to_array(m.ranges.max)}}},
      {"weights", to_array(m.weights)},
      {"lambda", m.lambda},
      {"objective", t.objective},
      {"training",
       {{"iterations", t.iterations},
        {"seconds", t.seconds},
        {"nonzero", t.nonzero},
        {"tuples", t.tuples},
        {"converged", t.converged},
        {"seed", t.seed}}},
      {"rig_fingerprint", m.rig_fingerprint},
      {"provenance", {{"observers", m.observers}, {"software", m.software}}},
  };
  if (!m.face.empty()) j["provenance"]["face"] = m.face;
  if (!m.protocol.empty()) j["provenance"]["protocol"] = m.protocol;
  if (!m.created.empty()) j["provenance"]["created"] = m.created;
  for (const auto& [name, value] : m.accuracy) j["provenance"]["accuracy"][name] = value;
  // dump() writes doubles with the shortest representation that reads back exactly.
  const std::string text = j.dump(2) + "\n";
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

LearnedMetric parse_metric(const std::string& text, const std::string& file_name) {
  const Reader in(file_name);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(file_name, 0, std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(file_name, 0, "metric.json must be a JSON object");
  if (in.text(in.require(j, "format", "format"), "format") != kFormat) {
    in.fail("format", std::string("must be \"") + kFormat + "\"");
  }
  const json& version = in.require(j, "version", "version");
  if (!version.is_number_integer()) in.fail("version", "must be an integer");
  if (version.get<long long>() < 1 || version.get<long long>() > kMetricFormatVersion) {
    in.fail("version", "unsupported version " + version.dump() + " (this build reads 1 to " +
                           std::to_string(kMetricFormatVersion) + ")");
  }

  LearnedMetric m;
  const json& names = in.require(j, "feature_names", "feature_names");
  if (!names.is_array()) in.fail("feature_names", "must be an array of strings");
  for (size_t i = 0; i < names.size(); ++i) {
    m.feature_names.push_back(in.text(names[i], "feature_names[" + std::to_string(i) + "]"));
  }
  if (m.feature_names.empty()) in.fail("feature_names", "must not be empty");
  const size_t f = m.feature_names.size();
  const json& ranges = in.require(j, "ranges", "ranges");
  if (!ranges.is_object()) in.fail("ranges", "must be an object with 'min' and 'max'");
  m.ranges.names = m.feature_names;
  m.ranges.min = in.vector(in.require(ranges, "min", "ranges.min"), f, "ranges.min");
  m.ranges.max = in.vector(in.require(ranges, "max", "ranges.max"), f, "ranges.max");
  m.weights = in.vector(in.require(j, "weights", "weights"), f, "weights");
  if (j.contains("scaling")) {
    const std::string sc = in.text(j["scaling"], "scaling");
    if (sc == "rig-span") {
      m.ranges.scaling = FeatureScaling::kRigSpan;
    } else if (sc != "min-max") {
      in.fail("scaling", "must be \"min-max\" or \"rig-span\"");
    }
  }
  m.lambda = in.number(in.require(j, "lambda", "lambda"), "lambda");

  if (j.contains("objective")) m.training.objective = in.number(j["objective"], "objective");
  if (j.contains("training")) {
    const json& t = j["training"];
    if (!t.is_object()) in.fail("training", "must be an object");
    if (t.contains("iterations"))
      m.training.iterations = in.count(t["iterations"], "training.iterations");
    if (t.contains("seconds")) m.training.seconds = in.number(t["seconds"], "training.seconds");
    if (t.contains("seed")) m.training.seed = in.count(t["seed"], "training.seed");
    if (t.contains("nonzero")) m.training.nonzero = in.count(t["nonzero"], "training.nonzero");
    if (t.contains("tuples")) m.training.tuples = in.count(t["tuples"], "training.tuples");
    if (t.contains("converged")) {
      if (!t["converged"].is_boolean()) in.fail("training.converged", "must be true or false");
      m.training.converged = t["converged"].get<bool>();
    }
  }
  if (j.contains("rig_fingerprint"))
    m.rig_fingerprint = in.text(j["rig_fingerprint"], "rig_fingerprint");
  if (j.contains("provenance")) {
    const json& p = j["provenance"];
    if (!p.is_object()) in.fail("provenance", "must be an object");
    if (p.contains("observers")) m.observers = in.text(p["observers"], "provenance.observers");
    if (p.contains("software")) m.software = in.text(p["software"], "provenance.software");
    if (p.contains("face")) m.face = in.text(p["face"], "provenance.face");
    if (p.contains("protocol")) m.protocol = in.text(p["protocol"], "provenance.protocol");
    if (p.contains("created")) m.created = in.text(p["created"], "provenance.created");
    if (p.contains("accuracy")) {
      if (!p["accuracy"].is_object()) in.fail("provenance.accuracy", "must be an object");
      for (const auto& [name, value] : p["accuracy"].items()) {
        m.accuracy.emplace_back(name, in.number(value, "provenance.accuracy." + name));
      }
    }
  }
  validate(m, in);
  return m;
}

LearnedMetric load_metric(const std::filesystem::path& path) {
  return parse_metric(read_file(path), path.string());
}

}  // namespace blendmetric
