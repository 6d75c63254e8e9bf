// Seam duplicates against known answers: a sphere cut open along a meridian has the
// curvature of a sphere again once welded (and a visible cut before), and a rig with
// duplicated vertices has exactly the features of the same rig without them.
#include "blendmetric/geometry/vertex_welding.h"

#include <gtest/gtest.h>

#include <map>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/features/surface_fields.h"
#include "blendmetric/rig/sample_face.h"
#include "support/analytic_meshes.h"

namespace blendmetric {
namespace {

// `mesh` with every vertex of the triangles whose centroid has x > 0 duplicated (the
// copies appended after the originals), so the mesh is cut along the plane x = 0 where
// those triangles meet the rest. Returns per new vertex its original.
std::vector<int> cut_at_x(Mesh& mesh) {
  const int n = mesh.num_vertices();
  std::vector<int> original(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) original[static_cast<size_t>(i)] = i;
  std::map<int, int> copy;
  std::vector<Eigen::RowVector3d> extra;
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) c += mesh.vertices.row(mesh.triangles(t, k)) / 3.0;
    if (c.x() <= 0) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles(t, k);
      auto [it, fresh] = copy.try_emplace(v, n + static_cast<int>(extra.size()));
      if (fresh) {
        extra.push_back(mesh.vertices.row(v));
        original.push_back(v);
      }
      mesh.triangles(t, k) = it->second;
    }
  }
  mesh.vertices.conservativeResize(n + static_cast<Eigen::Index>(extra.size()), 3);
  for (size_t i = 0; i < extra.size(); ++i)
    mesh.vertices.row(n + static_cast<Eigen::Index>(i)) = extra[i];
  return original;
}

TEST(VertexWelding, FindsExactlyTheDuplicatesAndNothingElse) {
  Mesh sphere = testing::icosphere(1.0, 3);
  const int n = sphere.num_vertices();
  const std::vector<int> original = cut_at_x(sphere);
  const std::vector<int> rep = coincident_vertices(sphere.vertices, Eigen::MatrixXd(), 1e-9);
  ASSERT_EQ(rep.size(), original.size());
  for (size_t i = 0; i < rep.size(); ++i) EXPECT_EQ(rep[i], original[i]) << i;
  EXPECT_EQ(welded_count(rep), sphere.num_vertices() - n);
  // Moving the copies differently in a target keeps them apart.
  Eigen::MatrixXd deltas = Eigen::MatrixXd::Zero(3 * sphere.num_vertices(), 1);
  for (int i = n; i < sphere.num_vertices(); ++i) deltas(3 * i, 0) = 0.01;
  EXPECT_EQ(welded_count(coincident_vertices(sphere.vertices, deltas, 1e-9)), 0);
}

TEST(VertexWelding, AWeldedSeamHasTheSpheresCurvatureAndACutOneDoesNot) {
  Mesh sphere = testing::icosphere(2.0, 4);  // mean curvature 1/2 everywhere
  const int n = sphere.num_vertices();
  cut_at_x(sphere);
  const std::vector<int> rep = coincident_vertices(sphere.vertices, Eigen::MatrixXd(), 1e-9);
  SurfaceFieldOptions opt;
  opt.compute_saliency = false;
  SurfaceAnalyzer cut(sphere.triangles, sphere.num_vertices());
  SurfaceAnalyzer welded(weld_triangles(sphere.triangles, rep), sphere.num_vertices());
  const Eigen::VectorXd k_cut = cut.compute(sphere.vertices, opt).k_mean;
  const Eigen::VectorXd k_welded = welded.compute(sphere.vertices, opt).k_mean;
  double worst_welded = 0, worst_cut = 0;
  for (int i = n; i < sphere.num_vertices(); ++i) {  // the seam's vertices
    const int s = rep[static_cast<size_t>(i)];
    worst_welded = std::max(worst_welded, std::abs(std::abs(k_welded[s]) - 0.5));
    worst_cut = std::max(worst_cut, std::abs(std::abs(k_cut[i]) - 0.5));
  }
  EXPECT_LT(worst_welded, 0.01);  // measured 0.004 (level-4 icosphere, radius 2)
  EXPECT_GT(worst_cut, 0.04) << "the cut must show, or the test shows nothing (welded: "
                             << worst_welded << ")";
}

TEST(VertexWelding, ARigWithSeamDuplicatesHasTheFeaturesOfTheRigWithout) {
  const Rig rig = make_sample_face();
  Rig seamed = rig;
  const std::vector<int> original = cut_at_x(seamed.neutral);
  const Eigen::Index n3 = 3 * static_cast<Eigen::Index>(original.size());
  seamed.deltas.resize(n3, rig.num_targets());
  for (size_t i = 0; i < original.size(); ++i)
    seamed.deltas.middleRows(3 * static_cast<Eigen::Index>(i), 3) =
        rig.deltas.middleRows(3 * original[i], 3);
  seamed.neutral.polygon_offsets = {0};
  seamed.neutral.polygon_indices.clear();
  seamed.feature_region.clear();
  seamed.regions.clear();
  Rig plain = rig;
  plain.feature_region.clear();
  plain.regions.clear();
  ASSERT_GT(weld_seams(seamed), 0);
  FeatureOptions o;
  o.region_features = true;
  FeatureExtractor a(plain, o), b(seamed, o);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  w[0] = 0.6;
  w[3] = 0.3;
  const Eigen::VectorXd fa = a.compute(w), fb = b.compute(w);
  for (Eigen::Index i = 0; i < fa.size(); ++i)
    EXPECT_NEAR(fb[i], fa[i], 1e-9 * (1 + std::abs(fa[i])))
        << all_feature_names()[static_cast<size_t>(i)];
  // Unwelded, the cut changes the curvature features.
  seamed.surface_vertex.clear();
  FeatureExtractor c(seamed, o);
  const Eigen::VectorXd fc = c.compute(w);
  EXPECT_GT((fc - fa).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace blendmetric
