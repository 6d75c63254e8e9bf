#include "blendmetric/assistant/perceptual_fit.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "blendmetric/assistant/geometric_fit.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/metric/metric_learning.h"
#include "blendmetric/rig/weight_limits.h"

namespace blendmetric {
namespace {

// Maps unconstrained (box) or unit-sphere (simplex) parameters to feasible weights within
// the fit's limits: locked targets keep their value; a free target k moves in
// [lower_k, upper_k] (box: lower + (upper - lower) sin^2 p), or, on a simplex rig, the free
// targets share the budget the lower limits leave (lower + budget y_k^2 / |y|^2, one slack
// coordinate; their upper limits are met by projecting the answer).
class Parametrization {
 public:
  Parametrization(WeightConstraint c, const WeightLimits& limits)
      : simplex_(c == WeightConstraint::kSimplex), lower_(limits.lower), upper_(limits.upper) {
    budget_ = simplex_ ? std::max(0.0, 1.0 - lower_.sum()) : 1.0;
    for (Eigen::Index k = 0; k < lower_.size(); ++k) {
      if (upper_[k] > lower_[k] && budget_ > 0) free_.push_back(static_cast<int>(k));
    }
  }
  int num_free() const { return static_cast<int>(free_.size()); }
  int size() const { return simplex_ ? num_free() + 1 : num_free(); }

  Eigen::VectorXd weights(const double* p) const {
    Eigen::VectorXd w = lower_;
    const int m = num_free();
    if (simplex_) {
      const Eigen::Map<const Eigen::VectorXd> y(p, m + 1);
      const double s = y.squaredNorm();
      for (int i = 0; i < m; ++i) w[free_[i]] += s > 0 ? budget_ * y[i] * y[i] / s : 0.0;
    } else {
      for (int i = 0; i < m; ++i) w[free_[i]] += span(i) * std::sin(p[i]) * std::sin(p[i]);
    }
    return w;
  }

  // Parameters of a point inside the set near w: starts on the boundary would sit where
  // the parametrisation's derivative vanishes and never move.
  Eigen::VectorXd parameters(const Eigen::VectorXd& w) const {
    constexpr double kInset = 1e-3;
    const int m = num_free();
    Eigen::VectorXd p(size());
    if (simplex_) {
      Eigen::VectorXd share(m);
      for (int i = 0; i < m; ++i)
        share[i] = std::max(0.0, w[free_[i]] - lower_[free_[i]]) / budget_;
      const Eigen::VectorXd inner = (1 - kInset) * share.array() + kInset / (m + 1);
      for (int i = 0; i < m; ++i) p[i] = std::sqrt(inner[i]);
      p[m] = std::sqrt(std::max(kInset / (m + 1), 1 - inner.sum()));
      p.normalize();
    } else {
      for (int i = 0; i < m; ++i) {
        const double t = (w[free_[i]] - lower_[free_[i]]) / span(i);
        p[i] = std::asin(std::sqrt(std::clamp(t, kInset, 1 - kInset)));
      }
    }
    return p;
  }

  // dw/dp, n x size() (zero rows for locked targets).
  Eigen::MatrixXd jacobian(const double* p) const {
    const int m = num_free();
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(lower_.size(), size());
    if (simplex_) {
      // w_k = lower_k + B y_k^2 / S: dw_k/dy_m = B (2 y_k [k = m] / S - 2 y_k^2 y_m / S^2).
      const Eigen::Map<const Eigen::VectorXd> y(p, m + 1);
      const double s = y.squaredNorm();
      if (!(s > 0)) return J;
      for (int i = 0; i < m; ++i) {
        J.row(free_[i]) = (-2 * budget_ * y[i] * y[i] / (s * s)) * y.transpose();
        J(free_[i], i) += 2 * budget_ * y[i] / s;
      }
    } else {
      for (int i = 0; i < m; ++i) J(free_[i], i) = span(i) * std::sin(2 * p[i]);
    }
    return J;
  }

