// fit, prune: the novice assistant (paper 5.2, Eq. 8) and perceptual pruning (5.1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "blendmetric/assistant/expression_pruning.h"
#include "blendmetric/assistant/geometric_fit.h"
#include "blendmetric/assistant/perceptual_fit.h"
#include "blendmetric/assistant/reference_fit.h"
#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/geometry/task_runner.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/rig/expression_set.h"
#include "blendmetric/rig/gltf_export.h"
#include "blendmetric/rig/rig_io.h"
#include "blendmetric/rig/weight_limits.h"
#include "cli_common.h"
#include "progress.h"

namespace blendmetric::cli {
namespace {

struct FitArgs {
  RigArgs rig;
  FeatureArgs features;
  std::string reference, weights, id, reference_neutral, metric, solver = "perceptual", out,
                                                                 write_obj, write_gltf;
  double alpha = 0;
  int starts = 3;
  std::vector<std::string> locks, limits;  // --lock, --limit specs (weight_limits.h)
};

bool has_extension(const std::string& path, std::initializer_list<const char*> extensions) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* e : extensions) {
    if (ext == e) return true;
  }
  return false;
}

// The reference named by --reference and its companion options.
FitReference load_reference(const FitArgs& a, const Rig& rig, const FeatureOptions& opt) {
  const bool csv = has_extension(a.reference, {".csv"});
  const bool mesh = has_extension(a.reference, {".obj", ".ply", ".off", ".stl"});
  if (!csv && !a.id.empty())
    throw InputError("--id: only with an expressions file (FILE.csv) as --reference");
  if (!mesh && !a.reference_neutral.empty()) {
    throw InputError("--reference-neutral: only with a mesh (FACE.obj) as --reference");
  }
  if ((csv || mesh) && !a.weights.empty())
    throw InputError("--weights: only with a rig as --reference");
  if (csv) {
    if (a.id.empty()) throw InputError("--id: required with an expressions file as --reference");
    const ExpressionSet e = read_expressions(a.reference, rig);
    const int row = e.index_of(a.id);
    if (row < 0) throw InputError(a.reference, 0, "no expression with id '" + a.id + "'");
    FitReference r = reference_from_rig(rig, rig, e.weights.row(row).transpose(), opt, a.reference);
    r.description = a.reference + " row '" + a.id + "'";
    return r;
  }
  if (mesh) {
    const Mesh face = read_mesh(a.reference);
    std::optional<Mesh> neutral;
    if (!a.reference_neutral.empty()) neutral = read_mesh(a.reference_neutral);
    return reference_from_mesh(rig, face, neutral ? &*neutral : nullptr, opt, a.reference);
  }
  if (a.weights.empty()) throw InputError("--weights: required with a rig as --reference");
  const Rig source = load_rig(a.reference);
  return reference_from_rig(rig, source, parse_weights(a.weights, source, "--weights"), opt,
                            "--weights");
}

nlohmann::json by_name(const Rig& rig, const Eigen::VectorXd& w) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < rig.num_targets(); ++k) j[rig.target_names[k]] = w[k];
  return j;
}

nlohmann::json or_null(double v) { return v >= 0 ? nlohmann::json(v) : nlohmann::json(nullptr); }

