#include "rig_description.h"

#include <algorithm>

#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/face_regions.h"

namespace blendmetric::detail {
using nlohmann::json;

namespace {

// Sorted indices as inclusive [first, last] runs, the compact form of rig.json.
json as_ranges(const std::vector<int>& sorted) {
  json out = json::array();
  for (size_t i = 0; i < sorted.size();) {
    size_t j = i;
    while (j + 1 < sorted.size() && sorted[j + 1] == sorted[j] + 1) ++j;
    out.push_back({sorted[i], sorted[j]});
    i = j + 1;
  }
  return out;
}

}  // namespace

std::vector<int> vertex_set_from_json(const json& j, int num_vertices, const std::string& field) {
  std::vector<int> out;
  if (!j.is_array()) throw InputError(field + ": expected an array");
  for (const auto& item : j) {
    long a = 0, b = 0;
    if (item.is_array() && item.size() == 2 && item[0].is_number_integer() &&
        item[1].is_number_integer()) {
      a = item[0].get<long>();
      b = item[1].get<long>();
    } else if (item.is_number_integer()) {
      a = b = item.get<long>();
    } else {
      throw InputError(field + ": entries must be vertex indices or [first, last] ranges");
    }
    if (a < 0 || b < a || b >= num_vertices) {
      throw InputError(field + ": range [" + std::to_string(a) + ", " + std::to_string(b) +
                       "] outside the mesh's " + std::to_string(num_vertices) + " vertices");
    }
    for (long i = a; i <= b; ++i) out.push_back(static_cast<int>(i));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

json rig_description(const Rig& rig) {
  json j = json::object();
  j["constraint"] = to_string(rig.constraint);
  if (!rig.feature_region.empty()) j["feature_region"] = as_ranges(rig.feature_region);
  if (!rig.landmarks.empty()) j["landmarks"] = as_ranges(rig.landmarks);
  if (!rig.regions.empty()) {
    json regions = json::object();
    for (int g = 0; g < kNumRegionGroups; ++g) {
      std::vector<int> members;
      for (int v = 0; v < static_cast<int>(rig.regions.size()); ++v) {
        if (rig.regions[static_cast<size_t>(v)] == g) members.push_back(v);
      }
      if (!members.empty())
        regions[region_group_names()[static_cast<size_t>(g)]] = as_ranges(members);
    }
    j["regions"] = regions;
  }
  return j;
}

void apply_rig_description(const json& j, Rig& rig) {
  if (j.contains("constraint")) {
    if (!j["constraint"].is_string()) throw InputError("field 'constraint': must be a string");
    rig.constraint = parse_constraint(j["constraint"].get<std::string>(), "field 'constraint'");
  }
  if (j.contains("feature_region")) {
    rig.feature_region =
        vertex_set_from_json(j["feature_region"], rig.num_vertices(), "field 'feature_region'");
  }
  if (j.contains("landmarks")) {
    rig.landmarks = vertex_set_from_json(j["landmarks"], rig.num_vertices(), "field 'landmarks'");
  }
  if (j.contains("regions")) {
    // {"brow": [[first, last], ...], "mouth": ...}: the rig's own face regions.
    if (!j["regions"].is_object())
      throw InputError("field 'regions': must be an object of region: vertices");
    rig.regions.assign(static_cast<size_t>(rig.num_vertices()), -1);
    const auto& names = region_group_names();
    for (const auto& [name, vertices] : j["regions"].items()) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) {
        throw InputError("field 'regions': unknown region '" + name +
                         "' (brow, eye, cheek, nose, jaw, mouth)");
      }
      for (int v :
           vertex_set_from_json(vertices, rig.num_vertices(), "field 'regions." + name + "'")) {
        rig.regions[static_cast<size_t>(v)] = static_cast<int>(it - names.begin());
      }
    }
  }
}

}  // namespace blendmetric::detail
