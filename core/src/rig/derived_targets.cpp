#include "blendmetric/rig/derived_targets.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../io/json_fields.h"
#include "blendmetric/io/embedded_assets.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/rig/arkit_names.h"

namespace blendmetric {
using nlohmann::json;

static DerivedTargetPreset parse_preset_unchecked(const std::string& text,
                                                  const std::string& source) {
  const json j = detail::parse_json(text, source);
  if (!j.is_object() || j.value("format", "") != "blendmetric-derived-targets") {
    detail::fail_field(source, "format", "must be \"blendmetric-derived-targets\"");
  }
  DerivedTargetPreset p;
  p.name = j.value("name", source);
  if (j.contains("constraint")) {
    if (!j["constraint"].is_string()) detail::fail_field(source, "constraint", "must be a string");
    p.constraint =
        parse_constraint(j["constraint"].get<std::string>(), source + ": field 'constraint'");
  }
  if (!j.contains("targets") || !j["targets"].is_array() || j["targets"].empty()) {
    detail::fail_field(source, "targets", "must be a non-empty array");
  }
  for (size_t k = 0; k < j["targets"].size(); ++k) {
    const json& t = j["targets"][k];
    const std::string field = "targets[" + std::to_string(k) + "]";
    if (!t.is_object() || !t.contains("name") || !t["name"].is_string() || !t.contains("mix") ||
        !t["mix"].is_object() || t["mix"].empty()) {
      detail::fail_field(source, field, "must be {\"name\": ..., \"mix\": {...}}");
    }
    std::vector<std::pair<std::string, double>> mix;
    for (const auto& [name, c] : t["mix"].items()) {
      if (!c.is_number() || !std::isfinite(c.get<double>())) {
        detail::fail_field(source, field + ".mix." + name, "must be a finite number");
      }
      mix.emplace_back(name, c.get<double>());
    }
    p.target_names.push_back(t["name"].get<std::string>());
    p.mix.push_back(std::move(mix));
  }
  return p;
}

DerivedTargetPreset parse_derived_preset(const std::string& text, const std::string& source) {
  try {
    return parse_preset_unchecked(text, source);
  } catch (const json::exception& e) {
    throw InputError(source, 0, std::string("invalid field: ") + e.what());
  }
}

DerivedTargetPreset load_derived_preset(const std::string& name_or_path) {
  if (const std::string* text = find_embedded_asset("presets/" + name_or_path + ".json")) {
    return parse_derived_preset(*text, name_or_path);
  }
  if (!std::filesystem::is_regular_file(name_or_path)) {
    throw InputError(name_or_path, 0, "no such preset file (shipped presets: facs-emotions)");
  }
  return parse_derived_preset(read_file(name_or_path), name_or_path);
}

Rig derive_targets(const Rig& base, const DerivedTargetPreset& preset) {
  Eigen::MatrixXd mix = Eigen::MatrixXd::Zero(
      base.num_targets(), static_cast<Eigen::Index>(preset.target_names.size()));
  std::vector<char> used(static_cast<size_t>(base.num_targets()), 0);
  for (size_t k = 0; k < preset.mix.size(); ++k) {
    for (const auto& [name, c] : preset.mix[k]) {
      // By name, or by ARKit shape under the rig's own spelling (arkit_names.h).
      const auto targets = resolve_arkit_target(base, name);
      if (targets.empty()) {
        throw InputError(preset.name, 0,
                         "target '" + preset.target_names[k] + "' mixes '" + name +
                             "', which rig '" + base.name + "' does not have");
      }
      for (const auto& [i, share] : targets) {
        mix(i, static_cast<Eigen::Index>(k)) += share * c;
        used[static_cast<size_t>(i)] = 1;
      }
    }
  }
  Rig rig;
  rig.name = base.name + "+" + preset.name;
  rig.neutral = base.neutral;
  rig.target_names = preset.target_names;
  rig.deltas = base.deltas * mix;
  rig.constraint = preset.constraint;
  rig.feature_region = base.feature_region;
  rig.landmarks = base.landmarks;
  rig.regions = base.regions;
  rig.surface_vertex = base.surface_vertex;
  rig.notes = base.notes;
  std::string list;
  int count = 0;
  for (int i = 0; i < base.num_targets(); ++i) {
    if (!used[static_cast<size_t>(i)]) continue;
    list += (list.empty() ? "" : ", ") + base.target_names[static_cast<size_t>(i)];
    ++count;
  }
  rig.notes.push_back("derived '" + preset.name + "' from " + std::to_string(count) + " of " +
                      std::to_string(base.num_targets()) + " targets: " + list);
  return rig;
}

}  // namespace blendmetric
