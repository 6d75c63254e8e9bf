// Expression sets and triplet lists without a rig, for experiment tests.
#pragma once

#include <string>
#include <vector>

#include "blendmetric/experiment/triplets.h"

namespace blendmetric::testing {

// Expressions "<prefix>0" .. "<prefix>{m-1}" with `targets` weight columns, all zero.
ExpressionSet numbered_expressions(int m, int targets = 1, const std::string& prefix = "e");

struct TripletList {
  std::vector<Triplet> triplets;
  std::vector<std::string> ids;  // "<prefix>0", "<prefix>1", ...
};

// Every (ref, a, c) with a < c, both different from ref, of m expressions, ordered by
// ref, then a, then c (as all_triplets orders them): m * C(m-1, 2) triplets.
TripletList every_triplet(int m, const std::string& prefix = "t");

}  // namespace blendmetric::testing
