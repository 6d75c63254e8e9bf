#include "blendmetric/assistant/reference_fit.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "blendmetric/io/input_error.h"

namespace blendmetric {

std::string ReferenceFitOptions::invalid() const {
  if (!(alpha >= 0) || !std::isfinite(alpha)) return "alpha: must be a finite number >= 0";
  if (starts < 1) return "starts: must be at least 1";
  return "";
}

std::string ReferenceFitSummary::brief_report() const {
  char line[512];
  auto locks = [&] {
    return locked > 0
               ? "; " + std::to_string(locked) + (locked == 1 ? " target" : " targets") + " locked"
               : std::string();
  };
  if (perceptual) {
    const PerceptualFitSummary& p = *perceptual;
    char rms[64] = "n/a (other topology)";
    if (p.vertex_rms >= 0) std::snprintf(rms, sizeof rms, "%.6g", p.vertex_rms);
    std::snprintf(
        line, sizeof line,
        "perceptual fit: distance %.6g (before %.6g), vertex RMS %s, %d non-zero weights, "
        "%d iterations, %d evaluations, %.3f s, %s",
        p.distance, p.distance_before, rms, nonzero, p.iterations, p.evaluations, seconds,
        to_string(termination));
    std::string out = line;
    if (geometric) {
      std::snprintf(line, sizeof line, "; geometric answer: distance %.6g, vertex RMS %.6g",
                    geometric_perceptual_distance, geometric->vertex_rms);
      out += line;
    } else {
      out += "; no geometric answer (the reference has another topology)";
    }
    return out + locks();
  }
  if (geometric) {
    std::snprintf(line, sizeof line,
                  "geometric fit: vertex RMS %.6g, distance %.6g, %d non-zero weights, %d "
                  "iterations, %.3f s, %s",
                  geometric->vertex_rms, geometric_perceptual_distance, nonzero,
                  geometric->iterations, seconds, to_string(termination));
    return line + locks();
  }
  return "no fit";
}

ReferenceFitSummary fit_to_reference(const Rig& rig, const FitReference& reference,
                                     const LearnedMetric& metric, const FeatureOptions& features,
                                     const ReferenceFitOptions& options) {
  if (const std::string bad = options.invalid(); !bad.empty()) throw InputError(bad);
  if (options.limits) {
    if (const std::string bad = options.limits->invalid(rig); !bad.empty()) throw InputError(bad);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](const char* stage, double f) { options.report(stage, f); };
  ReferenceFitSummary s;
  PerceptualObjective measure(rig, reference.features, metric, features, 0.0);
  if (reference.has_positions()) {
    report("geometric", 0);
    GeometricFitOptions g;
    g.limits = options.limits;
    s.geometric = fit_geometric(rig, reference.positions, g);
    s.geometric_perceptual_distance = measure.distance(s.geometric->weights);
  } else if (options.solver == FitSolver::kGeometric) {
    throw InputError(
        "--solver geometric: the reference has another topology than the rig, so vertex positions "
        "cannot be "
        "compared; use the perceptual solver");
  }
  const bool perceptual = options.solver == FitSolver::kPerceptual;
  report("geometric", perceptual ? 0.05 : 1.0);
  if (perceptual) {
    PerceptualFitOptions o;
    o.alpha = options.alpha;
    o.num_starts = options.starts;
    o.initial_weights = options.initial_weights;
    o.limits = options.limits;
    if (s.geometric) o.geometric_start = s.geometric->weights;
    o.cancel = options.cancel;
    o.progress = [&](const FitProgress& p) { report("perceptual", 0.05 + 0.95 * p.fraction); };
    s.perceptual = fit_perceptual(rig, reference, metric, features, o);
    s.weights = s.perceptual->weights;
    s.distance = s.perceptual->distance;
    s.message = s.perceptual->message;
    s.termination = s.perceptual->cancelled   ? FitTermination::kCancelled
                    : s.perceptual->converged ? FitTermination::kConverged
                                              : FitTermination::kIterationLimit;
  } else {
    s.weights = s.geometric->weights;
    s.distance = s.geometric_perceptual_distance;
    s.termination =
        s.geometric->converged ? FitTermination::kConverged : FitTermination::kIterationLimit;
    s.message =
        s.geometric->converged ? "projected-gradient tolerance reached" : "iteration limit reached";
  }
  s.nonzero = static_cast<int>((s.weights.array() > 0).count());
  s.locked = options.limits ? options.limits->num_locked() : 0;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace blendmetric
