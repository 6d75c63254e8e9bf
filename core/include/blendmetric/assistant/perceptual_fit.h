// The novice assistant (paper 5.2, Eq. 8): the blend weights whose face is
// perceptually closest to a reference,
//
//   min_w  D(F(w), F_ref) + alpha * ||w||_1   over the rig's constraint set,
//
// D the learned metric (Eq. 6) on the 55 features, F(w) the features of the blend of
// Eq. 1, alpha >= 0 an L1 weight that makes the solution sparse (w >= 0, so ||w||_1 is
// sum w, linear).
//
// Solver: D = |r(w)| with r the metric's weighted feature differences, so Eq. 8 is
// minimised by majorisation-minimisation: at the current point w_t (D_t = D(w_t)),
// |r| <= (|r|^2 + D_t^2) / (2 D_t), so each step solves the least-squares problem
//   min |r(w)|^2 + 2 alpha D_t sum_k w_k
// and Eq. 8 never increases; with alpha = 0 one step is the whole (least-squares) fit.
// Each step is Ceres' Levenberg-Marquardt (dense QR) with the Jacobian from
// FeatureJacobian (exact for displacement and normal features, differenced per target
// for curvature and saliency), on a parametrisation that satisfies the constraint by
// construction — box: w_k = sin^2(theta_k); simplex (w >= 0, sum w <= 1): w_k = y_k^2 /
// |y|^2 with y on the unit sphere of R^(n+1) (Ceres' SphereManifold; the extra
// coordinate is the slack 1 - sum w) — where the L1 term is a sum of squares too
// (w_k = q_k^2 with q_k = sin theta_k or y_k / |y|). Exact zeros are reached by a final
// snap of weights below kSnapThreshold to 0, kept only when it does not raise Eq. 8
// by more than the perceptual tie (kPerceptualTie).
//
// Screening: where the metric weighs curvature or saliency features, whose Jacobian
// differences the surface fields once per target (about one feature evaluation each),
// the generic starts are ranked and all starts optimised on the metric's other features
// (displacement, normals, regions: exact Jacobians, no surface fields), and the best
// point found, by the full metric, is then refined on the full metric (its iterations
// count to the start it came from). The refinement differences the surface fields for
// its first Jacobian only and then updates those rows by Broyden's rule (secant
// refinement), so each of its steps costs one feature evaluation. The default metric
// has no such features and is never screened.
//
// Robustness: every candidate start — the caller's initial weights, the geometric
// least-squares answer when the reference has the rig's topology, the neutral, the
// centre of the constraint set and each target at full weight — is evaluated (the
// generic ones on the screen when screening); the best `num_starts` of them (the
// geometric and initial ones always among them) are optimised, and the result is the
// best point evaluated anywhere, so it is never worse than the best start evaluated on
// the full metric (up to kPerceptualTie, which breaks ties toward the anchor). With
// alpha = 0, an anchor (geometric, else initial) within the tie of D = 0 is the answer
// every run would return, so no other start is evaluated and no run is made
// (iterations 0, the message says so).
//
// Threads: fit_perceptual runs on the calling thread (its feature evaluations and
// per-target differences also on FeatureOptions::threads, with the same results) and
// only reads `rig` and the other inputs; the Studio runs it on a worker thread, watches `progress`
// and sets `cancel` to stop it (the best weights so far are returned, `cancelled` set).
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "blendmetric/assistant/feature_jacobian.h"
#include "blendmetric/assistant/fit_reference.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/rig/weight_limits.h"

