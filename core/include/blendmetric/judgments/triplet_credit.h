// The rule of prediction accuracy (paper 4.2), written once: the credit a distance
// earns on one labelled triplet, a tie counting half.
#pragma once

#include "blendmetric/judgments/labels.h"

namespace blendmetric {

// Given d_a = D(ref, a) and d_c = D(ref, c) (or any strictly increasing function of
// them, such as squared distances): 1 when the nearer candidate is the one the majority
// chose (label.r), 0 when it is the other, 1/2 on an exact tie (the distance cannot
// decide).
inline double triplet_credit(const LabeledTriplet& label, double d_a, double d_c) {
  if (d_a == d_c) return 0.5;
  return (d_a < d_c) == (label.r == 1) ? 1.0 : 0.0;
}

}  // namespace blendmetric