  // q with q_i^2 = w_k - lower_k for the free targets, smooth in p (box: sqrt(span) sin
  // p; simplex: sqrt(B) y_i / |y|), so the L1 term sum w_k is, up to the constant sum of
  // the lower limits, the sum of squares of the residuals sqrt(c) q_i; and dq/dp.
  Eigen::VectorXd root(const double* p, Eigen::MatrixXd* dq) const {
    const int m = num_free();
    Eigen::VectorXd q(m);
    if (dq) dq->setZero(m, size());
    if (simplex_) {
      const Eigen::Map<const Eigen::VectorXd> y(p, m + 1);
      const double len = y.norm(), b = std::sqrt(budget_);
      for (int i = 0; i < m; ++i) {
        q[i] = len > 0 ? b * y[i] / len : 0.0;
        if (dq && len > 0) {
          dq->row(i) = (-b * y[i] / (len * len * len)) * y.transpose();
          (*dq)(i, i) += b / len;
        }
      }
    } else {
      for (int i = 0; i < m; ++i) {
        const double r = std::sqrt(span(i));
        q[i] = r * std::sin(p[i]);
        if (dq) (*dq)(i, i) = r * std::cos(p[i]);
      }
    }
    return q;
  }

 private:
  double span(int i) const { return upper_[free_[i]] - lower_[free_[i]]; }
  bool simplex_;
  Eigen::VectorXd lower_, upper_;
  double budget_ = 1;
  std::vector<int> free_;
};

constexpr double kExactCost = 1e-20;  // 1/2 |r|^2, i.e. D below 1.4e-10

// The lowest objective evaluated so far and where.
struct BestPoint {
  double objective = std::numeric_limits<double>::infinity();
  Eigen::VectorXd weights;
  void offer(const Eigen::VectorXd& w, double f) {
    if (f < objective) {
      objective = f;
      weights = w;
    }
  }
};

// Residuals of the least-squares subproblem  min ||r(w)||^2 + c sum w  (see fit_perceptual):
// the metric's weighted feature differences, then sqrt(c) q_k(p).
class Eq8Residuals final : public ceres::CostFunction {
 public:
  Eq8Residuals(PerceptualObjective& objective, const Parametrization& param, double c, double alpha,
               BestPoint& best)
      : objective_(objective), param_(param), sqrt_c_(std::sqrt(c)), alpha_(alpha), best_(best) {
    set_num_residuals(objective.num_residuals() + param.num_free());
    mutable_parameter_block_sizes()->push_back(param.size());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* p = parameters[0];
    const Eigen::VectorXd w = param_.weights(p);
    const bool want = jacobians && jacobians[0];
    objective_.residuals(w, r_, want ? &jr_ : nullptr);
    const Eigen::Index m = r_.size(), nw = param_.num_free();
    if (!r_.allFinite()) return false;
    const Eigen::VectorXd q = param_.root(p, want ? &dq_ : nullptr);
    Eigen::Map<Eigen::VectorXd> out(residuals, m + nw);
    out.head(m) = r_;
    out.tail(nw) = sqrt_c_ * q;
    best_.offer(w, r_.norm() + alpha_ * w.sum());
    if (want) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
          jacobians[0], m + nw, param_.size());
      J.topRows(m) = jr_ * param_.jacobian(p);
      J.bottomRows(nw) = sqrt_c_ * dq_;
    }
    return true;
  }

 private:
  PerceptualObjective& objective_;
  const Parametrization& param_;
  double sqrt_c_, alpha_;
  BestPoint& best_;
  mutable Eigen::VectorXd r_;
  mutable Eigen::MatrixXd jr_, dq_;
};

class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(const PerceptualFitOptions& o, FitProgress& p, const BestPoint& global,
                   const BestPoint& run)
      : options_(o), progress_(p), global_(global), run_(run) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (options_.progress) {
      progress_.iteration = s.iteration;
      progress_.best_objective = std::min(global_.objective, run_.objective);
      progress_.fraction =
          std::min(1.0, (progress_.start +
                         static_cast<double>(s.iteration) / std::max(1, progress_.max_iterations)) /
                            std::max(1, progress_.num_starts));
      options_.progress(progress_);
    }
    if (options_.cancel && options_.cancel->load(std::memory_order_relaxed))
      return ceres::SOLVER_ABORT;
    // A reference the rig reproduces exactly: relative tolerances never trigger at a
    // zero residual, so stop once the least-squares cost is at rounding level.
    return s.cost < kExactCost ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  const PerceptualFitOptions& options_;
  FitProgress& progress_;
  const BestPoint &global_, &run_;
};