void run_fit(const FitArgs& a) {
  if (a.solver != "perceptual" && a.solver != "geometric") {
    throw InputError("--solver: must be 'perceptual' or 'geometric', got '" + a.solver + "'");
  }
  if (!(a.alpha >= 0)) throw InputError("--alpha: must be >= 0");
  if (a.starts < 1) throw InputError("--starts: must be at least 1");
  CommandInputs in;
  add_rig_input(in, a.rig);
  in.files = {a.reference, a.reference_neutral, a.metric};
  refuse_outputs_over_inputs(in, {a.out, a.write_obj, a.write_gltf});
  Rig rig = load_rig_args(a.rig);
  FeatureOptions opt = feature_options(a.features, rig);
  // One fit: its feature evaluations and per-target differences use the cores (the
  // results do not depend on the number of threads).
  opt.threads = hardware_threads();
  const LearnedMetric stored = a.metric.empty() ? default_metric() : load_metric(a.metric);
  const std::string metric_source = a.metric.empty() ? "default (ict-panels-v4)" : a.metric;
  check_metric_matches(stored, rig, metric_source);
  if (stored.num_features() != kNumFeatures && stored.num_features() != kNumAllFeatures) {
    throw InputError(metric_source, 0,
                     "a perceptual + parametric metric cannot fit a reference; use a metric on the "
                     "features alone");
  }
  bool refit = false, other_mesh = false;
  const LearnedMetric metric = adapt_metric(stored, rig, opt, &refit, &other_mesh);
  const FitReference ref = load_reference(a, rig, metric_feature_options(metric, opt));
  std::printf("metric: %s\n", adapted_metric_name(metric, refit, other_mesh).c_str());
  std::printf("reference: %s\n", ref.description.c_str());

  ReferenceFitOptions fo;
  fo.solver = a.solver == "geometric" ? FitSolver::kGeometric : FitSolver::kPerceptual;
  fo.alpha = a.alpha;
  fo.starts = a.starts;
  if (!a.locks.empty() || !a.limits.empty()) {
    WeightLimits limits = WeightLimits::full(rig);
    apply_limit_specs(rig, limits, a.locks, a.limits);
    fo.limits = limits;
  }
  Progress bar("fitting", 1000);
  fo.progress = [&](const std::string&, double f) { bar.step(static_cast<long>(1000 * f)); };
  const ReferenceFitSummary fit = fit_to_reference(rig, ref, metric, opt, fo);
  const std::optional<GeometricFitSummary>& geometric = fit.geometric;
  const std::optional<PerceptualFitSummary>& perceptual = fit.perceptual;

  nlohmann::json j;
  j["format"] = "blendmetric-fit";
  j["version"] = 1;
  j["rig"] = rig.name;
  j["constraint"] = to_string(rig.constraint);
  j["reference"] = ref.description;
  j["metric"] = {{"source", metric_source},
                 {"provenance", metric_provenance(metric)},
                 {"observers", metric.observers},
                 {"ranges_refit", refit},
                 {"for_other_meshes", other_mesh}};
  j["solver"] = a.solver;
  j["alpha"] = a.alpha;
  if (fo.limits) {
    nlohmann::json locked = nlohmann::json::object(), limited = nlohmann::json::object();
    for (int k = 0; k < rig.num_targets(); ++k) {
      const double lo = fo.limits->lower[k], hi = fo.limits->upper[k];
      if (lo == hi) {
        locked[rig.target_names[static_cast<size_t>(k)]] = lo;
      } else if (lo > 0 || hi < 1) {
        limited[rig.target_names[static_cast<size_t>(k)]] = {lo, hi};
      }
    }
    j["locked"] = locked;
    j["limits"] = limited;
  }
  PerceptualObjective measure(rig, ref.features, metric, opt, 0.0);
  j["perceptual_distance_neutral"] = measure.distance(Eigen::VectorXd::Zero(rig.num_targets()));
  if (perceptual) {
    const PerceptualFitSummary& p = *perceptual;
    nlohmann::json starts = nlohmann::json::array();
    // null: a start screening ranked without evaluating it on the full metric.
    auto number = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
    for (const FitStart& s : p.starts) {
      starts.push_back({{"name", s.name},
                        {"objective", number(s.objective)},
                        {"optimized", s.optimized},
                        {"final_objective", number(s.final_objective)},
                        {"iterations", s.iterations}});
    }
    j["perceptual"] = {{"weights", by_name(rig, p.weights)},
                       {"perceptual_distance", p.distance},
                       {"perceptual_distance_before", p.distance_before},
                       {"objective", p.objective},
                       {"vertex_rms", or_null(p.vertex_rms)},
                       {"nonzero", p.nonzero},
                       {"best_start", p.best_start},
                       {"best_start_objective", p.best_start_objective},
                       {"iterations", p.iterations},
                       {"evaluations", p.evaluations},
                       {"seconds", p.seconds},
                       {"converged", p.converged},
                       {"message", p.message},
                       {"starts", starts}};
  } else {
    j["perceptual"] = nullptr;
  }
  const double geometric_distance = fit.geometric_perceptual_distance;
  if (geometric) {
    j["geometric"] = {{"weights", by_name(rig, geometric->weights)},
                      {"perceptual_distance", geometric_distance},
                      {"vertex_rms", geometric->vertex_rms},
                      {"iterations", geometric->iterations},
                      {"seconds", geometric->seconds},
                      {"converged", geometric->converged}};
  } else {
    j["geometric"] = nullptr;
  }
  const Eigen::VectorXd& answer = perceptual ? perceptual->weights : geometric->weights;
  j["weights"] = by_name(rig, answer);
  j["perceptual_distance"] = perceptual ? perceptual->distance : geometric_distance;

  // Every output is complete before any is written; they appear together or not at all.
  OutputBatch outputs;
  if (!a.write_obj.empty()) write_obj(a.write_obj, rig.neutral, blend(rig, answer));
  if (!a.write_gltf.empty()) write_gltf_pose(rig, answer, a.write_gltf);
  write_file_atomically(a.out, [&](std::ostream& o) { o << j.dump(2) << "\n"; });
  outputs.commit();

  std::printf("%-20s %12s %12s\n", "target", "perceptual", "geometric");
  for (int k = 0; k < rig.num_targets(); ++k) {
    std::printf("%-20s %12s %12s\n", rig.target_names[k].c_str(),
                perceptual ? std::to_string(perceptual->weights[k]).c_str() : "-",
                geometric ? std::to_string(geometric->weights[k]).c_str() : "-");
  }
  std::printf("%s\n", fit.brief_report().c_str());
  std::printf("wrote %s%s%s%s%s\n", shown_output(a.out).c_str(), a.write_obj.empty() ? "" : " and ",
              a.write_obj.c_str(), a.write_gltf.empty() ? "" : " and ", a.write_gltf.c_str());
}

