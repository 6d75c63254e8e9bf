#include "blendmetric/evaluation/experiment_pipeline.h"

#include <chrono>
#include <cstdio>

#include "blendmetric/evaluation/experiment_stages.h"
#include "blendmetric/evaluation/study_data.h"
#include "blendmetric/features/feature_table.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/atomic_folder.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/judgments/labels.h"
#include "blendmetric/report/experiment_report.h"

namespace blendmetric {
namespace fs = std::filesystem;
namespace {

constexpr const char* kMarker = ".blendmetric-experiment";

void write_text(const fs::path& p, const std::string& text) {
  write_file_atomically(p, [&](std::ostream& o) { o << text; });
}

void write_matrix(const fs::path& p, const std::vector<std::string>& ids,
                  const Eigen::MatrixXd& m) {
  write_feature_table(p, "id", FeatureTable{ids, ids, m});
}

void prepare_output(const fs::path& out) {
  if (fs::exists(out) && !fs::is_empty(out) && !fs::exists(out / kMarker)) {
    throw InputError(out.string(), 0,
                     "exists and is not an earlier experiment report; choose another folder");
  }
}

// The stages in order, each stage's data files written into `tmp` as it ends, then the
// report (report/experiment_report.h).
ExperimentSummary run_stages(const Rig& rig, const ExperimentOptions& o, const fs::path& tmp,
                             const RunControl& control,
                             std::chrono::steady_clock::time_point start) {
  // Each stage begins by reporting itself; a cancel between stages abandons the folder.
  auto stage = [&](const std::string& s, double f) {
    if (control.cancelled()) throw Cancelled("experiment");
    control.report(s, f);
  };
  ExperimentResults r;
  stage("expressions", 0.0);
  r.expressions = experiment_expressions(rig, o);
  const ExpressionSet& e = r.expressions.expressions;
  write_expression_set(tmp / "expressions.csv", rig, e);
  if (o.thumbnails) {
    stage("thumbnails", 0.02);
    fs::create_directories(tmp / "faces");
    for (const auto& f : o.thumbnails(rig, e, tmp / "faces")) r.faces.push_back("faces/" + f);
  }

  stage("judgments", 0.05);
  r.judgments = experiment_judgments(rig, o, e);
  if (!r.judgments.given) {
    write_triplets(tmp / "triplets.csv", e, r.judgments.triplets);
    write_responses(tmp / "responses.csv", r.judgments.responses);
    write_qualification(tmp / "qualification.csv", e, r.judgments.qualification);
  }
  r.labels = aggregate_responses(r.judgments.responses, e, r.judgments.triplets,
                                 r.judgments.triplet_ids, r.judgments.qualification, o.aggregation);
  write_labels(tmp / "labels.csv", e, r.labels.labels);
  write_quality_report(tmp / "quality.json", r.labels.report);
  write_text(tmp / "quality.txt", quality_report_text(r.labels.report));

  stage("features", 0.15);
  r.data = study_data(rig, e, o.features, o.learned);
  write_feature_table(tmp / "features.csv", "id",
                      FeatureTable{e.ids, r.data.feature_names, r.data.features});
  r.data.params = r.expressions.params;
  r.data.param_names = r.expressions.param_names;
  r.data.labels = r.labels.labels;
  r.evaluation = experiment_evaluation(r.data, o, control);

  stage("metric", 0.9);
  r.learning = experiment_learning(rig, o, r.data, r.judgments, r.evaluation);
  save_metric(r.learning.metric, tmp / "metric.json");
  r.comparison = compare_distances(r.data, r.learning, r.expressions.params);
  write_matrix(tmp / "distances_euclidean.csv", e.ids, r.comparison.euclidean);
  write_matrix(tmp / "distances_parametric.csv", e.ids, r.comparison.parametric);
  write_matrix(tmp / "distances_perceptual.csv", e.ids, r.comparison.perceptual);

  stage("clustering", 0.95);
  r.clustering = experiment_clustering(rig, o, e, r.judgments, r.comparison);

  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_experiment_report(tmp, rig, o.seed, r);

  ExperimentSummary summary;
  summary.expressions = e.size();
  summary.triplets = static_cast<int>(r.judgments.triplets.size());
  summary.responses = static_cast<int>(r.judgments.responses.size());
  summary.labels = static_cast<int>(r.labels.labels.size());
  summary.evaluation = r.evaluation.triplet_splits;
  summary.expression_evaluation = r.evaluation.expression_splits;
  summary.seconds = r.seconds;
  summary.termination = Termination::kCompleted;
  return summary;
}

}  // namespace

std::string ExperimentSummary::brief_report() const {
  char line[320];
  std::snprintf(line, sizeof line,
                "%d expressions, %d triplets, %d responses, %d labels; %.1f s, %s", expressions,
                triplets, responses, labels, seconds, to_string(termination));
  return line;
}

ExperimentSummary run_experiment(const Rig& rig, const ExperimentOptions& o,
                                 const fs::path& out_dir, const RunControl& control) {
  const auto start = std::chrono::steady_clock::now();
  prepare_output(out_dir);
  ExperimentSummary summary;
  write_folder_atomically(
      out_dir,
      [&](const fs::path& tmp) {
        summary = run_stages(rig, o, tmp, control, start);
        write_text(tmp / kMarker, "blendmetric experiment report\n");
      },
      [](const fs::path& old) { return fs::exists(old / kMarker); });
  summary.index_html = out_dir / "index.html";
  control.report("done", 1.0);
  return summary;
}

}  // namespace blendmetric