Eigen::VectorXd snapped(const Eigen::VectorXd& w) {
  return (w.array() < kSnapThreshold).select(0.0, w);
}

}  // namespace

PerceptualObjective::PerceptualObjective(const Rig& rig, const Eigen::VectorXd& reference_features,
                                         const LearnedMetric& metric,
                                         const FeatureOptions& features, double alpha,
                                         double fd_step, const PerceptualObjective* share)
    : rig_(rig),
      attributes_(attributes_used(metric.weights)),
      extractor_(rig, metric_feature_options(metric, features),
                 share ? share->extractor_.region_features() : nullptr),
      jacobian_(extractor_),
      alpha_(alpha),
      fd_step_(fd_step) {
  check_metric_matches(metric, rig, "metric");
  const int nf = extractor_.num_features();
  if (metric.num_features() != nf) {
    throw InputError("metric: a perceptual + parametric metric (" +
                     std::to_string(metric.num_features()) +
                     " features) cannot fit a reference, which has no weights of this rig; use a "
                     "metric on the features alone");
  }
  if (reference_features.size() != nf) {
    throw InputError("reference: expected " + std::to_string(nf) + " features, got " +
                     std::to_string(reference_features.size()));
  }
  if (!(alpha >= 0) || !std::isfinite(alpha))
    throw InputError("alpha: must be a finite number >= 0");
  for (int j = 0; j < nf; ++j) {
    const double range = metric.ranges.max[j] - metric.ranges.min[j];
    if (range > 0 && metric.weights[j] > 0) {
      active_.push_back(j);
      root_weights_.push_back(std::sqrt(metric.weights[j]));
      minimum_.push_back(metric.ranges.min[j]);
      range_.push_back(range);
      soft_.push_back(is_soft_clamped(metric.ranges, static_cast<size_t>(j)) ? 1 : 0);
    }
  }
  // The reference's normalised features, once.
  reference_.resize(static_cast<Eigen::Index>(active_.size()));
  for (size_t i = 0; i < active_.size(); ++i) {
    reference_[static_cast<Eigen::Index>(i)] = normalized(i, reference_features[active_[i]]);
  }
}

double PerceptualObjective::normalized(size_t i, double raw) const {
  const double x = (raw - minimum_[i]) / range_[i];
  return soft_[i] ? soft_clamp(x) : x;
}

int PerceptualObjective::num_targets() const { return rig_.num_targets(); }

bool PerceptualObjective::differences_surface_fields() const {
  for (int a = kKMin; a <= kSaliency; ++a) {
    if (attributes_[static_cast<size_t>(a)]) return true;
  }
  return false;
}

void PerceptualObjective::residuals(const Eigen::VectorXd& weights, Eigen::VectorXd& r,
                                    Eigen::MatrixXd* dr) {
  // Ceres evaluates an accepted step twice (its residuals, then with the Jacobian):
  // the features of the last point are kept, and the extractor's last computation is
  // still that point's, as FeatureJacobian requires.
  if (last_weights_.size() != weights.size() || last_weights_ != weights) {
    ++evaluations_;
    last_features_ = extractor_.compute(weights);
    last_weights_ = weights;
  }
  const Eigen::VectorXd& f = last_features_;
  r.resize(num_residuals());
  for (size_t i = 0; i < active_.size(); ++i) {
    r[static_cast<Eigen::Index>(i)] = root_weights_[i] * (normalized(i, f[active_[i]]) -
                                                          reference_[static_cast<Eigen::Index>(i)]);
  }
  if (!dr) return;
  const RegionFeatures* region = extractor_.region_features();
  const Eigen::MatrixXd& J = feature_jacobian(weights, f);
  dr->resize(num_residuals(), weights.size());
  for (size_t i = 0; i < active_.size(); ++i) {
    const int j = active_[i];
    double scale = root_weights_[i] / range_[i];
    if (soft_[i]) scale *= soft_clamp_derivative((f[j] - minimum_[i]) / range_[i]);
    // Region features are linear in the weights: their rows are constant.
    dr->row(static_cast<Eigen::Index>(i)) =
        scale * (j < kNumFeatures ? J.row(j) : region->jacobian().row(j - kNumFeatures));
  }
}

