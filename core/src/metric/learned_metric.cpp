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
// `where` prefixes the fields of a nested metric ("other_meshes").
void validate(const LearnedMetric& m, const std::string& source, const std::string& where = "") {
  auto fail = [&](const std::string& field, const std::string& what) {
    detail::fail_field(source, where.empty() ? field : where + "." + field, what);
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
  if (m.other_meshes && m.mesh_fingerprint.empty())
    fail("mesh_fingerprint", "must be given with other_meshes");
  if (!m.other_meshes && !m.mesh_fingerprint.empty())
    fail("other_meshes", "must be given with mesh_fingerprint");
  if (m.other_meshes) {
    if (!where.empty()) fail("other_meshes", "a metric for other meshes has none of its own");
    validate(*m.other_meshes, source, "other_meshes");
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

namespace {

json metric_json(const LearnedMetric& m) {
  const MetricTraining& t = m.training;
  const int version = m.other_meshes ? 3 : m.ranges.scaling == FeatureScaling::kRigSpan ? 2 : 1;
  json j = {
      {"format", kFormat},
      {"version", version},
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
  if (m.other_meshes) {
    j["mesh_fingerprint"] = m.mesh_fingerprint;
    j["other_meshes"] = metric_json(*m.other_meshes);
  }
  return j;
}

}  // namespace

void save_metric(const LearnedMetric& m, const std::filesystem::path& path) {
  validate(m, path.string());
  // dump() writes doubles with the shortest representation that reads back exactly.
  const std::string text = metric_json(m).dump(2) + "\n";
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

namespace {

// One metric object; `where` is its path in the document ("" at the top, "other_meshes"
// for the nested one), so every error names the field as the file spells it.
LearnedMetric parse_metric_object(const json& j, const std::string& file_name,
                                  const std::string& where) {
  detail::JsonFields in(j, file_name, where);
  if (in.text(in.require("format"), in.path("format")) != kFormat) {
    in.fail(in.path("format"), std::string("must be \"") + kFormat + "\"");
  }
  const json& version = in.require("version");
  if (!version.is_number_integer()) in.fail(in.path("version"), "must be an integer");
  if (version.get<long long>() < 1 || version.get<long long>() > kMetricFormatVersion) {
    in.fail(in.path("version"), "unsupported version " + version.dump() +
                                    " (this build reads 1 to " +
                                    std::to_string(kMetricFormatVersion) + ")");
  }

  LearnedMetric m;
  const std::string names = in.path("feature_names");
  m.feature_names = in.texts(in.require("feature_names"), names);
  if (m.feature_names.empty()) in.fail(names, "must not be empty");
  const size_t f = m.feature_names.size();
  if (!in.require("ranges").is_object())
    in.fail(in.path("ranges"), "must be an object with 'min' and 'max'");
  detail::JsonFields ranges = in.object("ranges");
  m.ranges.names = m.feature_names;
  m.ranges.min = in.numbers(ranges.require("min"), f, ranges.path("min"), names);
  m.ranges.max = in.numbers(ranges.require("max"), f, ranges.path("max"), names);
  m.weights = in.numbers(in.require("weights"), f, in.path("weights"), names);
  if (const json* v = in.find("scaling")) {
    const std::string sc = in.text(*v, in.path("scaling"));
    if (sc == "rig-span") {
      m.ranges.scaling = FeatureScaling::kRigSpan;
    } else if (sc != "min-max") {
      in.fail(in.path("scaling"), "must be \"min-max\" or \"rig-span\"");
    }
  }
  m.lambda = in.number(in.require("lambda"), in.path("lambda"));

  if (const json* v = in.find("objective"))
    m.training.objective = in.number(*v, in.path("objective"));
  if (in.find("training") != nullptr) {
    detail::JsonFields t = in.object("training");
    MetricTraining& tr = m.training;
    if (const json* v = t.find("iterations")) tr.iterations = t.count(*v, t.path("iterations"));
    if (const json* v = t.find("seconds")) tr.seconds = t.number(*v, t.path("seconds"));
    if (const json* v = t.find("seed")) tr.seed = t.count(*v, t.path("seed"));
    if (const json* v = t.find("nonzero")) tr.nonzero = t.count(*v, t.path("nonzero"));
    if (const json* v = t.find("tuples")) tr.tuples = t.count(*v, t.path("tuples"));
    t.flag("converged", tr.converged);
  }
  in.text("rig_fingerprint", m.rig_fingerprint);
  in.text("mesh_fingerprint", m.mesh_fingerprint);
  if (in.find("provenance") != nullptr) {
    detail::JsonFields p = in.object("provenance");
    p.text("observers", m.observers);
    p.text("software", m.software);
    p.text("face", m.face);
    p.text("protocol", m.protocol);
    p.text("created", m.created);
    if (const json* v = p.find("accuracy")) {
      if (!v->is_object()) p.fail(p.path("accuracy"), "must be an object");
      for (const auto& [name, value] : v->items()) {
        m.accuracy.emplace_back(name, p.number(value, p.path("accuracy") + "." + name));
      }
    }
  }
  if (const json* v = in.find("other_meshes")) {
    if (!where.empty())
      in.fail(in.path("other_meshes"), "a metric for other meshes has none of its own");
    if (version.get<long long>() < 3) in.fail(in.path("other_meshes"), "needs version 3 or later");
    m.other_meshes = std::make_shared<const LearnedMetric>(
        parse_metric_object(*v, file_name, in.path("other_meshes")));
  }
  validate(m, file_name, where);
  insert_bend_features(m);
  return m;
}

}  // namespace

LearnedMetric parse_metric(const std::string& text, const std::string& file_name) {
  return parse_metric_object(detail::parse_json(text, file_name), file_name, "");
}

LearnedMetric load_metric(const std::filesystem::path& path) {
  return parse_metric(read_file(path), path.string());
}

}  // namespace blendmetric
