#include "blendmetric/evaluation/experiment_stages.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <map>

#include "blendmetric/evaluation/clustering.h"
#include "blendmetric/evaluation/correlation.h"
#include "blendmetric/evaluation/embedding.h"
#include "blendmetric/evaluation/study_data.h"
#include "blendmetric/experiment/expression_grid.h"
#include "blendmetric/experiment/response_triplets.h"
#include "blendmetric/experiment/simulated_observers.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/rig/rig_fingerprint.h"

namespace blendmetric {
namespace fs = std::filesystem;
namespace {

// Experimental clusters from a CSV `id,cluster` (cluster names or numbers).
std::vector<int> read_clusters(const fs::path& path, const std::vector<std::string>& ids,
                               std::vector<std::string>& names) {
  const CsvTable t = read_csv(path);
  const int ci = t.require_column("id"), cc = t.require_column("cluster");
  std::map<std::string, std::string> by_id;
  for (size_t r = 0; r < t.rows.size(); ++r) by_id[t.rows[r][ci]] = t.rows[r][cc];
  std::vector<int> out;
  for (const auto& id : ids) {
    auto it = by_id.find(id);
    if (it == by_id.end())
      throw InputError(path.string(), 0, "no cluster for expression '" + id + "'");
    auto pos = std::find(names.begin(), names.end(), it->second);
    if (pos == names.end()) {
      names.push_back(it->second);
      pos = names.end() - 1;
    }
    out.push_back(static_cast<int>(pos - names.begin()));
  }
  return out;
}

// Today's date, YYYY-MM-DD (UTC).
std::string today() {
  const std::time_t now = std::time(nullptr);
  char date[16];
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  return date;
}

// One metric's MDS + k-means clustering, matched to the experimental categories.
ClusteredMetric cluster_metric(const char* name, const char* file, const Eigen::MatrixXd& D,
                               const std::vector<int>& experimental, int k, unsigned long seed) {
  ClusteredMetric m;
  m.name = name;
  m.file = file;
  const Eigen::MatrixXd sym = 0.5 * (D + D.transpose());
  m.embedding = classical_mds(sym, 2);
  KMeansOptions ko;
  ko.k = k;
  ko.seed = seed;
  const KMeansResult km = kmeans(m.embedding, ko);
  m.accuracy = clustering_accuracy(km.assignment, experimental);
  // Colour points by the matched experimental category and flag disagreements.
  Eigen::MatrixXd table = Eigen::MatrixXd::Zero(k, k);
  for (size_t i = 0; i < experimental.size(); ++i) table(km.assignment[i], experimental[i]) += 1;
  const std::vector<int> match = max_weight_assignment(table);
  m.mapped.resize(experimental.size());
  m.flagged.resize(experimental.size());
  for (size_t i = 0; i < experimental.size(); ++i) {
    m.mapped[i] = match[km.assignment[i]];
    m.flagged[i] = m.mapped[i] != experimental[i];
  }
  return m;
}

}  // namespace

ExperimentExpressions experiment_expressions(const Rig& rig, const ExperimentOptions& o) {
  ExperimentExpressions out;
  if (!o.expressions_file.empty()) {
    out.expressions = read_expression_set(o.expressions_file, rig);
  } else {
    const ExpressionSet grid = expression_grid(rig, o.grid_step);
    out.grid_size = grid.size();
    out.expressions = select_uniform_by_distance(rig, grid, o.count);
  }
  if (!o.responses_file.empty() && o.expressions_file.empty()) {
    throw InputError("--responses: give the --expressions they judged");
  }
  const ExpressionSet& e = out.expressions;
  out.params = e.weights;
  out.param_names = rig.target_names;
  if (!o.parametric_columns.empty()) {
    ExtraColumns cols;
    try {
      cols = extra_columns(e, o.parametric_columns);
    } catch (const InputError& err) {
      throw InputError(std::string("--parametric-columns: ") + err.what());
    }
    out.params = cols.values;
    out.param_names = cols.names;
  }
  return out;
}

ExperimentJudgments experiment_judgments(const Rig& rig, const ExperimentOptions& o,
                                         const ExpressionSet& e) {
  ExperimentJudgments out;
  out.given = !o.responses_file.empty();
  out.observers = o.observers;
  if (out.given) {
    out.responses = read_responses(o.responses_file);
    const ResponseTriplets rt = triplets_from_responses(out.responses);
    for (const auto& id : rt.expressions.ids) {
      if (e.index_of(id) < 0) {
        throw InputError(o.responses_file.string(), 0,
                         "expression '" + id + "' is not in the expressions file");
      }
    }
    for (const Triplet& q : rt.triplets) {
      out.triplets.push_back({e.index_of(rt.expressions.ids[q.ref]),
                              e.index_of(rt.expressions.ids[q.a]),
                              e.index_of(rt.expressions.ids[q.c])});
    }
    out.triplet_ids = rt.triplet_ids;
    if (out.observers.empty())
      out.observers = "observers of " + o.responses_file.filename().string();
    return out;
  }
  out.triplets = all_triplets(rig, e, o.min_distance);
  char id[32];
  for (size_t t = 0; t < out.triplets.size(); ++t) {
    std::snprintf(id, sizeof id, "q%04zu", t + 1);
    out.triplet_ids.emplace_back(id);
  }
  const PerceptionModel model = make_perception_model(rig.target_names);
  QualificationOptions q;
  q.seed = o.seed;
  out.qualification = qualification_test(model.distances(e.weights), q);
  SimulationOptions sim = o.simulation;
  sim.seed = o.seed;
  out.responses =
      simulate_triplet_study(e, model, out.triplets, out.triplet_ids, out.qualification, sim)
          .responses;
  if (out.observers.empty()) {
    out.observers =
        "SIMULATED observers (Blendmetric perception model, seed " + std::to_string(o.seed) + ")";
  }
  return out;
}

ExperimentEvaluation experiment_evaluation(const StudyData& data, const ExperimentOptions& o,
                                           const RunControl& control) {
  ExperimentEvaluation out;
  out.triplet_options = o.evaluation;
  out.triplet_options.seed = o.seed;
  out.triplet_splits =
      evaluate_metrics(data, out.triplet_options, control.part(0.2, 0.65, "evaluation"));
  if (control.cancelled()) throw Cancelled("experiment");
  out.expression_options = out.triplet_options;
  out.expression_options.unit = SplitUnit::kExpressions;
  out.expression_options.repeats = o.expression_repeats;
  out.expression_splits = evaluate_metrics(
      data, out.expression_options, control.part(0.65, 0.9, "evaluation (held-out expressions)"));
  if (control.cancelled()) throw Cancelled("experiment");
  return out;
}

ExperimentLearning experiment_learning(const Rig& rig, const ExperimentOptions& o,
                                       const StudyData& data, const ExperimentJudgments& judgments,
                                       const ExperimentEvaluation& ev) {
  ExperimentLearning out;
  out.normalized = normalized_features(data);
  MetricLearningOptions lo = ev.triplet_options.learning;
  lo.lambda = ev.triplet_splits.chosen_lambda;
  lo.seed = static_cast<unsigned>(o.seed);
  if (data.learned != LearnedFeatures::kPaper)
    use_region_learning(lo, data.feature_names, ev.triplet_options.euclidean_floor);
  LearnedMetric& metric = out.metric;
  metric = study_metric(data, learn_metric(out.normalized, data.labels, lo, &out.solver));
  metric.observers = judgments.observers;
  metric.rig_fingerprint = rig_fingerprint(rig);
  metric.face = o.face.empty() ? rig.name : o.face;
  metric.protocol = !o.protocol.empty() ? o.protocol
                    : judgments.given
                        ? "judgments from " + o.responses_file.filename().string()
                        : "simulated triplet study: 12-question HITs with 2 swapped controls, " +
                              std::to_string(o.simulation.votes_per_triplet) + " votes per triplet";
  metric.created = today();
  double euclid_cv = 0;
  const double perceptual_cv =
      cross_validated_accuracy(out.normalized, data.labels, ev.triplet_options.folds, o.seed, lo,
                               &data.euclidean, &euclid_cv);
  const EvaluationResult &t = ev.triplet_splits, &x = ev.expression_splits;
  metric.accuracy = {{"perceptual_cv", perceptual_cv},
                     {"euclidean_cv", euclid_cv},
                     {"perceptual_test_mean", t.table1[4].test.mean},
                     {"euclidean_test_mean", t.table1[0].test.mean},
                     {"perceptual_heldout_expressions_mean", x.table1[4].test.mean},
                     {"euclidean_heldout_expressions_mean", x.table1[0].test.mean}};
  return out;
}

ExperimentComparison compare_distances(const StudyData& data, const ExperimentLearning& learning,
                                       const Eigen::MatrixXd& params) {
  ExperimentComparison out;
  out.euclidean = data.euclidean;
  out.parametric = parametric_distance_matrix(params);
  out.perceptual = weighted_feature_distance_matrix(learning.normalized, learning.metric.weights);
  const Eigen::VectorXd ue = upper_triangle(out.euclidean), up = upper_triangle(out.parametric),
                        uq = upper_triangle(out.perceptual);
  struct Pair {
    const char* name;
    const Eigen::VectorXd *x, *y;
  } pairs[] = {{"Euclidean vs parametric", &ue, &up},
               {"Euclidean vs perceptual", &ue, &uq},
               {"Parametric vs perceptual", &up, &uq}};
  for (const auto& p : pairs)
    out.table2.push_back({p.name, pearson(*p.x, *p.y), spearman(*p.x, *p.y)});
  return out;
}

ExperimentClustering experiment_clustering(const Rig& rig, const ExperimentOptions& o,
                                           const ExpressionSet& e,
                                           const ExperimentJudgments& judgments,
                                           const ExperimentComparison& comparison) {
  ExperimentClustering out;
  if (!o.clusters_file.empty()) {
    out.experimental = read_clusters(o.clusters_file, e.ids, out.names);
    out.source = "imported from " + o.clusters_file.filename().string();
  } else {
    bool has_seeds = true;
    for (const char* s : {"happy", "angry", "surprised", "sad"})
      has_seeds = has_seeds && rig.target_index(s) >= 0;
    if (has_seeds && !judgments.given) {
      CategorisationOptions co;
      co.seed = o.seed;
      const auto cat = simulate_categorisation(e.weights, seed_faces(rig.target_names),
                                               make_perception_model(rig.target_names), co);
      out.experimental = cat.clusters;
      out.names = {"happy", "angry", "surprised", "sad"};
      out.source = "SIMULATED categorisation experiment (50 simulated observers)";
    }
  }
  if (out.experimental.empty()) return out;
  const int k = static_cast<int>(out.names.size());
  out.metrics = {
      cluster_metric("Euclidean", "euclidean", comparison.euclidean, out.experimental, k, o.seed),
      cluster_metric("Parametric", "parametric", comparison.parametric, out.experimental, k,
                     o.seed),
      cluster_metric("Perceptual", "perceptual", comparison.perceptual, out.experimental, k,
                     o.seed)};
  return out;
}

}  // namespace blendmetric
