#include "blendmetric/metric/learned_metric.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../io/json_fields.h"
#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"

namespace blendmetric {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "blendmetric-metric";

// A metric learned before the bend features (region_features.h) names the paper's 55
// and the first kNumRegionFeaturesV2 region features, optionally followed by target
// weights: the bends are inserted after them with weight 0 (and an empty range), so
// the metric keeps its distances exactly and reads on this build's feature vectors.
void insert_bend_features(LearnedMetric& m) {
  const auto& all = all_feature_names();
  const size_t old_count = kNumFeatures + kNumRegionFeaturesV2;
  if (m.feature_names.size() < old_count ||
      !std::equal(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(old_count),
                  m.feature_names.begin()) ||
      (m.feature_names.size() > old_count && is_region_feature(m.feature_names[old_count]))) {
    return;
  }
  const auto at = static_cast<Eigen::Index>(old_count);
  const Eigen::Index added = kNumAllFeatures - at, tail = m.num_features() - at;
  auto widen = [&](Eigen::VectorXd& v) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(v.size() + added);
    w.head(at) = v.head(at);
    w.tail(tail) = v.tail(tail);
    v = std::move(w);
  };
  widen(m.weights);
  widen(m.ranges.min);
  widen(m.ranges.max);
  m.feature_names.insert(m.feature_names.begin() + at, all.begin() + at, all.end());
  m.ranges.names = m.feature_names;
}

// The consistency rules shared by saving and loading.
void validate(const LearnedMetric& m, const std::string& source) {
  auto fail = [&](const std::string& field, const std::string& what) {
    detail::fail_field(source, field, what);
  };
  const auto f = static_cast<Eigen::Index>(m.feature_names.size());
  if (f == 0) fail("feature_names", "must not be empty");
  std::set<std::string> seen;
  for (const auto& name : m.feature_names) {
    if (name.empty()) fail("feature_names", "names must not be empty");
    if (!seen.insert(name).second) fail("feature_names", "repeated name '" + name + "'");
  }
  if (m.weights.size() != f) fail("weights", "length differs from feature_names");
  if (m.ranges.min.size() != f || m.ranges.max.size() != f)
    fail("ranges", "length differs from feature_names");
  for (Eigen::Index j = 0; j < f; ++j) {
    const std::string at = "[" + std::to_string(j) + "]";
    if (!std::isfinite(m.weights[j])) fail("weights" + at, "must be finite");
    if (m.weights[j] < 0) fail("weights" + at, "must be >= 0");
    if (!std::isfinite(m.ranges.min[j]) || !std::isfinite(m.ranges.max[j]))
      fail("ranges" + at, "must be finite");
    if (m.ranges.min[j] > m.ranges.max[j]) fail("ranges" + at, "min is greater than max");
  }
  if (!std::isfinite(m.lambda) || m.lambda < 0) fail("lambda", "must be finite and >= 0");
  if (!std::isfinite(m.training.objective)) fail("objective", "must be finite");
  if (!std::isfinite(m.training.seconds) || m.training.seconds < 0) {
    fail("training.seconds", "must be finite and >= 0");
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
  validate(m, path.string());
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
  const json j = detail::parse_json(text, file_name);
  detail::JsonFields in(j, file_name);
  if (in.text(in.require("format"), "format") != kFormat) {
    in.fail("format", std::string("must be \"") + kFormat + "\"");
  }
  const json& version = in.require("version");
  if (!version.is_number_integer()) in.fail("version", "must be an integer");
  if (version.get<long long>() < 1 || version.get<long long>() > kMetricFormatVersion) {
    in.fail("version", "unsupported version " + version.dump() + " (this build reads 1 to " +
                           std::to_string(kMetricFormatVersion) + ")");
  }

  LearnedMetric m;
  m.feature_names = in.texts(in.require("feature_names"), "feature_names");
  if (m.feature_names.empty()) in.fail("feature_names", "must not be empty");
  const size_t f = m.feature_names.size();
  if (!in.require("ranges").is_object())
    in.fail("ranges", "must be an object with 'min' and 'max'");
  detail::JsonFields ranges = in.object("ranges");
  m.ranges.names = m.feature_names;
  m.ranges.min = in.numbers(ranges.require("min"), f, "ranges.min", "feature_names");
  m.ranges.max = in.numbers(ranges.require("max"), f, "ranges.max", "feature_names");
  m.weights = in.numbers(in.require("weights"), f, "weights", "feature_names");
  if (const json* v = in.find("scaling")) {
    const std::string sc = in.text(*v, "scaling");
    if (sc == "rig-span") {
      m.ranges.scaling = FeatureScaling::kRigSpan;
    } else if (sc != "min-max") {
      in.fail("scaling", "must be \"min-max\" or \"rig-span\"");
    }
  }
  m.lambda = in.number(in.require("lambda"), "lambda");

  if (const json* v = in.find("objective")) m.training.objective = in.number(*v, "objective");
  if (in.find("training") != nullptr) {
    detail::JsonFields t = in.object("training");
    MetricTraining& tr = m.training;
    if (const json* v = t.find("iterations")) tr.iterations = t.count(*v, "training.iterations");
    if (const json* v = t.find("seconds")) tr.seconds = t.number(*v, "training.seconds");
    if (const json* v = t.find("seed")) tr.seed = t.count(*v, "training.seed");
    if (const json* v = t.find("nonzero")) tr.nonzero = t.count(*v, "training.nonzero");
    if (const json* v = t.find("tuples")) tr.tuples = t.count(*v, "training.tuples");
    t.flag("converged", tr.converged);
  }
  in.text("rig_fingerprint", m.rig_fingerprint);
  if (in.find("provenance") != nullptr) {
    detail::JsonFields p = in.object("provenance");
    p.text("observers", m.observers);
    p.text("software", m.software);
    p.text("face", m.face);
    p.text("protocol", m.protocol);
    p.text("created", m.created);
    if (const json* v = p.find("accuracy")) {
      if (!v->is_object()) p.fail("provenance.accuracy", "must be an object");
      for (const auto& [name, value] : v->items()) {
        m.accuracy.emplace_back(name, p.number(value, "provenance.accuracy." + name));
      }
    }
  }
  validate(m, file_name);
  insert_bend_features(m);
  return m;
}

LearnedMetric load_metric(const std::filesystem::path& path) {
  return parse_metric(read_file(path), path.string());
}

}  // namespace blendmetric