void PerceptualObjective::set_secant(bool on) {
  secant_ = on && differences_surface_fields() && !extractor_.options().per_model_normalization;
  exact_attributes_ = attributes_;
  for (int a = kKMin; a <= kSaliency; ++a) exact_attributes_[static_cast<size_t>(a)] = false;
  secant_rows_.resize(0, 0);
}

const Eigen::MatrixXd& PerceptualObjective::feature_jacobian(const Eigen::VectorXd& weights,
                                                             const Eigen::VectorXd& features) {
  constexpr Eigen::Index first = kNumStatistics * kKMin;
  constexpr Eigen::Index rows = kNumStatistics * (kSaliency - kKMin + 1);
  if (!secant_ || secant_rows_.size() == 0) {
    if (differences_surface_fields()) ++differenced_jacobians_;
    const Eigen::VectorXd moved = features.segment(first, rows);  // compute may reuse f
    const Eigen::MatrixXd& J = jacobian_.compute(weights, attributes_, fd_step_);
    if (secant_) {
      secant_rows_ = J.middleRows(first, rows);
      secant_weights_ = weights;
      secant_features_ = moved;
    }
    return J;
  }
  const Eigen::VectorXd y = features.segment(first, rows) - secant_features_;
  const Eigen::VectorXd step = weights - secant_weights_;
  const double step2 = step.squaredNorm();
  if (step2 > 0) secant_rows_.noalias() += ((y - secant_rows_ * step) / step2) * step.transpose();
  secant_weights_ = weights;
  secant_features_ = features.segment(first, rows);
  combined_ = jacobian_.compute(weights, exact_attributes_, fd_step_);
  combined_.middleRows(first, rows) = secant_rows_;
  return combined_;
}

double PerceptualObjective::distance(const Eigen::VectorXd& weights) {
  residuals(weights, scratch_, nullptr);
  return scratch_.norm();
}

double PerceptualObjective::evaluate(const Eigen::VectorXd& weights, Eigen::VectorXd* gradient) {
  residuals(weights, scratch_, gradient ? &scratch_jacobian_ : nullptr);
  const double D = scratch_.norm();
  if (gradient) {
    // d||r|| = r^T dr / ||r||, guarded as in metric learning where D = 0.
    *gradient = scratch_jacobian_.transpose() * scratch_ / std::sqrt(D * D + kDistanceEpsilon);
    for (Eigen::Index k = 0; k < weights.size(); ++k)
      (*gradient)[k] += alpha_ * (weights[k] < 0 ? -1.0 : 1.0);
  }
  return D + alpha_ * weights.cwiseAbs().sum();
}

