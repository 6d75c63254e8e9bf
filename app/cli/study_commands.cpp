// evaluate, experiment: Table 1 on given labels, and the whole study with its report.
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "blendmetric/evaluation/experiment_pipeline.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"
#include "cli_common.h"
#include "progress.h"

namespace blendmetric::cli {
namespace {

std::vector<double> parse_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double v;
    if (!parse_finite_double(item, v) || v < 0) throw InputError(option + ": '" + item + "' is not a number >= 0");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(option + ": empty list");
  return out;
}

void print_table1(const EvaluationResult& r) {
  std::printf("%-26s %10s %10s %12s\n", "metric", "test acc.", "95% +/-", "cv/train");
  for (const auto& m : r.table1) {
    std::printf("%-26s %9.2f%% %9.2f%% %11.2f%%\n", m.name.c_str(), 100 * m.test.mean, 100 * m.test.half_width,
                100 * m.cv.mean);
  }
  std::printf("(%d seeded 70/30 splits of %d + %d triplets; lambda %g by cross-validation)\n", r.repeats,
              r.train_tuples, r.test_tuples, r.chosen_lambda);
}

struct EvalArgs {
  std::string lambdas = "0.1";
  int repeats = 10;
  int folds = 5;
  unsigned long seed = 1;
};

void add_eval_args(CLI::App& cmd, EvalArgs& a) {
  cmd.add_option("--lambda-grid", a.lambdas, "Comma-separated lambdas chosen among by cross-validation (default 0.1)");
  cmd.add_option("--repeats", a.repeats, "Seeded 70/30 splits to average over (default 10)");
  cmd.add_option("--folds", a.folds, "Cross-validation folds on each training part (default 5)");
  cmd.add_option("--seed", a.seed, "Seed (default 1)");
}

EvaluationOptions eval_options(const EvalArgs& a) {
  EvaluationOptions o;
  o.lambdas = parse_list(a.lambdas, "--lambda-grid");
  if (a.repeats < 1) throw InputError("--repeats: must be >= 1");
  if (a.folds < 2) throw InputError("--folds: must be >= 2");
  o.repeats = a.repeats;
  o.folds = a.folds;
  o.seed = a.seed;
  return o;
}

}  // namespace

void register_study_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand("evaluate", "Table 1: prediction accuracy of the six metrics on labelled triplets");
    auto rig_args = std::make_shared<RigArgs>();
    auto feat = std::make_shared<FeatureArgs>();
    auto ev = std::make_shared<EvalArgs>();
    auto expressions = std::make_shared<std::string>();
    auto labels = std::make_shared<std::string>();
    auto params = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args, {{expressions.get(), "expressions.csv"}});
    add_feature_args(*cmd, *feat);
    add_eval_args(*cmd, *ev);
    cmd->add_option("--labels", *labels, "labels.csv")->required();
    cmd->add_option("--parametric-columns", *params,
                    "Expression columns forming the parametric description (globs, e.g. 'emo_*'; default: the "
                    "rig's target weights)");
    cmd->add_option("-o,--output", *out, "Table 1 as CSV");
    cmd->callback([=] {
      Rig rig = load_rig_args(*rig_args);
      const FeatureOptions fo = feature_options(*feat, rig);
      const EvaluationOptions eo = eval_options(*ev);
      const ExpressionSet e = read_expression_set(*expressions, rig, *params);
      StudyData d;
      d.ids = e.ids;
      d.euclidean = euclidean_distance_matrix(rig, e.weights);
      FeatureExtractor fx(rig, fo);
      d.features.resize(e.size(), kNumFeatures);
      for (int i = 0; i < e.size(); ++i) d.features.row(i) = fx.compute(e.weights.row(i).transpose()).transpose();
      d.params = params->empty() ? e.weights : e.extra;
      if (!params->empty() && e.extra.cols() == 0) throw InputError("--parametric-columns: no column matches");
      d.labels = read_labels(*labels, e);
      Progress bar("evaluate", 1000);
      const EvaluationResult r = evaluate_metrics(d, eo, [&](int done, int total) {
        bar.step(static_cast<long>(done) * 1000 / std::max(1, total));
      });
      print_table1(r);
      if (!out->empty()) {
        write_file_atomically(*out, [&](std::ostream& o) {
          o << "metric,test_accuracy_mean,ci95_half_width,cv_accuracy_mean,repeats\n";
          for (const auto& m : r.table1) {
            o << m.name << ',' << m.test.mean << ',' << m.test.half_width << ',' << m.cv.mean << ',' << m.test.n << '\n';
          }
        });
      }
    });
  }
  {
    auto* cmd = app.add_subcommand("experiment", "Run the whole study, from the grid to the report");
    auto rig_args = std::make_shared<RigArgs>();
    auto feat = std::make_shared<FeatureArgs>();
    auto ev = std::make_shared<EvalArgs>();
    auto opt = std::make_shared<ExperimentOptions>();
    auto out = std::make_shared<std::string>();
    auto expressions = std::make_shared<std::string>();
    auto responses = std::make_shared<std::string>();
    auto clusters = std::make_shared<std::string>();
    auto observers = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args);
    add_feature_args(*cmd, *feat);
    add_eval_args(*cmd, *ev);
    cmd->add_option("--count", opt->count, "Expressions selected from the grid (default 28)");
    cmd->add_option("--step", opt->grid_step, "Grid step (default 0.1)");
    cmd->add_option("--min-distance", opt->min_distance, "Imperceptibility threshold (default 0.001)");
    cmd->add_option("--votes", opt->simulation.votes_per_triplet, "Simulated votes per triplet (default 20)");
    cmd->add_option("--expressions", *expressions, "Use these expressions instead of the grid selection");
    cmd->add_option("--responses", *responses, "Use these judgments (responses.csv) instead of simulated observers");
    cmd->add_option("--observers", *observers, "Who made the given judgments, for the report and metric.json");
    cmd->add_option("--parametric-columns", opt->parametric_columns,
                    "Expression columns forming the parametric description (globs, e.g. 'emo_*')");
    cmd->add_option("--face", opt->face, "Provenance: the face, stored in metric.json (default: the rig's name)");
    cmd->add_option("--protocol", opt->protocol, "Provenance: how the judgments were collected");
    cmd->add_option("--clusters", *clusters, "Experimental clusters CSV (id,cluster) for the clustering evaluation");
    auto no_thumbnails = std::make_shared<bool>(false);
    cmd->add_flag("--no-thumbnails", *no_thumbnails, "Leave the face thumbnails out of the report");
    cmd->add_option("-o,--output", *out, "Report folder (index.html and the data beside it)")->required();
    cmd->callback([=] {
      Rig rig = load_rig_args(*rig_args);
      ExperimentOptions o = *opt;
      o.features = feature_options(*feat, rig);
      o.evaluation = eval_options(*ev);
      o.seed = ev->seed;
      o.expressions_file = *expressions;
      o.responses_file = *responses;
      o.clusters_file = *clusters;
      o.observers = *observers;
      if (!*no_thumbnails) o.thumbnails = report_thumbnails;
      Progress bar("experiment", 1000);
      const ExperimentSummary s = run_experiment(rig, o, *out, [&](const std::string&, double f) {
        bar.step(static_cast<long>(f * 1000));
      });
      print_table1(s.evaluation);
      std::printf("%d expressions, %d triplets, %d responses, %d labels; %.1f s\nreport: %s\n", s.expressions,
                  s.triplets, s.responses, s.labels, s.seconds, s.index_html.c_str());
    });
  }
}

}  // namespace blendmetric::cli