namespace blendmetric {

inline constexpr double kSnapThreshold = 1e-4;
// Two answers whose Eq. 8 objectives differ by at most this share of the distance at the
// start (or the neutral's) are equally close perceptually; the one nearer the anchor
// wins: the geometric answer, else the initial weights, else the neutral. So where the
// metric is flat (a target it cannot see), the fit never wanders to a visibly different
// face.
inline constexpr double kPerceptualTie = 1e-6;

// Reported after each solver iteration (on the fitting thread).
struct FitProgress {
  int start = 0;       // index of the start being optimised, 0-based
  int num_starts = 0;  // how many are optimised
  int iteration = 0;   // solver iteration within this start
  int max_iterations = 0;
  double best_objective = 0;  // lowest objective of Eq. 8 so far
  double fraction = 0;        // rough share of the work done, 0..1
};

struct PerceptualFitOptions {
  double alpha = 0;               // L1 weight of Eq. 8, >= 0 (distance units per unit weight)
  int num_starts = 3;             // starts optimised (the best candidates by objective)
  int max_iterations = 50;        // Levenberg-Marquardt iterations per least-squares step
  int max_outer_iterations = 20;  // majorisation steps per start (alpha > 0 only)
  // Ceres stopping rules (on the parametrised problem): relative decrease of the
  // objective, max-norm of its gradient, relative step size. An iteration that lowers
  // the least-squares cost (D^2 / 2) by less than 1e-6 of it lowers D by less than
  // kPerceptualTie, and steps of 1e-5 move weights far less than kSnapThreshold: finer
  // than that, faces are equally close by this fit's own rules (a smooth problem ends in
  // a quadratically small step anyway; at a kink of the metric, such as a median's, the
  // solver would otherwise crawl on with steps of 1e-9).
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-5;
  double fd_step = 1e-5;  // forward-difference step of FeatureJacobian (weight units)
  // Screening (above) where the metric weighs curvature or saliency; false optimises
  // every start on the full metric (slower, for comparison).
  bool screen = true;
  // The refinement after screening differences the curvature and saliency rows of its
  // first Jacobian only and updates them by Broyden's rule after that
  // (PerceptualObjective::set_secant); false differences every Jacobian in full.
  bool secant_refinement = true;
  // Extra starts: the weights the user has now (the "before" of the summary) and a
  // geometric answer (fit_geometric); both optional, checked against the constraint.
  std::optional<Eigen::VectorXd> initial_weights;
  std::optional<Eigen::VectorXd> geometric_start;
  // Per-target limits and locks (weight_limits.h); none: the rig's constraint alone.
  // Every start is projected into them, and so is the answer.
  std::optional<WeightLimits> limits;
  std::function<void(const FitProgress&)> progress;  // optional
  const std::atomic<bool>* cancel = nullptr;         // optional; set to true to stop
};

struct FitStart {
  std::string name;  // "initial", "geometric", "neutral", "centre", "target:<name>"
  Eigen::VectorXd weights;
  // Eq. 8 at the start; NaN for a generic start that screening ranked on the screen
  // metric and did not optimise (never evaluated on the full metric).
  double objective = 0;
  bool optimized = false;
  double final_objective = 0;  // after optimising from it (= objective if not optimised)
  int iterations = 0;
};

struct PerceptualFitSummary {
  Eigen::VectorXd weights;     // the answer; satisfies the rig's constraint exactly
  double distance = 0;         // D(F(weights), F_ref), Eq. 6 exactly
  double distance_before = 0;  // D at initial_weights, or at the neutral without them
  double objective = 0;        // Eq. 8 at weights
  double best_start_objective = 0;
  std::string best_start;  // the start the answer came from
  double vertex_rms = -1;  // vs. the reference positions (mesh units); -1 without them
  int nonzero = 0;         // weights > 0
  int iterations = 0;      // Levenberg-Marquardt iterations, all starts and the refinement
  int evaluations = 0;     // feature evaluations (value and gradient), screening included
  // Jacobians whose curvature and saliency rows were differenced per target (about one
  // feature evaluation per target each); 0 for a metric without those features.
  int differenced_jacobians = 0;
  double seconds = 0;
  bool converged = false;  // a Ceres tolerance ended the run the answer came from
  // The starts were screened (see above): optimised without the curvature and saliency
  // features, the best point then refined on the full metric.
  bool screened = false;
  bool cancelled = false;
  std::string message;  // why the answer's run stopped
  std::vector<FitStart> starts;
};

// D and Eq. 8 with the gradient, for the solver and for tests. `metric` must have
// the 55 features only and already be adapted to `rig` (adapt_metric); `features`
// options are those the metric was learned with (only the fields it weighs are
// computed). Not thread-safe (one per thread).
class PerceptualObjective {
 public:
  // `share` (optional): an objective on the same rig and reference whose region-feature
  // set-up is copied instead of built again (the fit's screen).
  PerceptualObjective(const Rig& rig, const Eigen::VectorXd& reference_features,
                      const LearnedMetric& metric, const FeatureOptions& features, double alpha,
                      double fd_step = 1e-5, const PerceptualObjective* share = nullptr);
  // Eq. 6 exactly.
  double distance(const Eigen::VectorXd& weights);
  // Eq. 8 with the exact D; with `gradient`, d/dw (n entries; D guarded as
  // sqrt(D^2 + kDistanceEpsilon) there, so it exists at D = 0).
  double evaluate(const Eigen::VectorXd& weights, Eigen::VectorXd* gradient = nullptr);
  // The metric as residuals: r_i = sqrt(W_j) (x_j(w) - x_j(ref)) with x the normalised
  // feature (ranges, and the soft clamp of a rig-span metric) over the features j of
  // non-zero weight and range, so D = |r|; with `dr`, dr/dw.
  void residuals(const Eigen::VectorXd& weights, Eigen::VectorXd& r, Eigen::MatrixXd* dr = nullptr);
  int num_residuals() const { return static_cast<int>(active_.size()); }
  int num_targets() const;
  int evaluations() const { return evaluations_; }
  const AttributeMask& attributes() const { return attributes_; }
  // Whether the Jacobian differences surface fields (the metric weighs curvature or
  // saliency): then it costs about one feature evaluation per target.
  bool differences_surface_fields() const;
  // Secant mode: the next Jacobian differences the curvature and saliency rows in full;
  // each later one updates them by Broyden's rank-one rule from the change of those
  // features since the previous Jacobian (dF += (y - dF s) s^T / s^T s, s the step in
  // the weights, y the features' change), so it costs one feature evaluation instead of
  // one per target. The other rows stay exact. Off (the default) every Jacobian
  // differences in full. Switching it on restarts from a full difference.
  void set_secant(bool on);
  // Jacobians whose curvature and saliency rows were differenced per target.
  int differenced_jacobians() const { return differenced_jacobians_; }