PerceptualFitSummary fit_perceptual(const Rig& rig, const FitReference& reference,
                                    const LearnedMetric& metric, const FeatureOptions& features,
                                    const PerceptualFitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  PerceptualObjective objective(rig, reference.features, metric, features, options.alpha,
                                options.fd_step);
  const int n = rig.num_targets();
  PerceptualFitSummary out;
  const WeightLimits limits = options.limits ? *options.limits : WeightLimits::full(rig);
  if (const std::string bad = limits.invalid(rig); !bad.empty()) throw InputError(bad);
  // Every start and answer lies within the limits (locked targets at their values).
  auto feasible = [&](const Eigen::VectorXd& w) { return project_weights(rig, limits, w); };

  const bool nothing_free = n == limits.num_locked();
  out.distance_before = objective.distance(options.initial_weights ? *options.initial_weights
                                                                   : Eigen::VectorXd::Zero(n));
  // Where the metric is flat, equally good answers are told apart by their distance from
  // the anchor: the geometric answer, else the caller's weights, else the neutral.
  // (Snapped: rounding-level weights of the anchor are not part of the face it means.)
  const Eigen::VectorXd anchor =
      feasible(snapped(options.geometric_start   ? *options.geometric_start
                       : options.initial_weights ? *options.initial_weights
                                                 : Eigen::VectorXd::Zero(n)));
  const double tie =
      kPerceptualTie * std::max(out.distance_before, objective.distance(Eigen::VectorXd::Zero(n)));
  auto better = [&](double f, const Eigen::VectorXd& w, double f_best,
                    const Eigen::VectorXd& w_best) {
    if (w_best.size() != w.size() || f < f_best - tie) return true;
    return f <= f_best + tie && (w - anchor).squaredNorm() < (w_best - anchor).squaredNorm();
  };

  // The forced starts (the caller's weights, the geometric answer), on the full metric.
  std::vector<FitStart> starts;
  auto make_start = [&](const std::string& name, const Eigen::VectorXd& w) {
    FitStart s;
    s.name = name;
    s.weights = feasible(w);
    return s;
  };
  if (options.initial_weights) {
    check_weights(rig, *options.initial_weights, "initial weights");
    starts.push_back(make_start("initial", *options.initial_weights));
  }
  if (options.geometric_start) {
    check_weights(rig, *options.geometric_start, "geometric start");
    starts.push_back(make_start("geometric", *options.geometric_start));
  }
  for (FitStart& s : starts) s.objective = s.final_objective = objective.evaluate(s.weights);
  const size_t forced = starts.size();

  // Without the L1 term Eq. 8 is D >= 0, so an anchor within the tie of 0 is the answer
  // every run would return (nothing beats it by more than the tie, and among ties the
  // anchor is nearest itself): no other start is evaluated and no run is made. This is
  // the common case of a reference the rig reproduces exactly (made by `blend`, fitted
  // geometrically).
  BestPoint global;
  std::string best_message = n == 0 ? "no targets" : nothing_free ? "every target locked" : "";
  bool best_converged = nothing_free, all_converged = true;
  std::string best_name;
  bool answered = false;
  if (options.alpha == 0 && !nothing_free && forced > 0) {
    const double f_anchor = objective.evaluate(anchor);
    if (f_anchor <= tie) {
      global.objective = f_anchor;
      global.weights = anchor;
      best_name = options.geometric_start ? "geometric" : "initial";
      best_message = "the " + best_name +
                     " start reproduces the reference to within the perceptual tie: nothing to fit";
      best_converged = answered = true;
    }
  }

  // Screening: where the metric weighs curvature or saliency (differenced per target, a
  // Jacobian costs about one feature evaluation per target), the generic starts are
  // ranked and optimised on the metric's other features (exact Jacobians, no surface
  // fields), and only the best point found (by the full metric) is refined on the full
  // metric.
  std::unique_ptr<PerceptualObjective> screen;
  if (options.screen && !answered && !nothing_free && objective.differences_surface_fields()) {
    LearnedMetric cheap = metric;
    for (int j = kNumStatistics * kKMin; j < kNumStatistics * (kSaliency + 1); ++j)
      cheap.weights[j] = 0;
    auto candidate = std::make_unique<PerceptualObjective>(
        rig, reference.features, cheap, features, options.alpha, options.fd_step, &objective);
    if (candidate->num_residuals() > 0) screen = std::move(candidate);
  }

  // The generic starts: the neutral, the centre of the constraint set, each free target
  // at full weight; ranked on the screen when there is one (then only those optimised
  // are evaluated on the full metric), else on the full metric.
  if (!answered) starts.push_back(make_start("neutral", Eigen::VectorXd::Zero(n)));
  if (!answered && n > 0) {
    starts.push_back(make_start(
        "centre", Eigen::VectorXd::Constant(
                      n, rig.constraint == WeightConstraint::kSimplex ? 1.0 / (n + 1) : 0.5)));
    for (int k = 0; k < n; ++k) {
      if (!limits.locked(k))
        starts.push_back(make_start("target:" + rig.target_names[k], Eigen::VectorXd::Unit(n, k)));
    }
  }
  std::vector<double> rank(starts.size());
  for (size_t i = forced; i < starts.size(); ++i) {
    FitStart& s = starts[i];
    if (screen) {
      rank[i] = screen->evaluate(s.weights);
      s.objective = s.final_objective = std::numeric_limits<double>::quiet_NaN();
    } else {
      rank[i] = s.objective = s.final_objective = objective.evaluate(s.weights);
    }
  }

  // The forced starts first, then the best of the others.
  std::vector<size_t> order(starts.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin() + static_cast<std::ptrdiff_t>(forced), order.end(),
                   [&](size_t a, size_t b) { return rank[a] < rank[b]; });
  const size_t planned_runs =
      answered || nothing_free
          ? 0
          : std::min(order.size(), std::max<size_t>(forced, options.num_starts));
  for (size_t r = forced; r < planned_runs; ++r) {
    FitStart& s = starts[order[r]];
    if (std::isnan(s.objective)) s.objective = s.final_objective = objective.evaluate(s.weights);
  }
  if (!answered) {
    for (const FitStart& s : starts) {
      if (!std::isnan(s.objective) &&
          better(s.objective, s.weights, global.objective, global.weights)) {
        global.objective = s.objective;
        global.weights = s.weights;
        best_name = s.name;
      }
    }
  }
  if (best_name.empty() && !starts.empty()) best_name = starts[order[0]].name;

  const Parametrization param(rig.constraint, limits);
  FitProgress progress;
  progress.num_starts = static_cast<int>(planned_runs) + (screen ? 1 : 0);
  progress.max_iterations = options.max_iterations;
  // Optimises Eq. 8 on `target` (the full objective or the screen) from `from`; returns the
  // run's answer, scored on the full objective: its best point, projected (exact
  // feasibility), and that point with negligible weights snapped to 0 when this does not
  // cost anything; `iterations` and `summary` of the run.
  auto solve = [&](PerceptualObjective& target, const Eigen::VectorXd& from, double f_from,
                   int& iterations, ceres::Solver::Summary& summary) {
    BestPoint run;
    ceres::Solver::Options o;
    o.linear_solver_type = ceres::DENSE_QR;
    o.max_num_iterations = options.max_iterations;
    o.function_tolerance = options.function_tolerance;
    o.gradient_tolerance = options.gradient_tolerance;
    o.parameter_tolerance = options.parameter_tolerance;
    o.logging_type = ceres::SILENT;
    o.num_threads = 1;
    // A screening run's own best is on the cheaper metric: progress shows the full one's.
    const BestPoint unscored;
    ProgressCallback callback(options, progress, global, &target == &objective ? run : unscored);
    o.callbacks.push_back(&callback);
    Eigen::VectorXd p = param.parameters(from);
    double previous = &target == &objective ? f_from : target.evaluate(from);
    const int outer = options.alpha > 0 ? std::max(1, options.max_outer_iterations) : 1;
    iterations = 0;
    for (int t = 0; t < outer; ++t) {
      const Eigen::VectorXd w = param.weights(p.data());
      const double c = 2 * options.alpha * std::max(target.distance(w), 1e-12);
      ceres::Problem problem;  // owns the cost function and the manifold
      problem.AddParameterBlock(p.data(), param.size());
      if (rig.constraint == WeightConstraint::kSimplex) {
        problem.SetManifold(p.data(), new ceres::SphereManifold<ceres::DYNAMIC>(param.size()));
      }
      problem.AddResidualBlock(new Eq8Residuals(target, param, c, options.alpha, run), nullptr,
                               p.data());
      ceres::Solve(o, &problem, &summary);
      iterations += std::max(0, static_cast<int>(summary.iterations.size()) - 1);
      if (options.cancel && options.cancel->load()) break;
      // Majorisation never raises Eq. 8; stop when it no longer lowers it either.
      if (previous - run.objective <= 1e-10 * (1 + std::abs(run.objective))) break;
      previous = run.objective;
    }
    double f_run = f_from;
    Eigen::VectorXd w_run = from;
    if (run.weights.size() == n) {
      const Eigen::VectorXd w = feasible(run.weights);
      const double f = objective.evaluate(w);
      if (f < f_run) {
        f_run = f;
        w_run = w;
      }
    }
    const Eigen::VectorXd ws = feasible(snapped(w_run));
    if (ws != w_run) {
      const double fs = objective.evaluate(ws);
      // Zeros instead of rounding-level weights, when the face is as close perceptually.
      if (fs <= f_run + std::max(1e-9 * (1 + std::abs(f_run)), tie)) {
        f_run = fs;
        w_run = ws;
      }
    }
    return std::make_pair(f_run, w_run);
  };
  auto converged = [](const ceres::Solver::Summary& summary) {
    return summary.termination_type == ceres::CONVERGENCE ||
           summary.termination_type == ceres::USER_SUCCESS;
  };
  for (size_t r = 0; r < planned_runs && !out.cancelled; ++r) {
    FitStart& s = starts[order[r]];
    progress.start = static_cast<int>(r);
    ceres::Solver::Summary summary;
    const auto [f_run, w_run] =
        solve(screen ? *screen : objective, s.weights, s.objective, s.iterations, summary);
    const bool run_converged = converged(summary);
    all_converged = all_converged && run_converged;
    out.cancelled = options.cancel && options.cancel->load();
    s.optimized = true;
    out.iterations += s.iterations;
    s.final_objective = f_run;
    if (better(f_run, w_run, global.objective, global.weights)) {
      global.objective = f_run;
      global.weights = w_run;
      best_name = s.name;
      best_message = summary.message;
      best_converged = run_converged;
    }
  }
  if (screen && !out.cancelled) {
    // The refinement of the best point on the full metric; its iterations count to the
    // start the point came from.
    progress.start = static_cast<int>(planned_runs);
    ceres::Solver::Summary summary;
    int iterations = 0;
    objective.set_secant(options.secant_refinement);
    const auto [f_run, w_run] =
        solve(objective, global.weights, global.objective, iterations, summary);
    objective.set_secant(false);
    out.iterations += iterations;
    out.cancelled = options.cancel && options.cancel->load();
    for (FitStart& s : starts) {
      if (s.name == best_name && s.optimized) {
        s.iterations += iterations;
        s.final_objective = std::min(s.final_objective, f_run);
      }
    }
    all_converged = all_converged && converged(summary);
    if (better(f_run, w_run, global.objective, global.weights)) {
      global.objective = f_run;
      global.weights = w_run;
    }
    best_message = summary.message;
    best_converged = converged(summary);
  }

  out.weights = global.weights;
  out.objective = global.objective;
  out.best_start = best_name;
  out.best_start_objective = std::numeric_limits<double>::infinity();
  for (const FitStart& s : starts)
    if (!std::isnan(s.objective))
      out.best_start_objective = std::min(out.best_start_objective, s.objective);
  out.distance = objective.distance(out.weights);
  out.nonzero = static_cast<int>((out.weights.array() > 0).count());
  if (reference.has_positions())
    out.vertex_rms = vertex_rms_error(rig, out.weights, reference.positions, feature_vertices(rig));
  out.evaluations = objective.evaluations() + (screen ? screen->evaluations() : 0);
  out.screened = screen != nullptr;
  out.differenced_jacobians = objective.differenced_jacobians();
  // When no run improved on a start, the answer is that start and the runs from it
  // found nothing better: converged means they all stopped on a tolerance.
  out.converged = best_message.empty() ? all_converged && planned_runs > 0 : best_converged;
  out.message = out.cancelled          ? "cancelled"
                : best_message.empty() ? "no run improved on the start '" + best_name + "'"
                                       : best_message;
  out.starts = std::move(starts);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.progress) {
    progress.fraction = 1;
    progress.best_objective = out.objective;
    options.progress(progress);
  }
  return out;
}

}  // namespace blendmetric
