#include "blendmetric/experiment/expression_grid.h"

#include <gtest/gtest.h>

#include "blendmetric/experiment/triplets.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/vertex_distance.h"
#include "support/cli_runner.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

Rig five_target_rig(WeightConstraint c) {
  Rig rig = testing::grid_rig(12);
  rig.constraint = c;
  return rig;
}

TEST(ExpressionGrid, SimplexCountIsBinomial) {
  // Integer vectors of 5 non-negative parts with sum <= 10: C(15, 5) = 3003.
  EXPECT_DOUBLE_EQ(grid_size(5, 0.1, WeightConstraint::kSimplex), 3003.0);
  EXPECT_DOUBLE_EQ(grid_size(5, 0.5, WeightConstraint::kBox), 243.0);
  const Rig rig = five_target_rig(WeightConstraint::kSimplex);
  const ExpressionSet g = expression_grid(rig, 0.1);
  ASSERT_EQ(g.size(), 3003);
  EXPECT_EQ(g.weights.row(0).sum(), 0.0);
  for (int i = 0; i < g.size(); ++i) {
    EXPECT_LE(g.weights.row(i).sum(), 1.0 + 1e-12);
    EXPECT_GE(g.weights.row(i).minCoeff(), 0.0);
  }
  // All distinct.
  std::set<std::vector<long>> distinct;
  for (int i = 0; i < g.size(); ++i) {
    std::vector<long> key;
    for (int k = 0; k < 5; ++k) key.push_back(std::lround(g.weights(i, k) * 10));
    distinct.insert(key);
  }
  EXPECT_EQ(distinct.size(), 3003u);
  EXPECT_EQ(expression_grid(five_target_rig(WeightConstraint::kBox), 0.5).size(), 243);
  EXPECT_THROW(expression_grid(rig, 0.3), InputError);
  EXPECT_THROW(expression_grid(rig, 0.01, 1e5), InputError);
}

TEST(ExpressionGrid, SelectionIsUniformAlongDistance) {
  const Rig rig = five_target_rig(WeightConstraint::kSimplex);
  const ExpressionSet g = expression_grid(rig, 0.1);
  std::vector<double> d;
  const ExpressionSet s = select_uniform_by_distance(rig, g, 28, &d);
  ASSERT_EQ(s.size(), 28);
  ASSERT_EQ(d.size(), 28u);
  // Ascending, spanning the range, and each pick close to its evenly spaced target.
  for (int j = 1; j < 28; ++j) EXPECT_GT(d[j], d[j - 1]);
  const VertexDistance dist(rig);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(5);
  std::vector<double> all;
  for (int i = 1; i < g.size(); ++i) all.push_back(dist(g.weights.row(i).transpose(), zero));
  const double lo = *std::min_element(all.begin(), all.end());
  const double hi = *std::max_element(all.begin(), all.end());
  EXPECT_DOUBLE_EQ(d.front(), lo);
  EXPECT_DOUBLE_EQ(d.back(), hi);
  // Each pick is as close to its evenly spaced target as any candidate not picked.
  std::multiset<double> unpicked(all.begin(), all.end());
  for (double x : d) unpicked.erase(unpicked.find(x));
  for (int j = 0; j < 28; ++j) {
    const double target = lo + (hi - lo) * j / 27.0;
    for (double x : unpicked) EXPECT_LE(std::abs(d[j] - target), std::abs(x - target) + 1e-15) << j;
  }
}

// The selection keeps each chosen row's other columns: a grid with a parametric
// description (here a number and a label made from the row index) selected, written and
// read back has them on the same ids.
TEST(ExpressionGrid, SelectionKeepsTheCandidatesOtherColumns) {
  const Rig rig = five_target_rig(WeightConstraint::kSimplex);
  ExpressionSet g = expression_grid(rig, 0.1);
  g.extra_names = {"emo_x"};
  g.extra.resize(g.size(), 1);
  g.text_names = {"note"};
  for (int i = 0; i < g.size(); ++i) {
    g.extra(i, 0) = 0.5 * i;
    g.text.push_back({"row" + std::to_string(i)});
  }
  const ExpressionSet s = select_uniform_by_distance(rig, g, 12);
  ASSERT_EQ(s.extra_names, g.extra_names);
  ASSERT_EQ(s.text_names, g.text_names);
  ASSERT_EQ(s.extra.rows(), 12);
  testing::TempDir dir;
  write_expression_set(dir / "s.csv", rig, s);
  const ExpressionSet back = read_expression_set(dir / "s.csv", rig);
  ASSERT_EQ(back.size(), 12);
  ASSERT_EQ(back.extra_names, std::vector<std::string>{"emo_x"});
  for (int j = 0; j < back.size(); ++j) {
    const int i = g.index_of(back.ids[j]);
    ASSERT_GE(i, 0);
    EXPECT_EQ(back.weights.row(j), g.weights.row(i));
    EXPECT_DOUBLE_EQ(back.extra(j, 0), 0.5 * i) << back.ids[j];
    EXPECT_EQ(back.text[j][0], "row" + std::to_string(i));
  }
}

TEST(Triplets, CountAndThreshold) {
  const Rig rig = five_target_rig(WeightConstraint::kSimplex);
  const ExpressionSet s = select_uniform_by_distance(rig, expression_grid(rig, 0.1), 28);
  EXPECT_EQ(all_triplets(rig, s, 0.0).size(), 9828u);  // 28 * C(27, 2)
  // With a threshold, exactly the triplets with every pair at least that far remain.
  const VertexDistance dist(rig);
  auto far = [&](int i, int j, double t) {
    return dist(s.weights.row(i).transpose(), s.weights.row(j).transpose()) >= t;
  };
  const double t = 0.004;
  size_t expected = 0;
  for (int r = 0; r < 28; ++r)
    for (int a = 0; a < 28; ++a)
      for (int c = a + 1; c < 28; ++c)
        if (a != r && c != r && far(r, a, t) && far(r, c, t) && far(a, c, t)) ++expected;
  const auto q = all_triplets(rig, s, t);
  EXPECT_EQ(q.size(), expected);
  EXPECT_LT(q.size(), 9828u);
  testing::TempDir dir;
  write_triplets(dir / "t.csv", s, q);
  const auto back = read_triplets(dir / "t.csv", s);
  ASSERT_EQ(back.size(), q.size());
  EXPECT_EQ(back[5].ref, q[5].ref);
  EXPECT_EQ(back[5].c, q[5].c);
  testing::write_text(dir / "bad.csv",
                      "triplet,ref,a,c\nq1," + s.ids[0] + ",nope," + s.ids[1] + "\n");
  EXPECT_THROW(read_triplets(dir / "bad.csv", s), InputError);
}

}  // namespace
}  // namespace blendmetric
