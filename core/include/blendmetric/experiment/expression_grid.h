// Expression sets of paper section 3.3: every weight vector on a uniform grid that
// satisfies the rig's constraint, and the uniform-in-distance selection from it.
#pragma once

#include <string>
#include <vector>

#include "blendmetric/rig/expression_set.h"

namespace blendmetric {

// Number of grid vectors with weights in {0, step, ..., 1} satisfying the constraint,
// without enumerating them. (Five targets, step 0.1, simplex: C(15, 5) = 3,003; the
// paper's 877 does not follow from its stated rule.)
double grid_size(int num_targets, double step, WeightConstraint constraint);

// Every grid vector, ids "g0001"...; the neutral (all zeros) first. Throws InputError if
// `step` does not divide 1 or the grid has more than `max_size` vectors.
ExpressionSet expression_grid(const Rig& rig, double step, double max_size = 2e6);

// The paper's selection: sort `candidates` by Euclidean (mean vertex) distance to the
// neutral and pick `count` of them uniformly along that distance — for j = 0..count-1
// the unused candidate nearest to d_min + j (d_max - d_min) / (count - 1), where d_min
// and d_max span the candidates other than the neutral itself (the neutral is not
// selected: a face with no expression is not a stimulus). Selected rows keep their ids
// and the candidates' other columns (extra and text, e.g. a parametric description)
// and come out in ascending distance. Throws InputError if there are fewer than `count`
// non-neutral candidates.
ExpressionSet select_uniform_by_distance(const Rig& rig, const ExpressionSet& candidates, int count,
                                         std::vector<double>* distances = nullptr);

}  // namespace blendmetric
