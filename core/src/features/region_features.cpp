#include "blendmetric/features/region_features.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>

namespace blendmetric {
namespace {

const char* const kSides[] = {"minus_x", "plus_x"};
const char* const kAxes[] = {"out", "up", "fwd"};

const std::string& shape_group_name(int s) {
  static const std::string face = "face";
  return s < kNumRegionGroups ? region_group_names()[static_cast<size_t>(s)] : face;
}

// Median over the columns of `d` (3R x n) of their RMS per vertex; 1 when that is not
// a positive number.
double median_rms(const Eigen::MatrixXd& d) {
  const Eigen::Index n = d.cols(), nr = d.rows() / 3;
  if (n == 0 || nr == 0) return 1;
  std::vector<double> rms(static_cast<size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k)
    rms[static_cast<size_t>(k)] = d.col(k).norm() / std::sqrt(static_cast<double>(nr));
  std::nth_element(rms.begin(), rms.begin() + n / 2, rms.end());
  const double median = rms[static_cast<size_t>(n / 2)];
  return median > 0 && std::isfinite(median) ? median : 1;
}

}  // namespace

const std::vector<std::string>& region_feature_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    auto modes = [&](const char* field) {
      for (int s = 0; s < kNumRegionShapes; ++s) {
        for (int k = 1; k <= kRegionModes; ++k)
          n.push_back("region." + shape_group_name(s) + "." + field + "." + std::to_string(k));
      }
    };
    modes("shape");
    for (const std::string& g : region_group_names()) {
      for (const char* side : kSides) {
        for (const char* a : kAxes) n.push_back("region." + g + "." + side + "." + a);
      }
    }
    modes("bend");
    return n;
  }();
  return names;
}

bool is_region_feature(const std::string& name) { return name.rfind("region.", 0) == 0; }

std::string region_feature_group(const std::string& name) {
  if (!is_region_feature(name)) return name;
  for (const char* field : {".shape.", ".bend."}) {
    const size_t at = name.find(field);
    if (at != std::string::npos) return name.substr(0, at + std::strlen(field) - 1);
  }
  for (const char* side : kSides) {
    const std::string s = std::string(".") + side + ".";
    const size_t at = name.find(s);
    if (at != std::string::npos) return name.substr(0, at) + name.substr(at + s.size() - 1);
  }
  return name;
}

