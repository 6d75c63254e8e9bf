#include "blendmetric/evaluation/study_data.h"

#include "blendmetric/features/rig_span.h"
#include "blendmetric/metric/baseline_distances.h"

namespace blendmetric {

StudyData study_data(const Rig& rig, const ExpressionSet& e, const FeatureOptions& options,
                     LearnedFeatures learned) {
  StudyData d;
  d.ids = e.ids;
  d.learned = learned;
  d.euclidean = euclidean_distance_matrix(rig, e.weights);
  FeatureOptions fo = options;
  fo.region_features = learned != LearnedFeatures::kPaper;
  FeatureExtractor fx(rig, fo);
  d.features.resize(e.size(), fx.num_features());
  for (int i = 0; i < e.size(); ++i)
    d.features.row(i) = fx.compute(e.weights.row(i).transpose()).transpose();
  d.feature_names = feature_names(fo);
  // The span set is larger than most studies: for region features alone only they are
  // computed there (the paper's then get empty ranges and stay unweighed).
  if (learned != LearnedFeatures::kPaper) {
    d.ranges = rig_span_ranges(
        rig, learned == LearnedFeatures::kRegions ? options_for(fo, AttributeMask{}) : fo);
  }
  return d;
}

LearnedMetric study_metric(const StudyData& d, const LearnedMetric& learned) {
  LearnedMetric m = learned;
  m.feature_names = d.feature_names;
  m.ranges = d.ranges ? *d.ranges : fit_ranges(d.features, d.feature_names);
  return m;
}

}  // namespace blendmetric
