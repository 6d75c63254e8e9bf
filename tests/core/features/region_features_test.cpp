// Region features on a hand-made rig, against values computed here independently: the
// modes of a region sum to its mean squared vertex distance (the bends: to its mean
// squared Laplacian-coordinate distance), the half means are the means of the
// displacement, and the span and bend scales are the median target RMS.
#include "blendmetric/features/region_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/features/rig_span.h"
#include "blendmetric/rig/sample_face.h"

namespace blendmetric {
namespace {

// A flat 8 x 8 grid in the unit square (so the unit box is the identity up to centring),
// x from 0 to 1. Targets: "browUp_L" lifts the top rows on the x > 0.5 side, "jawOpen"
// moves the bottom rows down and forward, "jawLeft" moves them along +x.
Rig grid_face() {
  Rig rig;
  const int n = 8;
  rig.neutral.vertices.resize(n * n, 3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j)
      rig.neutral.vertices.row(i * n + j) << j / (n - 1.0), i / (n - 1.0), 0;
  }
  std::vector<Eigen::Vector3i> tris;
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j;
      tris.emplace_back(a, a + 1, a + n + 1);
      tris.emplace_back(a, a + n + 1, a + n);
    }
  }
  rig.neutral.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t)
    rig.neutral.triangles.row(static_cast<Eigen::Index>(t)) = tris[t].transpose();
  auto target = [&](const char* name, auto move) {
    Positions p = rig.neutral.vertices;
    for (Eigen::Index v = 0; v < p.rows(); ++v) move(p.row(v));
    add_target(rig, name, p);
  };
  target("browUp_L", [](auto r) {
    if (r[1] > 0.8 && r[0] > 0.5) r[1] += 0.05 * r[0];
  });
  target("jawOpen", [](auto r) {
    if (r[1] < 0.3) {
      r[1] -= 0.1 * (0.3 - r[1]);
      r[2] += 0.02;
    }
  });
  target("jawLeft", [](auto r) {
    if (r[1] < 0.3) r[0] += 0.03;
  });
  return rig;
}

int index_of(const std::string& name) {
  const auto& n = region_feature_names();
  return static_cast<int>(std::find(n.begin(), n.end(), name) - n.begin());
}

// L d with L the uniform graph Laplacian of the grid's triangles, built here from the
// triangle list: d_i minus the mean of d over the vertices sharing an edge with i.
Positions uniform_laplacian(const Rig& rig, const Positions& d) {
  std::vector<std::set<int>> nb(static_cast<size_t>(rig.num_vertices()));
  for (Eigen::Index t = 0; t < rig.neutral.triangles.rows(); ++t) {
    for (int a = 0; a < 3; ++a) {
      const int u = rig.neutral.triangles(t, a), v = rig.neutral.triangles(t, (a + 1) % 3);
      nb[static_cast<size_t>(u)].insert(v);
      nb[static_cast<size_t>(v)].insert(u);
    }
  }
  Positions l = d;
  for (int i = 0; i < rig.num_vertices(); ++i) {
    Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
    for (int j : nb[static_cast<size_t>(i)]) mean += d.row(j);
    l.row(i) -= mean / static_cast<double>(nb[static_cast<size_t>(i)].size());
  }
  return l;
}

// For the region and the whole face: the squared differences of the modes of `kind`
// ("shape" or "bend") between fa and fb equal the mean over the region's vertices of
// |diff|^2 / scale^2 (0 for a region of fewer than 3 vertices).
void expect_modes_give_region_means(const Eigen::VectorXd& fa, const Eigen::VectorXd& fb,
                                    const std::string& kind, const Positions& diff,
                                    const FaceRegions& regions, double scale) {
  const auto& groups = region_group_names();
  for (int g = 0; g <= kNumRegionGroups; ++g) {
    double sum = 0;
    int count = 0;
    for (Eigen::Index v = 0; v < diff.rows(); ++v) {
      if (g < kNumRegionGroups && regions.group[static_cast<size_t>(v)] != g) continue;
      sum += diff.row(v).squaredNorm();
      ++count;
    }
    const std::string name = g < kNumRegionGroups ? groups[static_cast<size_t>(g)] : "face";
    const int first = kNumFeatures + index_of("region." + name + "." + kind + ".1");
    const double modes =
        (fa.segment(first, kRegionModes) - fb.segment(first, kRegionModes)).squaredNorm();
    const double expected = count >= 3 ? sum / count / (scale * scale) : 0.0;
    EXPECT_NEAR(modes, expected, 1e-9 * (1 + expected)) << kind << " " << name;
  }
}