struct PruneArgs {
  RigArgs rig;
  FeatureArgs features;
  std::string expressions, metric = "default", out;
  std::optional<double> threshold;
  std::optional<int> keep;
};

void run_prune(const PruneArgs& a) {
  if (a.threshold.has_value() == a.keep.has_value())
    throw InputError("prune: give exactly one of --threshold and --keep");
  Rig rig = load_rig_args(a.rig);
  const FeatureOptions opt = feature_options(a.features, rig);
  const ExpressionSet e = read_expressions(a.expressions, rig);
  if (e.size() == 0) throw InputError(a.expressions, 0, "no expressions");
  if (a.threshold && !(*a.threshold >= 0)) throw InputError("--threshold: must be >= 0");
  if (a.keep && (*a.keep < 1 || *a.keep > e.size())) {
    throw InputError("--keep: must be between 1 and the number of expressions (" +
                     std::to_string(e.size()) + ")");
  }
  std::string label;
  Progress bar("prune", 1000);
  const Eigen::MatrixXd d = distance_matrix(
      rig, e.weights, a.metric, opt, &label,
      RunControl{[&](const std::string&, double f) { bar.step(static_cast<long>(f * 1000)); }});
  const PruneSummary s =
      a.threshold ? prune_by_threshold(d, *a.threshold) : prune_to_budget(d, *a.keep);

  const ExpressionSet kept = e.subset(s.kept);  // with the file's other columns
  std::filesystem::path assignment = a.out;
  assignment.replace_extension(".assignment.csv");
  const auto assigned = side_output(a.out, assignment, "the assignment CSV");
  OutputBatch outputs;  // kept.csv and its assignment together or not at all
  write_expression_set(a.out, rig, kept);
  if (assigned)
    write_file_atomically(*assigned, [&](std::ostream& o) {
      o << "id,kept,representative,distance\n";
      for (int i = 0; i < e.size(); ++i) {
        const int r = s.representative[static_cast<size_t>(i)];
        o << csv_escape(e.ids[static_cast<size_t>(i)]) << "," << (r == i ? 1 : 0) << ","
          << csv_escape(e.ids[static_cast<size_t>(r)]) << "," << s.distance[static_cast<size_t>(i)]
          << "\n";
      }
    });
  outputs.commit();
  const size_t removed = static_cast<size_t>(e.size()) - s.kept.size();
  // A stored expression is a mesh's positions: N vertices x 3 float32.
  const double bytes = static_cast<double>(removed) * rig.num_vertices() * 3 * 4;
  std::printf("%s\n", label.c_str());
  std::printf("%s: kept %zu of %d expressions (%s), largest distance to a kept one %.6g\n",
              a.threshold ? "greedy set cover" : "k-centre", s.kept.size(), e.size(),
              a.threshold ? ("threshold " + std::to_string(*a.threshold)).c_str()
                          : ("budget " + std::to_string(*a.keep)).c_str(),
              s.covering_radius);
  std::printf(
      "storage saved: %zu expressions (%.1f%%), %.1f KB as float32 vertex positions (%d vertices "
      "each)\n",
      removed, 100.0 * static_cast<double>(removed) / e.size(), bytes / 1024, rig.num_vertices());
  std::printf("wrote %s%s%s\n", shown_output(a.out).c_str(), assigned ? " and " : "",
              assigned ? assigned->c_str() : "");
}

}  // namespace

