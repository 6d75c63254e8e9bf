// What a distance means on a rig: its typical single-target distance, the median over
// the rig's targets of the distance from the neutral to that target alone at weight 1.
// A readout divided by it says "this change is about as large as x typical targets",
// which compares across measures (Euclidean in unit-box units, parametric in weight
// units, perceptual in metric units) and across rigs.
#pragma once

#include <vector>

#include "blendmetric/features/feature_extractor.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/rig/rig.h"
#include "blendmetric/run/run_control.h"

namespace blendmetric {

struct TypicalDistances {
  // Per target k, the distance from the neutral to e_k by each measure.
  std::vector<double> euclidean, parametric, perceptual;
  // Their medians (0 for a rig without targets).
  double median_euclidean = 0, median_parametric = 0, median_perceptual = 0;
};

// Inputs: `rig`; `metric` already adapted to the rig (adapt_metric); `options` the feature
// options the metric is computed with (metric_feature_options). Output: the distances of
// each target alone at weight 1 from the neutral and their medians. Cost: one feature
// evaluation per target (ICT-FaceKit, 53 targets: about 1.5 s on one thread). `control`:
// progress (stage "targets") and cancel, checked per target; cancelled, it throws
// Cancelled (a partial median would mislead).
TypicalDistances typical_distances(const Rig& rig, const LearnedMetric& metric,
                                   const FeatureOptions& options, const RunControl& control = {});

}  // namespace blendmetric