TEST(RegionFeatures, NamesAndGroups) {
  EXPECT_EQ(static_cast<int>(region_feature_names().size()), kNumRegionFeatures);
  EXPECT_EQ(region_feature_group("region.mouth.shape.7"), "region.mouth.shape");
  EXPECT_EQ(region_feature_group("region.brow.minus_x.up"), "region.brow.up");
  EXPECT_EQ(region_feature_group("region.brow.plus_x.up"), "region.brow.up");
  EXPECT_EQ(region_feature_group("disp_x.mean"), "disp_x.mean");
}

TEST(RegionFeatures, ModesGiveTheRegionsMeanSquaredDistancesAndHalvesTheirMeans) {
  const Rig rig = grid_face();
  FeatureOptions o;
  o.region_features = true;
  FeatureExtractor fx(rig, o);
  const RegionFeatures& rf = *fx.region_features();
  const FaceRegions& regions = rf.regions();
  ASSERT_EQ(regions.source, "target names");
  const double unit = fx.transform().scale;
  // The span scale: median over the targets of the RMS displacement over all vertices.
  std::vector<double> rms;
  for (int k = 0; k < rig.num_targets(); ++k)
    rms.push_back(rig.deltas.col(k).norm() * unit / std::sqrt(64.0));
  std::sort(rms.begin(), rms.end());
  EXPECT_NEAR(rf.span_scale(), rms[1], 1e-12);

  const Eigen::Vector3d wa(0.7, 0.2, 0.0), wb(0.1, 0.9, 0.6);
  const Eigen::VectorXd fa = fx.compute(wa), fb = fx.compute(wb);
  ASSERT_EQ(fa.size(), kNumAllFeatures);
  const Positions pa = blend(rig, wa), pb = blend(rig, wb);
  // Independently: the mean squared vertex distance over each region, in span units.
  expect_modes_give_region_means(fa, fb, "shape", (pa - pb) * unit, regions, rf.span_scale());
  // The brow target is one-sided: the plus_x half's mean upward motion, the minus_x half's 0.
  for (int side = 0; side < 2; ++side) {
    double up = 0, out = 0;
    int count = 0;
    for (int v = 0; v < rig.num_vertices(); ++v) {
      if (regions.group[static_cast<size_t>(v)] != 0 ||
          regions.side[static_cast<size_t>(v)] != side)
        continue;
      up += (pa(v, 1) - rig.neutral.vertices(v, 1)) * unit;
      out += (pa(v, 0) - rig.neutral.vertices(v, 0)) * unit * (side == 1 ? 1 : -1);
      ++count;
    }
    const char* s = side == 1 ? "plus_x" : "minus_x";
    const double e_up = count >= 3 ? up / count / rf.span_scale() : 0.0;
    EXPECT_NEAR(fa[kNumFeatures + index_of(std::string("region.brow.") + s + ".up")], e_up, 1e-12)
        << s;
    const double e_out = count >= 3 ? out / count / rf.span_scale() : 0.0;
    EXPECT_NEAR(fa[kNumFeatures + index_of(std::string("region.brow.") + s + ".out")], e_out, 1e-12)
        << s;
  }
  EXPECT_GT(fa[kNumFeatures + index_of("region.brow.plus_x.up")], 0);
  EXPECT_EQ(fa[kNumFeatures + index_of("region.brow.minus_x.up")], 0);
  // Linear: the Jacobian reproduces the features of a blend.
  EXPECT_LT((rf.jacobian() * wb - fb.tail(kNumRegionFeatures)).cwiseAbs().maxCoeff(), 1e-12);
  // The neutral is at the origin.
  EXPECT_LT(fx.compute(Eigen::Vector3d::Zero()).tail(kNumRegionFeatures).cwiseAbs().maxCoeff(),
            1e-15);

  // The bends, against the Laplacian of the grid's triangles built in uniform_laplacian.
  // The bend scale: the median over the targets of the RMS of L d over all vertices.
  rms.clear();
  for (int k = 0; k < rig.num_targets(); ++k) {
    Positions d(rig.num_vertices(), 3);
    for (int v = 0; v < rig.num_vertices(); ++v)
      d.row(v) = rig.deltas.col(k).segment<3>(3 * v).transpose() * unit;
    rms.push_back(uniform_laplacian(rig, d).norm() / std::sqrt(64.0));
  }
  std::sort(rms.begin(), rms.end());
  EXPECT_NEAR(rf.bend_scale(), rms[1], 1e-12);

  const Positions l = uniform_laplacian(rig, (blend(rig, wa) - blend(rig, wb)) * unit);
  expect_modes_give_region_means(fa, fb, "bend", l, regions, rf.bend_scale());
  // The jaw targets move the bottom rows rigidly: inside the moved block L d = 0, so
  // all of their bend is at the block's edge, unlike their shape.
  EXPECT_GT(std::abs(fa[kNumFeatures + index_of("region.jaw.bend.1")]), 0);
  EXPECT_EQ(region_feature_group("region.jaw.bend.3"), "region.jaw.bend");
}