 private:
  const Rig& rig_;
  AttributeMask attributes_;
  FeatureExtractor extractor_;
  FeatureJacobian jacobian_;
  double normalized(size_t active_index, double raw) const;
  // dF/dw (the 55 features) at `weights`, whose features are `features`: in full, or
  // in secant mode with the Broyden rows.
  const Eigen::MatrixXd& feature_jacobian(const Eigen::VectorXd& weights,
                                          const Eigen::VectorXd& features);

  std::vector<int> active_;           // features with weight > 0 and a non-empty range
  std::vector<double> root_weights_;  // sqrt(W_j) for those
  std::vector<double> minimum_, range_;
  std::vector<char> soft_;     // soft-clamped (rig-span, not a region feature)
  Eigen::VectorXd reference_;  // normalised reference features of the active ones
  Eigen::VectorXd scratch_, last_weights_, last_features_;
  Eigen::MatrixXd scratch_jacobian_;
  double alpha_, fd_step_;
  int evaluations_ = 0;
  // Secant mode: the Broyden rows (curvature and saliency features x targets), and the
  // weights and those features where they were last updated.
  bool secant_ = false;
  AttributeMask exact_attributes_{};  // attributes_ without curvature and saliency
  Eigen::MatrixXd secant_rows_, combined_;
  Eigen::VectorXd secant_weights_, secant_features_;
  int differenced_jacobians_ = 0;
};

// Minimises Eq. 8 (see above). Throws InputError if the metric is not a 55-feature
// metric, alpha < 0, or a given start violates the constraint.
PerceptualFitSummary fit_perceptual(const Rig& rig, const FitReference& reference,
                                    const LearnedMetric& metric, const FeatureOptions& features,
                                    const PerceptualFitOptions& options = {});

}  // namespace blendmetric