void register_assistant_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand(
        "fit", "Fit the rig's weights to a reference face, perceptually (Eq. 8) and geometrically");
    auto a = std::make_shared<FitArgs>();
    add_rig_args(*cmd, a->rig);
    add_feature_args(*cmd, a->features);
    cmd->add_option("--reference", a->reference,
                    "FACE.obj (the rig's topology, or another with --reference-neutral), RIG2 with "
                    "--weights, "
                    "or FILE.csv with --id")
        ->required();
    cmd->add_option("--weights", a->weights,
                    std::string("Weights of the expression of RIG2: ") + kWeightsSyntax);
    cmd->add_option("--id", a->id, "Row of the expressions file to fit");
    cmd->add_option("--reference-neutral", a->reference_neutral,
                    "The neutral of a reference mesh of another topology (its features are "
                    "computed against it)");
    cmd->add_option("--metric", a->metric,
                    "metric.json (default: the shipped metric learned from an AI-observer panel on "
                    "ICT-FaceKit)");
    cmd->add_option("--alpha", a->alpha,
                    "L1 weight of Eq. 8 (default 0; larger gives sparser weights)");
    cmd->add_option("--solver", a->solver,
                    "perceptual (default; the geometric fit is reported beside it) or geometric");
    cmd->add_option("--starts", a->starts, "Starts optimised by the perceptual solver (default 3)");
    cmd->add_option(
        "--lock", a->locks,
        "Fit part of the face: hold targets at a value, NAMES[=VALUE] (default 0); NAMES is a "
        "target, a glob ('brow*'), a region (brow, eye, cheek, nose, jaw, mouth) or an ARKit shape "
        "(eyeBlinkLeft; eyeBlink: both halves). Repeatable");
    cmd->add_option(
        "--limit", a->limits,
        "Keep targets within limits, NAMES=LO:HI inside [0, 1] (e.g. jawOpen=0:0.3). Repeatable");
    cmd->add_option("-o,--output", a->out, "Output fit.json")->required();
    cmd->add_option("--write-obj", a->write_obj, "Also write the fitted face as an OBJ");
    cmd->add_option("--write-gltf", a->write_gltf,
                    "Also write the rig posed with the fitted weights as .glb/.gltf (a glTF rig: "
                    "its own file with those default weights)");
    cmd->callback([a] { run_fit(*a); });
  }
  {
    auto* cmd = app.add_subcommand(
        "prune", "Keep a small subset of an expression set that covers it perceptually");
    auto a = std::make_shared<PruneArgs>();
    add_rig_args(*cmd, a->rig, {{&a->expressions, "expressions.csv"}});
    add_feature_args(*cmd, a->features);
    cmd->add_option("--metric", a->metric,
                    "metric.json, default (the shipped AI-observer-panel metric; the default), "
                    "euclidean, parametric, "
                    "dominant or uniform");
    cmd->add_option("--threshold", a->threshold,
                    "Every removed expression lies within T of a kept one (greedy set cover)");
    cmd->add_option("--keep", a->keep, "Keep K expressions (k-centre)");
    cmd->add_option("-o,--output", a->out,
                    "Output kept.csv (an .assignment.csv is written beside it)")
        ->required();
    cmd->callback([a] { run_prune(*a); });
  }
}

}  // namespace blendmetric::cli