RegionFeatures::RegionFeatures(const Rig& rig, const std::vector<int>& region, double unit_scale,
                               const MeshTopology& topology)
    : regions_(face_regions(rig)) {
  const int n = rig.num_targets();
  const Eigen::Index nr = static_cast<Eigen::Index>(region.size());
  // Unit-box deltas of the region, 3R x n.
  Eigen::MatrixXd d(3 * nr, n);
  for (Eigen::Index i = 0; i < nr; ++i)
    d.middleRows(3 * i, 3) = rig.deltas.middleRows(3 * region[i], 3) * unit_scale;
  span_scale_ = median_rms(d);
  // The Laplacian's rows from the region's edges (a vertex without edges gets L d = 0).
  const auto& offsets = topology.vertex_edge_offsets;
  const Eigen::Index covered = offsets.empty() ? 0 : static_cast<Eigen::Index>(offsets.size()) - 1;
  neighbour_offsets_.assign(static_cast<size_t>(nr) + 1, 0);
  for (Eigen::Index i = 0; i < nr; ++i) {
    if (i < covered) {
      for (int e = offsets[static_cast<size_t>(i)]; e < offsets[static_cast<size_t>(i) + 1]; ++e) {
        const auto& ab =
            topology.edges[static_cast<size_t>(topology.vertex_edges[static_cast<size_t>(e)])];
        neighbours_.push_back(ab[0] == i ? ab[1] : ab[0]);
      }
    }
    neighbour_offsets_[static_cast<size_t>(i) + 1] = static_cast<int>(neighbours_.size());
  }
  Eigen::MatrixXd ld(3 * nr, n);  // L d, 3R x n
  Positions delta(nr, 3);
  for (int k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < nr; ++i) delta.row(i) = d.col(k).segment<3>(3 * i).transpose();
    laplacian(delta);
    for (Eigen::Index i = 0; i < nr; ++i)
      ld.col(k).segment<3>(3 * i) = laplacian_.row(i).transpose();
  }
  bend_scale_ = median_rms(ld);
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
  // Principal directions of each region's field over the rig's targets, scaled so that
  // the squared differences of the modes sum to the region's mean squared field distance.
  Eigen::MatrixXd gathered, gram;
  auto modes = [&](const Eigen::MatrixXd& field, double scale, std::vector<Part>& parts) {
    parts.assign(kNumRegionShapes, {});
    for (int s = 0; s < kNumRegionShapes; ++s) {
      Part& p = parts[static_cast<size_t>(s)];
      if (members[static_cast<size_t>(s)].size() < 3 || n == 0) continue;
      p.local = members[static_cast<size_t>(s)];
      const Eigen::Index m = static_cast<Eigen::Index>(p.local.size());
      // The whole face's part is the field itself; a region's rows are gathered.
      const bool whole = m == nr;
      if (!whole) {
        gathered.resize(3 * m, n);
        for (Eigen::Index i = 0; i < m; ++i)
          gathered.middleRows(3 * i, 3) = field.middleRows(3 * p.local[static_cast<size_t>(i)], 3);
      }
      const Eigen::MatrixXd& a = whole ? field : gathered;
      // From the n x n Gram matrix (n is small, 3m is not); its lower half is all the
      // solver reads.
      gram.setZero(n, n);
      gram.selfadjointView<Eigen::Lower>().rankUpdate(a.transpose());
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(gram);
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
      const double norm = std::sqrt(static_cast<double>(m)) * scale;
      for (size_t k = 0; k < cols.size(); ++k)
        p.basis.col(static_cast<Eigen::Index>(k)) = cols[k] / norm;
    }
  };
  modes(d, span_scale_, shapes_);
  modes(ld, bend_scale_, bends_);
  // The features are linear in the displacement, so their Jacobian is the features of
  // each target's delta.
  jacobian_.setZero(kNumRegionFeatures, n);
  Positions disp(nr, 3);
  for (int k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < nr; ++i) disp.row(i) = d.col(k).segment<3>(3 * i).transpose();
    compute(disp, jacobian_.col(k).data());
  }
}

void RegionFeatures::laplacian(const Positions& field) const {
  laplacian_.resize(field.rows(), 3);
  for (Eigen::Index i = 0; i < field.rows(); ++i) {
    const int b = neighbour_offsets_[static_cast<size_t>(i)],
              e = neighbour_offsets_[static_cast<size_t>(i) + 1];
    Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
    for (int k = b; k < e; ++k) mean += field.row(neighbours_[static_cast<size_t>(k)]);
    laplacian_.row(i) =
        e > b ? Eigen::RowVector3d(field.row(i) - mean / (e - b)) : Eigen::RowVector3d::Zero();
  }
}

void RegionFeatures::project(const std::vector<Part>& parts, const Positions& field,
                             double* out) const {
  for (const Part& p : parts) {
    if (p.local.empty()) {
      std::fill(out, out + kRegionModes, 0.0);
      out += kRegionModes;
      continue;
    }
    scratch_.resize(3 * static_cast<Eigen::Index>(p.local.size()));
    for (size_t i = 0; i < p.local.size(); ++i)
      scratch_.segment<3>(3 * static_cast<Eigen::Index>(i)) = field.row(p.local[i]).transpose();
    Eigen::Map<Eigen::Matrix<double, kRegionModes, 1>>(out).noalias() =
        p.basis.transpose() * scratch_;
    out += kRegionModes;
  }
}

void RegionFeatures::compute(const Positions& displacement, double* out) const {
  project(shapes_, displacement, out);
  int j = kNumRegionShapeFeatures;
  for (size_t h = 0; h < halves_.size(); ++h) {
    Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
    for (int i : halves_[h]) mean += displacement.row(i);
    if (!halves_[h].empty()) mean /= static_cast<double>(halves_[h].size()) * span_scale_;
    const double outward = h % 2 == 1 ? 1.0 : -1.0;  // plus_x halves move out along +x
    out[j++] = outward * mean[0];
    out[j++] = mean[1];
    out[j++] = mean[2];
  }
  laplacian(displacement);
  project(bends_, laplacian_, out + j);
}

}  // namespace blendmetric
