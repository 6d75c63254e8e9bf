// evaluate, experiment: Table 1 on given labels, and the whole study with its report.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <sstream>

#include "blendmetric/evaluation/experiment_pipeline.h"
#include "blendmetric/evaluation/study_data.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/metric/expression_metric.h"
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
    if (!parse_finite_double(item, v) || v < 0)
      throw InputError(option + ": '" + item + "' is not a number >= 0");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(option + ": empty list");
  return out;
}

void print_table1(const EvaluationResult& r) {
  std::printf("%-26s %10s %10s %12s\n", "metric", "test acc.", "95% +/-", "cv/train");
  for (const auto& m : r.table1) {
    std::printf("%-26s %9.2f%% %9.2f%% %11.2f%%\n", m.name.c_str(), 100 * m.test.mean,
                100 * m.test.half_width, 100 * m.cv.mean);
  }
  if (r.unit == SplitUnit::kExpressions) {
    std::printf(
        "(%d seeded splits of the expressions, test triplets made only of held-out expressions: on "
        "average "
        "%d + %d triplets; lambda %g by cross-validation)\n",
        r.repeats, r.train_tuples, r.test_tuples, r.chosen_lambda);
  } else {
    std::printf("(%d seeded splits of the triplets, %d + %d; lambda %g by cross-validation)\n",
                r.repeats, r.train_tuples, r.test_tuples, r.chosen_lambda);
  }
}

struct EvalArgs {
  std::string lambdas = "0.1";
  int repeats = 10;
  int folds = 5;
  unsigned long seed = 1;
  std::string features = "all";
  double euclidean_floor = 0;
  double train_share = 0.7;
};

void add_eval_args(CLI::App& cmd, EvalArgs& a) {
  cmd.add_option("--features", a.features,
                 "What the learned metric may weigh: all (the paper's 55 and the region features, "
                 "scaled by the "
                 "rig's span; the default), regions (the region features only) or paper (the "
                 "paper's pipeline: "
                 "the 55, min-max over the expressions)")
      ->check(CLI::IsMember({"paper", "regions", "all"}));
  cmd.add_option("--lambda-grid", a.lambdas,
                 "Comma-separated lambdas chosen among by cross-validation (default 0.1)");
  cmd.add_option("--repeats", a.repeats, "Seeded splits to average over (default 10)");
  cmd.add_option("--folds", a.folds, "Cross-validation folds on each training part (default 5)");
  cmd.add_option("--seed", a.seed, "Seed (default 1)");
  cmd.add_option("--train-share", a.train_share,
                 "Share of the triplets (or with --hold-out expressions, of the expressions) that "
                 "trains in each split (default 0.7, the paper's)");
  add_euclidean_floor_option(cmd, a.euclidean_floor);
}

EvaluationOptions eval_options(const EvalArgs& a) {
  EvaluationOptions o;
  o.lambdas = parse_list(a.lambdas, "--lambda-grid");
  if (a.repeats < 1) throw InputError("--repeats: must be >= 1");
  if (a.folds < 2) throw InputError("--folds: must be >= 2");
  o.repeats = a.repeats;
  o.folds = a.folds;
  o.seed = a.seed;
  if (!(a.train_share > 0 && a.train_share < 1))
    throw InputError("--train-share: must be between 0 and 1 (exclusive)");
  o.train_share = a.train_share;
  o.expression_train_share = a.train_share;
  if (a.euclidean_floor > 0 && a.features == "paper") {
    throw InputError(
        "--euclidean-floor: needs --features regions or all; the whole-face modes are region "
        "features");
  }
  o.euclidean_floor = a.euclidean_floor;
  return o;
}

}  // namespace

