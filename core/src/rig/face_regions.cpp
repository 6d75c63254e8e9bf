#include "blendmetric/rig/face_regions.h"

#include <algorithm>
#include <cmath>

namespace blendmetric {

const std::array<std::string, kNumRegionGroups>& region_group_names() {
  static const std::array<std::string, kNumRegionGroups> names = {"brow", "eye", "cheek",
                                                                  "nose", "jaw", "mouth"};
  return names;
}

int arkit_region_group(const std::string& name) {
  const auto& g = region_group_names();
  for (int k = 0; k < kNumRegionGroups; ++k) {
    const std::string& p = g[static_cast<size_t>(k)];
    // The prefix must end the word: "eyeBlink_L" and "eye_L" but not "eyebrowX" or "eyes".
    if (name.size() > p.size() && name.compare(0, p.size(), p) == 0) {
      const char next = name[p.size()];
      if ((next >= 'A' && next <= 'Z') || next == '_') return k;
    }
  }
  return -1;
}

std::vector<int> regions_from_motion(const Eigen::MatrixXd& fields,
                                     const std::vector<int>& field_group,
                                     const std::vector<int>& vertices, int num_vertices) {
  std::vector<int> out(static_cast<size_t>(num_vertices), -1);
  const size_t nv = vertices.size();
  if (nv == 0) return out;
  std::vector<double> best(nv, 0.0);
  std::vector<int> best_group(nv, -1);
  for (Eigen::Index f = 0; f < fields.cols(); ++f) {
    const int g = f < static_cast<Eigen::Index>(field_group.size())
                      ? field_group[static_cast<size_t>(f)]
                      : -1;
    if (g < 0) continue;
    for (size_t i = 0; i < nv; ++i) {
      const double m = fields.col(f).segment<3>(3 * vertices[i]).norm();
      if (m > best[i]) {
        best[i] = m;
        best_group[i] = g;
      }
    }
  }
  std::vector<double> sorted = best;
  const size_t q =
      std::min(nv - 1, static_cast<size_t>(std::floor(0.99 * static_cast<double>(nv - 1))));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(q), sorted.end());
  const double threshold = kRegionMotionShare * sorted[q];
  for (size_t i = 0; i < nv; ++i) {
    if (best[i] > 0 && best[i] >= threshold) out[static_cast<size_t>(vertices[i])] = best_group[i];
  }
  return out;
}

FaceRegions face_regions(const Rig& rig) {
  FaceRegions r;
  const int n = rig.num_vertices();
  // Surface vertices only (a seam duplicate takes its surface vertex's region below).
  std::vector<int> region = feature_vertices(rig);
  std::erase_if(region, [&](int v) { return surface_vertex_of(rig, v) != v; });
  if (static_cast<int>(rig.regions.size()) == n) {
    r.group = rig.regions;
    r.source = "rig";
  } else {
    // The targets' own deltas, not copies (a large rig's are tens of megabytes).
    std::vector<int> target_group(static_cast<size_t>(rig.num_targets()));
    bool any = false;
    for (int k = 0; k < rig.num_targets(); ++k) {
      const int g = arkit_region_group(rig.target_names[static_cast<size_t>(k)]);
      target_group[static_cast<size_t>(k)] = g;
      any = any || g >= 0;
    }
    if (any) {
      r.group = regions_from_motion(rig.deltas, target_group, region, n);
      r.source = "target names";
    } else {
      r.group.assign(static_cast<size_t>(n), -1);
      r.source = "none";
    }
  }
  // Only the feature region counts.
  std::vector<char> in(static_cast<size_t>(n), 0);
  for (int v : region) in[static_cast<size_t>(v)] = 1;
  for (int v = 0; v < n; ++v) {
    const int s = surface_vertex_of(rig, v);
    r.group[static_cast<size_t>(v)] =
        in[static_cast<size_t>(s)] ? r.group[static_cast<size_t>(s)] : -1;
  }
  double lo = 0, hi = 0;
  for (size_t i = 0; i < region.size(); ++i) {
    const double x = rig.neutral.vertices(region[i], 0);
    lo = i == 0 ? x : std::min(lo, x);
    hi = i == 0 ? x : std::max(hi, x);
  }
  const double mid = 0.5 * (lo + hi);
  r.side.resize(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v)
    r.side[static_cast<size_t>(v)] = rig.neutral.vertices(v, 0) > mid ? 1 : 0;
  return r;
}

}  // namespace blendmetric
