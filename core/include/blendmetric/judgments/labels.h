// Aggregated triplet labels (paper 4.1), below both the experiment that produces them and
// the metric learning that consumes them: for reference B and candidates A, C, r = 1
// when the majority chose A as closer to B, r = 0 when it chose C.
#pragma once

#include <filesystem>
#include <vector>

#include "blendmetric/rig/expression_set.h"

namespace blendmetric {

struct LabeledTriplet {
  int ref = 0, a = 0, c = 0;  // row indices into an expression set
  int r = 0;                  // 1: A is closer to the reference, 0: C is
  int votes_a = 0, votes_c = 0;
};

// labels.csv: `ref,a,c,r,votes_a,votes_c` with expression ids.
void write_labels(const std::filesystem::path& path, const ExpressionSet& expressions,
                  const std::vector<LabeledTriplet>& labels);
// Reads labels.csv against an expression set. Errors (unknown ids, r not 0/1, negative
// votes, repeated expressions in a row) name the file, line and column.
std::vector<LabeledTriplet> read_labels(const std::filesystem::path& path,
                                        const ExpressionSet& expressions);

// The expression ids a labels file names (ref, a, c columns), in order of first
// appearance, as an ids-only expression set for read_labels.
ExpressionSet label_expressions(const std::filesystem::path& path);

// cblearn-style triplets for Python users: `anchor,near,far`, 0-based indices into
// `expressions` (ids in that order), one row per label with the candidate the majority
// found closer as `near`. Written atomically.
void write_cblearn_triplets(const std::filesystem::path& path,
                            const std::vector<LabeledTriplet>& labels);

}  // namespace blendmetric