// A translation of the whole face changes no bend (L of a constant field is 0), while the
// face's shape modes see it.
TEST(RegionFeatures, ATranslationOfTheWholeFaceHasNoBend) {
  Rig rig = grid_face();
  Positions moved = rig.neutral.vertices;
  moved.col(2).array() += 0.05;
  add_target(rig, "mouthForward", moved);
  FeatureOptions o;
  o.region_features = true;
  FeatureExtractor fx(rig, o);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  w[rig.num_targets() - 1] = 1;
  const Eigen::VectorXd f = fx.compute(w);
  const int bends = kNumFeatures + index_of("region.brow.bend.1");
  EXPECT_LT(f.segment(bends, kNumRegionShapeFeatures).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(f.segment(kNumFeatures, kNumRegionShapeFeatures).cwiseAbs().maxCoeff(), 0.1);
}

// A lifted interior vertex of a flat grid: L d is +h at the vertex and -h / 6 at each of
// its six neighbours, so the face's bend modes sum to (h^2 + 6 h^2 / 36) / 64 / scale^2.
TEST(RegionFeatures, ALiftedVertexBendsByItsHeightAndItsNeighboursBySixths) {
  Rig rig = grid_face();
  const int v = 3 * 8 + 3;  // interior: six neighbours in this triangulation
  Positions lifted = rig.neutral.vertices;
  lifted(v, 2) += 0.01;
  add_target(rig, "noseSneer_L", lifted);
  FeatureOptions o;
  o.region_features = true;
  FeatureExtractor fx(rig, o);
  const RegionFeatures& rf = *fx.region_features();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  w[rig.num_targets() - 1] = 1;
  const Eigen::VectorXd f = fx.compute(w);
  const double h = 0.01 * fx.transform().scale;
  const int first = kNumFeatures + index_of("region.face.bend.1");
  EXPECT_NEAR(f.segment(first, kRegionModes).squaredNorm(),
              (h * h + 6 * h * h / 36) / 64 / (rf.bend_scale() * rf.bend_scale()), 1e-12);
}

// An extractor given another's region set-up (the fit's screen) computes the same
// region features as one that sets them up itself, with other field options.
TEST(RegionFeatures, APreparedSetUpGivesTheSameFeatures) {
  const Rig rig = make_sample_face();
  FeatureOptions all;
  all.region_features = true;
  FeatureOptions cheap = all;
  cheap.compute_curvature = cheap.compute_saliency = false;
  FeatureExtractor source(rig, all), own(rig, cheap), copied(rig, cheap, source.region_features());
  Eigen::VectorXd w(rig.num_targets());
  w.setLinSpaced(0.1, 0.6);
  const Eigen::VectorXd a = own.compute(w), b = copied.compute(w);
  EXPECT_EQ(a, b);
  EXPECT_EQ(own.region_features()->jacobian(), copied.region_features()->jacobian());
  EXPECT_GT(a.tail(kNumRegionFeatures).cwiseAbs().maxCoeff(), 0.0);
}

TEST(RigSpan, CentreIsTheNeutralAndSpanTheRootMeanSquare) {
  Eigen::MatrixXd f(3, 3);
  f << 1.0, 5.0, 0.0,  // the neutral
      2.0, 5.0, 0.3,   //
      4.0, 5.0, -0.4;
  const FeatureRanges r = fit_rig_span(f, {"a", "b", "region.face.shape.1"});
  EXPECT_EQ(r.scaling, FeatureScaling::kRigSpan);
  EXPECT_DOUBLE_EQ(r.min[0], 1.0);
  EXPECT_NEAR(r.max[0] - r.min[0], std::sqrt((0.0 + 1.0 + 9.0) / 3.0), 1e-15);
  EXPECT_EQ(r.min[1], r.max[1]);  // constant: an empty range
  EXPECT_EQ(r.min[2], 0.0);       // region features are already in span units
  EXPECT_EQ(r.max[2], 1.0);
}

TEST(RigSpan, ARoundingLevelFeatureOfASymmetricFaceGetsZero) {
  // The sample face is mirror-symmetric and so are its targets: the mean left-right
  // displacement over the landmarks is rounding noise on every expression.
  const Rig rig = make_sample_face();
  FeatureExtractor fx(rig);
  const Eigen::MatrixXd w = rig_span_expressions(rig);
  Eigen::MatrixXd f(w.rows(), kNumFeatures);
  for (Eigen::Index i = 0; i < w.rows(); ++i)
    f.row(i) = fx.compute(w.row(i).transpose()).transpose();
  const FeatureRanges r = fit_rig_span(f, feature_names());
  const int disp_x_mean = 0;
  EXPECT_LT(f.col(disp_x_mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.min[disp_x_mean], r.max[disp_x_mean]);
  Eigen::VectorXd x = f.row(5).transpose();
  apply_ranges(r, x);
  EXPECT_EQ(x[disp_x_mean], 0.0);
  // A feature that does vary (the vertical mean displacement) keeps a range.
  EXPECT_GT(r.max[5] - r.min[5], 1e-6);
}

TEST(RigSpan, SoftClampIsLinearNearZeroAndLogarithmicFarOut) {
  EXPECT_NEAR(soft_clamp(0.01), 0.01, 1e-7);
  EXPECT_DOUBLE_EQ(soft_clamp(-2.0), -soft_clamp(2.0));
  EXPECT_NEAR(soft_clamp(1e6), kSoftClampSpans * std::log(2e6 / kSoftClampSpans), 1e-6);
  const double h = 1e-6;
  for (double x : {-30.0, -1.0, 0.0, 0.5, 7.0}) {
    EXPECT_NEAR(soft_clamp_derivative(x), (soft_clamp(x + h) - soft_clamp(x - h)) / (2 * h), 1e-8);
  }
}

TEST(RigSpan, TheSpanSetIsSeededAndKeepsTheConstraint) {
  const Rig rig = make_sample_face();
  const Eigen::MatrixXd a = rig_span_expressions(rig), b = rig_span_expressions(rig);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.rows(), 1 + 2 * rig.num_targets() + kSpanMixes);
  EXPECT_EQ(a.row(0).norm(), 0.0);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    EXPECT_GE(a.row(i).minCoeff(), 0.0);
    EXPECT_LE(a.row(i).sum(), 1.0 + 1e-12);  // the sample face's simplex
  }
}

}  // namespace
}  // namespace blendmetric
