#include "blendmetric/features/feature_ranges_io.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "../io/json_fields.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/read_file.h"

namespace blendmetric {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "blendmetric-feature-ranges";

void validate(const FeatureRanges& r, const std::string& source) {
  const auto n = static_cast<Eigen::Index>(r.names.size());
  if (r.min.size() != n || r.max.size() != n)
    detail::fail_field(source, "features", "min, max and names differ in length");
  for (Eigen::Index j = 0; j < n; ++j) {
    const std::string at = "features[" + std::to_string(j) + "]";
    if (r.names[static_cast<size_t>(j)].empty())
      detail::fail_field(source, at + ".name", "must not be empty");
    if (!std::isfinite(r.min[j]) || !std::isfinite(r.max[j]))
      detail::fail_field(source, at, "must be finite");
    if (r.min[j] > r.max[j]) detail::fail_field(source, at, "min is greater than max");
  }
}

}  // namespace

void save_feature_ranges(const FeatureRanges& r, const std::filesystem::path& path) {
  validate(r, path.string());
  json features = json::array();
  for (size_t j = 0; j < r.names.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    features.push_back({{"name", r.names[j]}, {"min", r.min[i]}, {"max", r.max[i]}});
  }
  json j = {{"format", kFormat}, {"version", 1}};
  if (r.scaling == FeatureScaling::kRigSpan) j["scaling"] = "rig-span";
  j["features"] = features;
  const std::string text = j.dump(2) + "\n";
  write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

FeatureRanges parse_feature_ranges(const std::string& text, const std::string& source) {
  const json j = detail::parse_json(text, source);
  detail::JsonFields in(j, source);
  if (in.text(in.require("format"), "format") != kFormat)
    in.fail("format", std::string("must be \"") + kFormat + "\"");
  int version = 0;
  in.require("version");
  in.integer("version", version, 1, 1);
  FeatureRanges r;
  std::string scaling = "min-max";
  in.text("scaling", scaling);
  if (scaling == "rig-span") {
    r.scaling = FeatureScaling::kRigSpan;
  } else if (scaling != "min-max") {
    in.fail("scaling", "must be \"min-max\" or \"rig-span\"");
  }
  const json& features = in.require("features");
  if (!features.is_array()) in.fail("features", "must be an array of {name, min, max}");
  r.min.resize(static_cast<Eigen::Index>(features.size()));
  r.max.resize(r.min.size());
  for (size_t k = 0; k < features.size(); ++k) {
    detail::JsonFields f(features[k], source, "features[" + std::to_string(k) + "]");
    const auto i = static_cast<Eigen::Index>(k);
    r.names.push_back(f.text(f.require("name"), f.path("name")));
    r.min[i] = f.number(f.require("min"), f.path("min"));
    r.max[i] = f.number(f.require("max"), f.path("max"));
    f.finish();
  }
  in.finish();
  validate(r, source);
  return r;
}

FeatureRanges load_feature_ranges(const std::filesystem::path& path) {
  return parse_feature_ranges(read_file(path), path.string());
}

}  // namespace blendmetric
