// The triplets a responses file talks about, recovered from its rows when no
// triplets.csv is at hand (e.g. judgments collected elsewhere).
#pragma once

#include <string>
#include <vector>

#include "blendmetric/experiment/responses.h"
#include "blendmetric/experiment/triplets.h"

namespace blendmetric {

struct ResponseTriplets {
  ExpressionSet expressions;  // ids only, in order of first appearance
  std::vector<Triplet> triplets;
  std::vector<std::string> triplet_ids;
};

// Collects every expression id and triplet id of the non-qualification rows. A
// triplet's canonical orientation (which candidate is A) is its first showing; a later
// showing with A and C exchanged is the same triplet.
ResponseTriplets triplets_from_responses(const std::vector<Response>& responses);

}  // namespace blendmetric
