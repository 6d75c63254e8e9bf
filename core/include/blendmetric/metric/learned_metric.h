// A learned perceptual metric (Eq. 6) with everything needed to apply it to new
// expressions: the feature names and min-max ranges of the training set, the diagonal
// weights, and where it came from.
//
// On disk, metric.json:
//   {
//     "format": "blendmetric-metric", "version": 2,
//     "feature_names": ["disp_x.mean", ...],                  // F unique names
//     "scaling": "rig-span",                                   // or "min-max" (version 1)
//     "ranges": {"min": [...], "max": [...]},                  // F finite values, min <= max
//     "weights": [...],                                        // F finite values >= 0
//     "lambda": 0.1,                                           // finite, >= 0
//     "objective": 812.3,                                      // optional, L(w) of Eq. 4
//     "training": {"iterations": 41, "seconds": 0.02,          // optional
//                  "nonzero": 19, "tuples": 2033, "converged": true},
//     "rig_fingerprint": "9f3c...",                            // optional, rig_fingerprint()
//     "mesh_fingerprint": "51ab...",                           // optional, mesh_fingerprint()
//     "other_meshes": {"format": "blendmetric-metric", ...},   // optional (version 3):
//                      // the metric applied instead on a rig of another mesh
//     "provenance": {"observers": "simulated observers",       // optional free text
//                    "software": "blendmetric 0.1.0"}
//   }
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "blendmetric/features/feature_ranges.h"

namespace blendmetric {

// Version 2 adds "scaling": "rig-span" (features scaled by the rig's own span and
// refit on every rig, rig_span.h); version 1 files are min-max and still read. Version
// 3 adds "mesh_fingerprint" and "other_meshes"; a metric without them is written as
// before (1 for min-max, 2 for rig-span).
inline constexpr int kMetricFormatVersion = 3;

struct MetricTraining {
  double objective = 0;  // L(w) of Eq. 4 at the learned weights
  int iterations = 0;
  double seconds = 0;
  int nonzero = 0;  // weights counted non-zero (see count_nonzero_weights)
  int tuples = 0;   // training triplets
  bool converged = false;
  int seed = 1;  // seed of the random initial weights
};

struct LearnedMetric {
  std::vector<std::string> feature_names;
  FeatureRanges ranges;     // applied to raw features before Eq. 6; names = feature_names
  Eigen::VectorXd weights;  // diagonal of W, >= 0
  double lambda = 0.1;
  // Provenance.
  std::string observers;        // who labelled the triplets, free text ("simulated observers")
  std::string rig_fingerprint;  // rig_fingerprint() of the rig the features came from
  // mesh_fingerprint() of that rig, and the metric adapt_metric applies instead on a rig
  // of another mesh: statistics pooled over one mesh's landmarks (its curvature
  // medians) are learned for that mesh and do not carry over to another, while the
  // region features do. Both set or both empty; other_meshes has no other_meshes.
  std::string mesh_fingerprint;
  std::shared_ptr<const LearnedMetric> other_meshes;
  std::string software;  // "blendmetric <version>" that learned it
  std::string face;      // the face the features came from ("ICT-FaceKit neutral")
  std::string protocol;  // how the judgments were collected
  std::string created;   // ISO date
  // Recorded accuracies, e.g. {"perceptual_cv", 0.83}, {"euclidean_cv", 0.80}.
  std::vector<std::pair<std::string, double>> accuracy;
  MetricTraining training;

  int num_features() const { return static_cast<int>(weights.size()); }

  // Eq. 6 between two raw (unnormalised) feature vectors: the stored ranges are applied
  // to both, then sqrt(sum_j w_j (a_j - b_j)^2), exactly (no guard; a face is at distance
  // 0 from itself). Throws InputError if a vector does not have num_features() entries.
  double distance(const Eigen::VectorXd& fa_raw, const Eigen::VectorXd& fb_raw) const;
  // Eq. 6 between two already-normalised feature vectors.
  double distance_normalized(const Eigen::VectorXd& fa, const Eigen::VectorXd& fb) const;
};

// Writes metric.json atomically (write to a temporary file, then rename). Throws
// InputError naming the file if it cannot be written, or if the metric is inconsistent
// (the same checks as loading).
void save_metric(const LearnedMetric& metric, const std::filesystem::path& path);
// Reads metric.json. Throws InputError naming the file and the field at fault: not
// JSON, wrong format or version, missing or mistyped fields, lengths that differ from
// feature_names, repeated names, non-finite numbers, min > max, negative weights or
// lambda.
LearnedMetric load_metric(const std::filesystem::path& path);
// The same from text (e.g. an embedded asset); `file_name` is used in error messages.
LearnedMetric parse_metric(const std::string& text, const std::string& file_name);

}  // namespace blendmetric
