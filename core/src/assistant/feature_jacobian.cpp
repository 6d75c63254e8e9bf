#include "blendmetric/assistant/feature_jacobian.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace blendmetric {
namespace {

// [a]x, the matrix of the cross product a x (.).
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

bool uses_any(const AttributeMask& m, int first, int last) {
  for (int a = first; a <= last; ++a) {
    if (m[static_cast<size_t>(a)]) return true;
  }
  return false;
}

}  // namespace

FeatureJacobian::FeatureJacobian(FeatureExtractor& extractor) : fx_(extractor) {}

void FeatureJacobian::normal_derivatives(Eigen::MatrixXd* dn) {
  const Positions& x = fx_.last_normalized();
  const Triangles& tri = fx_.analyzer().triangles();
  const MeshTopology& topo = fx_.analyzer().topology();
  const Eigen::MatrixXd& deltas = fx_.region_deltas();
  const double scale = fx_.transform().scale;
  const auto& lm = fx_.landmark_local();
  const Eigen::Index n = deltas.cols();
  Eigen::Matrix<double, 3, Eigen::Dynamic> dN(3, n), dE1(3, n), dE2(3, n);
  for (size_t i = 0; i < lm.size(); ++i) {
    const int v = lm[i];
    Eigen::Vector3d N = Eigen::Vector3d::Zero();
    dN.setZero();
    for (int k = topo.vertex_triangle_offsets[v]; k < topo.vertex_triangle_offsets[v + 1]; ++k) {
      const int t = topo.vertex_triangles[k];
      const int a = tri(t, 0), b = tri(t, 1), c = tri(t, 2);
      const Eigen::Vector3d e1 = (x.row(b) - x.row(a)).transpose(),
                            e2 = (x.row(c) - x.row(a)).transpose();
      N += e1.cross(e2);
      dE1 = scale * (deltas.middleRows(3 * b, 3) - deltas.middleRows(3 * a, 3));
      dE2 = scale * (deltas.middleRows(3 * c, 3) - deltas.middleRows(3 * a, 3));
      dN.noalias() += cross_matrix(e1) * dE2 - cross_matrix(e2) * dE1;
    }
    const double len = N.norm();
    const Eigen::Index row = static_cast<Eigen::Index>(i);
    // A vertex whose weighted sum vanishes takes its neighbours' normal (vertex_normals'
    // fallback); that rare case is left with a zero derivative.
    if (!(len > 0) || !std::isfinite(len)) {
      for (int c = 0; c < 3; ++c) dn[c].row(row).setZero();
      continue;
    }
    const Eigen::Vector3d u = N / len;
    const Eigen::Matrix<double, 3, Eigen::Dynamic> d = (dN - u * (u.transpose() * dN)) / len;
    for (int c = 0; c < 3; ++c) dn[c].row(row) = d.row(c);
  }
}

