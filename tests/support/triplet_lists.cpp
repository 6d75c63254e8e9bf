#include "support/triplet_lists.h"

namespace blendmetric::testing {

ExpressionSet numbered_expressions(int m, int targets, const std::string& prefix) {
  ExpressionSet e;
  for (int i = 0; i < m; ++i) e.ids.push_back(prefix + std::to_string(i));
  e.weights = Eigen::MatrixXd::Zero(m, targets);
  return e;
}

TripletList every_triplet(int m, const std::string& prefix) {
  TripletList l;
  for (int r = 0; r < m; ++r) {
    for (int a = 0; a < m; ++a) {
      for (int c = a + 1; c < m; ++c) {
        if (a == r || c == r) continue;
        l.ids.push_back(prefix + std::to_string(l.triplets.size()));
        l.triplets.push_back({r, a, c});
      }
    }
  }
  return l;
}

}  // namespace blendmetric::testing
