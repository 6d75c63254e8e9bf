#include "blendmetric/features/region_features.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace blendmetric {
namespace {

const char* const kSides[] = {"minus_x", "plus_x"};
const char* const kAxes[] = {"out", "up", "fwd"};

}  // namespace

const std::vector<std::string>& region_feature_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (int s = 0; s < kNumRegionShapes; ++s) {
      const std::string g =
          s < kNumRegionGroups ? region_group_names()[static_cast<size_t>(s)] : "face";
      for (int k = 1; k <= kRegionModes; ++k)
        n.push_back("region." + g + ".shape." + std::to_string(k));
    }
    for (const std::string& g : region_group_names()) {
      for (const char* side : kSides) {
        for (const char* a : kAxes) n.push_back("region." + g + "." + side + "." + a);
      }
    }
    return n;
  }();
  return names;
}

bool is_region_feature(const std::string& name) { return name.rfind("region.", 0) == 0; }

std::string region_feature_group(const std::string& name) {
  if (!is_region_feature(name)) return name;
  const size_t shape = name.find(".shape.");
  if (shape != std::string::npos) return name.substr(0, shape + 6);
  for (const char* side : kSides) {
    const std::string s = std::string(".") + side + ".";
    const size_t at = name.find(s);
    if (at != std::string::npos) return name.substr(0, at) + name.substr(at + s.size() - 1);
  }
  return name;
}

RegionFeatures::RegionFeatures(const Rig& rig, const std::vector<int>& region, double unit_scale)
    : regions_(face_regions(rig)) {
  const int n = rig.num_targets();
  const Eigen::Index nr = static_cast<Eigen::Index>(region.size());
  // Unit-box deltas of the region, 3R x n.
  Eigen::MatrixXd d(3 * nr, n);
  for (Eigen::Index i = 0; i < nr; ++i)
    d.middleRows(3 * i, 3) = rig.deltas.middleRows(3 * region[i], 3) * unit_scale;
  if (n > 0 && nr > 0) {
    std::vector<double> rms(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k)
      rms[static_cast<size_t>(k)] = d.col(k).norm() / std::sqrt(static_cast<double>(nr));
    std::nth_element(rms.begin(), rms.begin() + n / 2, rms.end());
    const double median = rms[static_cast<size_t>(n / 2)];
    if (median > 0 && std::isfinite(median)) span_scale_ = median;
  }
  std::vector<std::vector<int>> members(kNumRegionShapes);
  halves_.assign(2 * kNumRegionGroups, {});
  for (Eigen::Index i = 0; i < nr; ++i) {
    const int v = region[i];
    members[kNumRegionGroups].push_back(static_cast<int>(i));
    const int g = regions_.group[static_cast<size_t>(v)];
    if (g < 0) continue;
    members[static_cast<size_t>(g)].push_back(static_cast<int>(i));
    halves_[static_cast<size_t>(2 * g + regions_.side[static_cast<size_t>(v)])].push_back(
        static_cast<int>(i));
  }
  for (auto& h : halves_) {
    if (h.size() < 3) h.clear();
  }
  shapes_.resize(kNumRegionShapes);
  for (int s = 0; s < kNumRegionShapes; ++s) {
    Part& p = shapes_[static_cast<size_t>(s)];
    if (members[static_cast<size_t>(s)].size() < 3 || n == 0) continue;
    p.local = members[static_cast<size_t>(s)];
    const Eigen::Index m = static_cast<Eigen::Index>(p.local.size());
    Eigen::MatrixXd a(3 * m, n);
    for (Eigen::Index i = 0; i < m; ++i)
      a.middleRows(3 * i, 3) = d.middleRows(3 * p.local[static_cast<size_t>(i)], 3);
    // Principal directions from the n x n Gram matrix (n is small, 3m is not).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a.transpose() * a);
    const Eigen::VectorXd ev = es.eigenvalues();  // ascending
    const double top = ev.size() ? ev[ev.size() - 1] : 0;
    std::vector<Eigen::VectorXd> cols;
    for (Eigen::Index k = ev.size() - 1; k >= 0 && static_cast<int>(cols.size()) < kRegionModes;
         --k) {
      if (!(ev[k] > 1e-20 * top) || top <= 0) break;
      Eigen::VectorXd u = a * es.eigenvectors().col(k) / std::sqrt(ev[k]);
      Eigen::Index big;
      u.cwiseAbs().maxCoeff(&big);
      if (u[big] < 0) u = -u;  // a fixed sign, so the features are reproducible
      cols.push_back(u);
    }
    p.basis.setZero(3 * m, kRegionModes);
    const double norm = std::sqrt(static_cast<double>(m)) * span_scale_;
    for (size_t k = 0; k < cols.size(); ++k)
      p.basis.col(static_cast<Eigen::Index>(k)) = cols[k] / norm;
  }
  // The features are linear in the displacement, so their Jacobian is the features of
  // each target's delta.
  jacobian_.setZero(kNumRegionFeatures, n);
  Positions disp(nr, 3);
  for (int k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < nr; ++i) disp.row(i) = d.col(k).segment<3>(3 * i).transpose();
    compute(disp, jacobian_.col(k).data());
  }
}

void RegionFeatures::compute(const Positions& displacement, double* out) const {
  int j = 0;
  for (const Part& p : shapes_) {
    if (p.local.empty()) {
      for (int k = 0; k < kRegionModes; ++k) out[j++] = 0;
      continue;
    }
    scratch_.resize(3 * static_cast<Eigen::Index>(p.local.size()));
    for (size_t i = 0; i < p.local.size(); ++i) {
      scratch_.segment<3>(3 * static_cast<Eigen::Index>(i)) =
          displacement.row(p.local[i]).transpose();
    }
    Eigen::Map<Eigen::Matrix<double, kRegionModes, 1>>(out + j).noalias() =
        p.basis.transpose() * scratch_;
    j += kRegionModes;
  }
  for (size_t h = 0; h < halves_.size(); ++h) {
    Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
    for (int i : halves_[h]) mean += displacement.row(i);
    if (!halves_[h].empty()) mean /= static_cast<double>(halves_[h].size()) * span_scale_;
    const double outward = h % 2 == 1 ? 1.0 : -1.0;  // plus_x halves move out along +x
    out[j++] = outward * mean[0];
    out[j++] = mean[1];
    out[j++] = mean[2];
  }
}

}  // namespace blendmetric