const Eigen::MatrixXd& FeatureJacobian::compute(const Eigen::VectorXd& weights,
                                                const AttributeMask& attributes, double fd_step) {
  const Eigen::Index n = fx_.region_deltas().cols();
  if (weights.size() != n) throw std::invalid_argument("FeatureJacobian: wrong number of weights");
  jacobian_.setZero(kNumFeatures, n);
  if (n == 0) return jacobian_;
  const bool curvature = uses_any(attributes, kKMin, kKGauss), saliency = attributes[kSaliency];
  if ((curvature && !fx_.options().compute_curvature) ||
      (saliency && !fx_.options().compute_saliency)) {
    throw std::invalid_argument(
        "FeatureJacobian: the extractor does not compute an attribute asked for");
  }

  if (fx_.options().per_model_normalization) {
    // The unit box follows the expression, so nothing is linear: difference it all.
    const Eigen::VectorXd f0 = fx_.compute(weights);
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::VectorXd w = weights;
      w[k] += fd_step;
      jacobian_.col(k) = (fx_.compute(w) - f0).head(kNumFeatures) / fd_step;
    }
    fx_.compute(weights);
    for (int a = 0; a < kNumAttributes; ++a) {
      if (!attributes[static_cast<size_t>(a)])
        jacobian_.middleRows(kNumStatistics * a, kNumStatistics).setZero();
    }
    return jacobian_;
  }

  const auto& lm = fx_.landmark_local();
  const Eigen::Index nl = static_cast<Eigen::Index>(lm.size());
  const Eigen::MatrixXd& deltas = fx_.region_deltas();
  const double scale = fx_.transform().scale;
  for (auto& a : attribute_jacobian_) a.resize(nl, n);

  for (int c = 0; c < 3; ++c) {
    if (!attributes[static_cast<size_t>(kDispX + c)]) continue;
    for (Eigen::Index i = 0; i < nl; ++i)
      attribute_jacobian_[kDispX + c].row(i) = scale * deltas.row(3 * lm[i] + c);
  }
  if (uses_any(attributes, kNormalX, kNormalZ)) normal_derivatives(&attribute_jacobian_[kNormalX]);

  if (curvature || saliency) {
    SurfaceFieldOptions opt = fx_.surface_options();
    opt.compute_curvature = curvature;
    opt.compute_saliency = saliency;
    const Eigen::MatrixXd& base = fx_.last_attributes();
    const Positions& x = fx_.last_normalized();
    // One part per thread, each with its own field buffers, taking targets in turn (a
    // target's column is written by one part only, so the schedule does not matter). With
    // one part, the fields still use the extractor's threads inside.
    const TaskRunner& runner = fx_.runner();
    const int parts = static_cast<int>(std::min<Eigen::Index>(runner.threads(), n));
    while (static_cast<int>(fd_analyzers_.size()) < parts) {
      fd_analyzers_.push_back(std::make_unique<SurfaceAnalyzer>(
          fx_.analyzer().triangles(), static_cast<int>(fx_.region().size())));
    }
    moved_.resize(static_cast<size_t>(parts));
    std::atomic<Eigen::Index> next{0};
    auto part = [&](int p) {
      Positions& moved = moved_[static_cast<size_t>(p)];
      for (Eigen::Index k = next++; k < n; k = next++) {
        moved = x;
        Eigen::Map<Eigen::VectorXd>(moved.data(), moved.size()) +=
            (fd_step * scale) * deltas.col(k);
        const SurfaceFields& f = fd_analyzers_[static_cast<size_t>(p)]->compute(moved, opt);
        for (Eigen::Index i = 0; i < nl; ++i) {
          const int v = lm[i];
          const double moved_values[] = {f.curvature.k_min[v], f.curvature.k_max[v], f.k_mean[v],
                                         f.k_gauss[v], saliency ? f.saliency[v] : 0.0};
          for (int a = kKMin; a <= kSaliency; ++a) {
            attribute_jacobian_[a](i, k) = (moved_values[a - kKMin] - base(i, a)) / fd_step;
          }
        }
      }
    };
    if (parts > 1) {
      runner.run(parts, part);
    } else {
      part(0);
    }
  }

  const Eigen::MatrixXd& values = fx_.last_attributes();
  for (int a = 0; a < kNumAttributes; ++a) {
    if (!attributes[static_cast<size_t>(a)]) continue;
    describe_gradient(values.col(a).data(), static_cast<size_t>(nl), stats_, &index_scratch_);
    const std::vector<double>* g[] = {&stats_.mean, &stats_.variance, &stats_.skewness,
                                      &stats_.kurtosis, &stats_.median};
    for (int s = 0; s < kNumStatistics; ++s) {
      const Eigen::Map<const Eigen::VectorXd> gs(g[s]->data(), nl);
      jacobian_.row(kNumStatistics * a + s).noalias() = gs.transpose() * attribute_jacobian_[a];
    }
  }
  return jacobian_;
}

}  // namespace blendmetric
