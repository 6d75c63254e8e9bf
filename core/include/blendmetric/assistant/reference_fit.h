// The novice assistant's one-click fit (paper 5.2) as one sequence that the CLI's `fit`
// and the Studio's "Fit to reference" both run: the geometric answer first (when the
// reference has the rig's topology; it is the comparison and the perceptual solver's
// best start), then the perceptual fit of Eq. 8. Options in, summary out, after Ceres:
// the options name a bad field, the summary says how the run ended and gives one brief
// report that both front ends print as it is.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "blendmetric/assistant/fit_reference.h"
#include "blendmetric/assistant/geometric_fit.h"
#include "blendmetric/assistant/perceptual_fit.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/run/run_control.h"
#include "blendmetric/run/termination.h"

namespace blendmetric {

enum class FitSolver { kPerceptual, kGeometric };

// The run's progress ("geometric", "perceptual": the share of all the work done) and
// cancel flag (the best answer so far stands) come from RunControl.
struct ReferenceFitOptions : RunControl {
  FitSolver solver = FitSolver::kPerceptual;
  double alpha = 0;                                // L1 weight of Eq. 8, >= 0
  int starts = 3;                                  // perceptual starts optimised, >= 1
  std::optional<Eigen::VectorXd> initial_weights;  // the user's weights now (a start)
  // Fit part of the face: targets locked at a value and per-target limits (weight_limits.h),
  // for both the geometric and the perceptual answer; none: the rig's constraint alone.
  std::optional<WeightLimits> limits;
  // Empty when valid; else "field: why" for the first bad field.
  std::string invalid() const;
};

using FitTermination = Termination;

struct ReferenceFitSummary {
  std::optional<GeometricFitSummary> geometric;  // when the reference has the rig's topology
  double geometric_perceptual_distance = -1;     // Eq. 6 at the geometric answer
  std::optional<PerceptualFitSummary> perceptual;
  Eigen::VectorXd weights;  // the answer: the perceptual one, else the geometric one
  double distance = 0;      // Eq. 6 at `weights`
  int nonzero = 0;          // weights > 0 in the answer
  int locked = 0;           // targets the limits held at one value
  FitTermination termination = FitTermination::kFailed;
  std::string message;  // why the answer's run stopped
  double seconds = 0;   // the whole sequence
  // One line: "perceptual fit: distance 0.12 (before 0.5), 4 non-zero weights, 31
  // iterations, 0.42 s, converged" (and the geometric answer beside it).
  std::string brief_report() const;
};

// Throws InputError naming the field when `options` are invalid, and as
// fit_perceptual / fit_geometric do.
ReferenceFitSummary fit_to_reference(const Rig& rig, const FitReference& reference,
                                     const LearnedMetric& metric, const FeatureOptions& features,
                                     const ReferenceFitOptions& options = {});

}  // namespace blendmetric
