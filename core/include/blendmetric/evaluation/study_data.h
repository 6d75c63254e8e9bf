// The features of a study's expressions as a learned metric sees them, for
// evaluate_metrics and for learning the study's metric.
#pragma once

#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/rig/expression_set.h"

namespace blendmetric {

// ids, Euclidean matrix (mean vertex distance), raw features and their names for the
// rows of `expressions` on `rig`: the paper's 55 for LearnedFeatures::kPaper (min-max
// over the rows later), else the 55 and the region features with the rig's span ranges
// (for kRegions the span set computes no curvature or saliency: those never get weight).
// params, param_names and labels are the caller's to fill.
StudyData study_data(const Rig& rig, const ExpressionSet& expressions,
                     const FeatureOptions& options, LearnedFeatures learned);

// The metric.json of weights learned on `data` (names, ranges, weights); provenance is
// the caller's.
LearnedMetric study_metric(const StudyData& data, const LearnedMetric& learned);

}  // namespace blendmetric