void register_study_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand(
        "evaluate", "Table 1: prediction accuracy of the six metrics on labelled triplets");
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
    cmd->add_option(
        "--parametric-columns", *params,
        "Expression columns forming the parametric description (globs, e.g. 'emo_*'; default: the "
        "rig's target weights)");
    auto hold_out = std::make_shared<std::string>("triplets");
    auto panels = std::make_shared<std::vector<std::string>>();
    auto score = std::make_shared<std::string>();
    cmd->add_option("--hold-out", *hold_out,
                    "What a split holds out: triplets (the paper's 70/30, the default) or "
                    "expressions (--train-share of the "
                    "expressions train; test triplets are made only of the others)")
        ->check(CLI::IsMember({"triplets", "expressions"}));
    cmd->add_option("--panel", *panels,
                    "Another panel learned together with the first: its expressions.csv and "
                    "labels.csv (repeatable; "
                    "ids must not clash). Table 1 is then reported per panel too, the parametric "
                    "metrics on the rig's "
                    "weights (--parametric-columns only names extra columns to read)")
        ->expected(2)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd->add_option("--metric", *score,
                    "Also score this metric.json (or 'default') as it is on all the labels, beside "
                    "the Euclidean "
                    "distance: a metric learned on another panel, tested on this one");
    auto without = std::make_shared<std::string>();
    add_without_option(*cmd, *without);
    cmd->add_option("-o,--output", *out, "Table 1 as CSV");
    cmd->callback([=] {
      const AttributeMask no_weight = parse_attribute_list(*without, "--without");
      if (ev->features == "regions" && !without->empty())
        throw InputError("--without: needs --features paper or all; regions weighs no statistics");
      Rig rig = load_rig_args(*rig_args);
      const FeatureOptions fo = feature_options(*feat, rig);
      EvaluationOptions eo = eval_options(*ev);
      if (*hold_out == "expressions") eo.unit = SplitUnit::kExpressions;
      // The first panel and any others, as one expression set with labels by source.
      std::vector<std::pair<std::string, std::string>> files{{*expressions, *labels}};
      for (size_t i = 0; i + 1 < panels->size(); i += 2)
        files.emplace_back((*panels)[i], (*panels)[i + 1]);
      ExpressionSet e;
      std::vector<LabeledTriplet> all_labels;
      std::vector<std::string> sources;
      std::vector<int> label_source;
      for (size_t p = 0; p < files.size(); ++p) {
        const ExpressionSet part = read_expressions(files[p].first, rig);
        const int offset = e.size();
        for (const std::string& id : part.ids) {
          if (e.index_of(id) >= 0)
            throw InputError(files[p].first, 0,
                             "expression id '" + id + "' is in an earlier panel too");
        }
        e.ids.insert(e.ids.end(), part.ids.begin(), part.ids.end());
        Eigen::MatrixXd w(e.weights.rows() + part.weights.rows(), part.weights.cols());
        w << e.weights, part.weights;
        e.weights = w;
        if (p == 0) {
          e.extra_names = part.extra_names;
          e.extra = part.extra;
        }
        for (LabeledTriplet l : read_labels(files[p].second, part)) {
          l.ref += offset;
          l.a += offset;
          l.c += offset;
          all_labels.push_back(l);
          label_source.push_back(static_cast<int>(p));
        }
        const std::filesystem::path f(files[p].first);
        sources.push_back(f.has_parent_path() && f.parent_path().has_filename()
                              ? f.parent_path().filename().string()
                              : f.stem().string());
      }
      StudyData d = study_data(rig, e, fo, parse_learned_features(ev->features, "--features"));
      d.without = no_weight;
      // Several panels: the parametric description is the rig's weights (their extra
      // columns, e.g. emo_*, are read but need not agree).
      d.params = e.weights;
      if (!params->empty() && files.size() == 1) {
        try {
          d.params = extra_columns(e, *params).values;
        } catch (const InputError& err) {
          throw InputError(std::string("--parametric-columns: ") + err.what());
        }
      }
      d.labels = all_labels;
      if (files.size() > 1) {
        d.sources = sources;
        d.label_source = label_source;
      }
      Progress bar("evaluate", 1000);
      const EvaluationResult r = evaluate_metrics(
          d, eo,
          RunControl{[&](const std::string&, double f) { bar.step(static_cast<long>(f * 1000)); }});
      print_table1(r);
      for (const auto& panel : files) {
        if (const std::string by = observers_named_by_report(panel.second); !by.empty())
          std::printf("labels %s: by %s (its quality report)\n", panel.second.c_str(), by.c_str());
      }
      for (const auto& [source, table] : r.by_source) {
        std::printf("%s:", source.c_str());
        for (const auto& m : table) {
          if (m.name == "Euclidean" || m.name == "Perceptual" || m.name == "Parametric") {
            std::printf("  %s %.2f%% +/- %.2f", m.name.c_str(), 100 * m.test.mean,
                        100 * m.test.half_width);
          }
        }
        std::printf("  (%d splits with test labels)\n", table.empty() ? 0 : table[0].test.n);
      }
      if (!score->empty()) {
        std::string label;
        const Eigen::MatrixXd D = distance_matrix(rig, e.weights, *score, fo, &label);
        std::vector<int> all(d.labels.size());
        std::iota(all.begin(), all.end(), 0);
        std::printf("%s on all %zu labels: %.2f%% (Euclidean %.2f%%)\n", label.c_str(),
                    d.labels.size(), 100 * prediction_accuracy(D, d.labels, all),
                    100 * prediction_accuracy(d.euclidean, d.labels, all));
      }
      if (!out->empty()) {
        write_file_atomically(*out, [&](std::ostream& o) {
          o << "metric,test_accuracy_mean,ci95_half_width,cv_accuracy_mean,repeats\n";
          for (const auto& m : r.table1) {
            o << m.name << ',' << m.test.mean << ',' << m.test.half_width << ',' << m.cv.mean << ','
              << m.test.n << '\n';
          }
        });
      }
    });
  }
  {
    auto* cmd =
        app.add_subcommand("experiment", "Run the whole study, from the grid to the report");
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
    cmd->add_option(
           "--expression-repeats", opt->expression_repeats,
           "Seeded splits of the expressions for the held-out-expressions Table 1 (default 50)")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--step", opt->grid_step, "Grid step (default 0.1)");
    cmd->add_option("--min-distance", opt->min_distance,
                    "Imperceptibility threshold (default 0.001)");
    cmd->add_option("--votes", opt->simulation.votes_per_triplet,
                    "Simulated votes per triplet (default 20)");
    cmd->add_option("--expressions", *expressions,
                    "Use these expressions instead of the grid selection");
    cmd->add_option("--responses", *responses,
                    "Use these judgments (responses.csv) instead of simulated observers");
    cmd->add_option("--observers", *observers,
                    "Who made the given judgments, for the report and metric.json");
    cmd->add_option("--parametric-columns", opt->parametric_columns,
                    "Expression columns forming the parametric description (globs, e.g. 'emo_*')");
    cmd->add_option("--face", opt->face,
                    "Provenance: the face, stored in metric.json (default: the rig's name)");
    cmd->add_option("--protocol", opt->protocol, "Provenance: how the judgments were collected");
    cmd->add_option("--clusters", *clusters,
                    "Experimental clusters CSV (id,cluster) for the clustering evaluation");
    auto no_thumbnails = std::make_shared<bool>(false);
    cmd->add_flag("--no-thumbnails", *no_thumbnails, "Leave the face thumbnails out of the report");
    cmd->add_option("-o,--output", *out, "Report folder (index.html and the data beside it)")
        ->required();
    cmd->callback([=] {
      Rig rig = load_rig_args(*rig_args);
      ExperimentOptions o = *opt;
      o.features = feature_options(*feat, rig);
      o.evaluation = eval_options(*ev);
      o.learned = parse_learned_features(ev->features, "--features");
      o.seed = ev->seed;
      o.expressions_file = *expressions;
      o.responses_file = *responses;
      o.clusters_file = *clusters;
      o.observers = *observers;
      if (!*no_thumbnails) o.thumbnails = report_thumbnails;
      Progress bar("experiment", 1000);
      const ExperimentSummary s = run_experiment(
          rig, o, *out,
          RunControl{[&](const std::string&, double f) { bar.step(static_cast<long>(f * 1000)); }});
      print_table1(s.evaluation);
      print_table1(s.expression_evaluation);
      std::printf("%s\nreport: %s\n", s.brief_report().c_str(), s.index_html.c_str());
    });
  }
}

}  // namespace blendmetric::cli
