// Feature scaling by the rig's own span, never by a handful of training faces.
//
// The span set of a rig: its neutral, each target alone at weights 0.5 and 1, and
// kSpanMixes seeded sparse mixes (2 or 3 targets at weights in [0.3, 1], projected onto
// the rig's constraint). A feature's centre is its value at the neutral and its span the
// root mean square of its deviation from the neutral over the span set, so one span
// means the same thing on every rig, for the training rig too. A feature whose span is
// at rounding level (at most kRoundingLevel x max(1, its largest magnitude over the set):
// the left-right mean displacement or a skewness of a symmetric face) is constant: it
// gets an empty range, maps to 0 and carries no weight, so its noise is never amplified.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/rig/rig.h"

namespace blendmetric {

inline constexpr int kSpanMixes = 64;
inline constexpr double kRoundingLevel = 1e-9;

// The span set's weights, one expression per row (row 0 the neutral); seeded, so the
// same rig always gives the same set.
Eigen::MatrixXd rig_span_expressions(const Rig& rig, unsigned seed = 1);

// Ranges of kind kRigSpan from the features of rig_span_expressions (row 0 the
// neutral): min = the neutral's value, max = min + span (= min when constant). Region
// features (already in span units) get min 0, max 1.
FeatureRanges fit_rig_span(const Eigen::MatrixXd& span_features,
                           const std::vector<std::string>& names);

// The rig-span ranges of `rig` for the features `options` computes: fit_rig_span over
// the features of rig_span_expressions(rig). Names are feature_names(options).
FeatureRanges rig_span_ranges(const Rig& rig, const FeatureOptions& options);

}  // namespace blendmetric
