// learn, distance, matrix: the learned perceptual metric (paper 3.6) and its use.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "blendmetric/evaluation/metric_evaluation.h"
#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/features/feature_table.h"
#include "blendmetric/features/rig_span.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/judgments/labels.h"
#include "blendmetric/metric/expression_metric.h"
#include "blendmetric/metric/metric_learning.h"
#include "blendmetric/metric/vertex_distance.h"
#include "blendmetric/report/svg_charts.h"
#include "blendmetric/rig/rig_fingerprint.h"
#include "cli_common.h"
#include "progress.h"

namespace blendmetric::cli {
namespace {

// The feature rows as an id-only expression set, so labels can name them.
ExpressionSet ids_of(const FeatureTable& t) {
  ExpressionSet e;
  e.ids = t.ids;
  return e;
}

}  // namespace

void register_metric_commands(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand(
        "learn", "Learn the perceptual metric (Eq. 4-6) from labels and features");
    auto labels = std::make_shared<std::string>();
    auto features = std::make_shared<std::string>();
    auto parametric = std::make_shared<std::string>();
    auto rig_path = std::make_shared<std::string>();
    auto observers = std::make_shared<std::string>("unknown observers");
    auto out = std::make_shared<std::string>();
    auto lambda = std::make_shared<double>(0.1);
    auto seed = std::make_shared<unsigned>(1);
    auto scaling = std::make_shared<std::string>("min-max");
    auto weigh = std::make_shared<std::string>("all");
    auto floor = std::make_shared<double>(0.0);
    cmd->add_option("--labels", *labels, "labels.csv: ref,a,c,r,votes_a,votes_c")->required();
    cmd->add_option(
           "--features", *features,
           "features.csv: id,<55 features> or id,<55 + region features> (raw; normalised here)")
        ->required();
    cmd->add_option("--scaling", *scaling,
                    "min-max (over the rows of the features file, the paper's) or rig-span (by the "
                    "rig's own "
                    "span set; needs --rig)")
        ->check(CLI::IsMember({"min-max", "rig-span"}));
    cmd->add_option(
           "--weigh", *weigh,
           "Which features may get weight: all (default), paper (the 55) or regions (the region "
           "features); the others get weight 0")
        ->check(CLI::IsMember({"all", "paper", "regions"}));
    cmd->add_option("--lambda", *lambda, "L1 weight of Eq. 4 (default 0.1)");
    add_euclidean_floor_option(*cmd, *floor);
    cmd->add_option("--seed", *seed, "Seed of the random initial weights (default 1)");
    cmd->add_option("--parametric", *parametric,
                    "Expressions CSV whose weight columns are appended to the features (perceptual "
                    "+ parametric)");
    cmd->add_option("--rig", *rig_path,
                    "The rig the features came from, fingerprinted into metric.json");
    CLI::Option* observers_given = cmd->add_option(
        "--observers", *observers,
        "Who made the labels, stored as provenance (e.g. 'simulated observers'; default: "
        "'simulated observers' when the labels' quality report says every worker was one, else "
        "'unknown observers')");
    auto without = std::make_shared<std::string>();
    add_without_option(*cmd, *without);
    auto other_meshes = std::make_shared<std::string>();
    cmd->add_option("--other-meshes", *other_meshes,
                    "metric.json applied instead of the learned metric on rigs of another mesh "
                    "than --rig's (statistics pooled over one mesh's landmarks do not carry over "
                    "to another; needs --rig)");
    cmd->add_option("-o,--output", *out, "Output metric.json")->required();
    cmd->callback([=] {
      CommandInputs in{{*labels, *features, *parametric, *other_meshes}, {}};
      if (!rig_path->empty()) add_rig_input(in, rig_at(*rig_path));
      refuse_outputs_over_inputs(in, {*out});
      if (!(*lambda >= 0)) throw InputError("--lambda: must be >= 0");
      const AttributeMask no_weight = parse_attribute_list(*without, "--without");
      if (*weigh == "regions" && !without->empty())
        throw InputError("--without: needs --weigh paper or all; regions weighs no statistics");
      FeatureTable f = read_feature_table(*features);
      const bool regions =
          f.names.size() >= all_feature_names().size() &&
          std::equal(all_feature_names().begin(), all_feature_names().end(), f.names.begin());
      const std::vector<std::string>& base = regions ? all_feature_names() : feature_names();
      for (size_t j = 0; j < base.size(); ++j) {
        if (j >= f.names.size() || f.names[j] != base[j]) {
          throw InputError(
              *features, 1,
              "missing column '" + base[j] +
                  "' (the 55 feature names come first, then optionally the region features)");
        }
      }
      if (*floor > 0 && (!regions || *weigh == "paper")) {
        throw InputError(
            "--euclidean-floor: needs the region features (features --feature-set regions) and "
            "--weigh regions or all; the whole-face modes are region features");
      }
      f.names.resize(base.size());
      f.values.conservativeResize(Eigen::NoChange, static_cast<Eigen::Index>(base.size()));
      const bool span = *scaling == "rig-span";
      if (span && rig_path->empty())
        throw InputError("--scaling rig-span: give --rig, the rig the features came from");
      if (!other_meshes->empty() && rig_path->empty())
        throw InputError("--other-meshes: give --rig, the rig whose mesh the metric is for");
      std::shared_ptr<const LearnedMetric> other;
      if (!other_meshes->empty()) {
        other = std::make_shared<const LearnedMetric>(load_metric(*other_meshes));
        if (other->other_meshes)
          throw InputError(*other_meshes, 0, "has a metric for other meshes of its own");
      }
      std::unique_ptr<Rig> rig;
      if (!rig_path->empty()) rig = std::make_unique<Rig>(load_rig_args(rig_at(*rig_path)));
      if (!parametric->empty()) {
        const FeatureTable p = read_feature_table(*parametric);
        Eigen::MatrixXd joined(f.values.rows(), f.values.cols() + p.values.cols());
        for (size_t i = 0; i < f.ids.size(); ++i) {
          const int row = p.index_of(f.ids[i]);
          if (row < 0) throw InputError(*parametric, 0, "no row for expression '" + f.ids[i] + "'");
          joined.row(static_cast<Eigen::Index>(i)) << f.values.row(static_cast<Eigen::Index>(i)),
              p.values.row(row);
        }
        f.values = joined;
        f.names.insert(f.names.end(), p.names.begin(), p.names.end());
      }
      const auto l = read_labels(*labels, ids_of(f));
      FeatureRanges ranges = fit_ranges(f.values, f.names);
      if (span) {
        // The feature columns take the rig's span; parametric columns (weights) keep
        // their min-max ranges.
        FeatureOptions fo;
        fo.region_features = regions;
        const FeatureRanges r = rig_span_ranges(*rig, fo);
        const Eigen::Index nf = r.min.size();
        ranges.scaling = FeatureScaling::kRigSpan;
        ranges.min.head(nf) = r.min;
        ranges.max.head(nf) = r.max;
      }
      Eigen::MatrixXd normalized = f.values;
      apply_ranges(ranges, normalized);
      zero_unweighed_columns(normalized, f.names, parse_learned_features(*weigh, "--weigh"),
                             no_weight);
      MetricLearningOptions opt;
      opt.lambda = *lambda;
      opt.seed = *seed;
      use_region_learning(opt, f.names, *floor);
      MetricLearningSummary summary;
      LearnedMetric metric = learn_metric(normalized, l, opt, &summary);
      metric.feature_names = f.names;
      metric.ranges = ranges;
      metric.observers = *observers;
      if (observers_given->count() == 0) {
        const std::string named = observers_named_by_report(*labels);
        if (!named.empty()) metric.observers = named;
      }
      if (rig) metric.rig_fingerprint = rig_fingerprint(*rig);
      if (other) {
        metric.mesh_fingerprint = mesh_fingerprint(*rig);
        metric.other_meshes = other;
      }
      save_metric(metric, *out);
      std::printf(
          "objective %.6g after %d iterations in %.3f s; %d of %zu weights non-zero; %zu "
          "tuples%s\n",
          summary.objective, summary.iterations, summary.seconds, summary.nonzero, f.names.size(),
          l.size(), summary.converged ? "" : " (not converged)");
      std::printf("wrote %s\n", shown_output(*out).c_str());
    });
  }
  {
    auto* cmd = app.add_subcommand("distance", "Distance between two expressions of a rig");
    auto rig_args = std::make_shared<RigArgs>();
    auto feat = std::make_shared<FeatureArgs>();
    auto metric = std::make_shared<std::string>();
    auto a = std::make_shared<std::string>();
    auto b = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args);
    add_feature_args(*cmd, *feat);
    cmd->add_option(
        "--metric", *metric,
        "metric.json of a learned perceptual metric (default: the shipped metric learned from an "
        "AI-observer panel on ICT-FaceKit)");
    cmd->add_option("--a", *a, std::string("Weights of the first expression: ") + kWeightsSyntax)
        ->required();
    cmd->add_option("--b", *b, "Weights of the second expression, as --a")->required();
    auto expressions = std::make_shared<std::string>();
    cmd->add_option("--expressions", *expressions,
                    "Expression set CSV: --a and --b may then be its ids (an id before weights)");
    cmd->callback([=] {
      Rig rig = load_rig_args(*rig_args);
      const ExpressionSet set =
          expressions->empty() ? ExpressionSet{} : read_expressions(*expressions, rig);
      // An id of the set, else weights in any form parse_weights takes.
      auto weights_of = [&](const std::string& text, const std::string& field) {
        if (const int row = set.index_of(text); row >= 0)
          return Eigen::VectorXd(set.weights.row(row).transpose());
        try {
          return parse_weights(text, rig, field);
        } catch (const InputError& e) {
          if (expressions->empty()) throw;
          throw InputError(field + ": '" + text + "' is no id of " + *expressions +
                           " and not weights (" + e.what() + ")");
        }
      };
      const Eigen::VectorXd wa = weights_of(*a, "--a"), wb = weights_of(*b, "--b");
      const FeatureOptions opt = feature_options(*feat, rig);
      bool refit = false, other_mesh = false;
      const LearnedMetric m = adapt_metric(
          metric->empty() ? default_metric() : load_metric(*metric), rig, opt, &refit, &other_mesh);
      FeatureExtractor fx(rig, metric_feature_options(m, opt));
      const Eigen::VectorXd fa = metric_input(m, fx.compute(wa), wa, rig, *metric);
      const Eigen::VectorXd fb = metric_input(m, fx.compute(wb), wb, rig, *metric);
      std::printf("perceptual  %.6g   (%s)\n", m.distance(fa, fb),
                  adapted_metric_name(m, refit, other_mesh).c_str());
      std::printf("euclidean   %.6g   (mean vertex distance, unit-box units)\n",
                  VertexDistance(rig)(wa, wb));
      std::printf("parametric  %.6g   (distance between weight vectors)\n", (wa - wb).norm());
    });
  }
  {
    auto* cmd = app.add_subcommand(
        "matrix", "Distance matrix of an expression set (CSV and an SVG heat map)");
    auto rig_args = std::make_shared<RigArgs>();
    auto feat = std::make_shared<FeatureArgs>();
    auto expressions = std::make_shared<std::string>();
    auto metric = std::make_shared<std::string>("default");
    auto out = std::make_shared<std::string>();
    add_rig_args(*cmd, *rig_args, {{expressions.get(), "expressions.csv"}});
    add_feature_args(*cmd, *feat);
    cmd->add_option(
        "--metric", *metric,
        "metric.json, default (the shipped AI-observer-panel metric; the default), euclidean, "
        "parametric, dominant or uniform");
    cmd->add_option("-o,--output", *out, "Output CSV (an .svg heat map is written beside it)")
        ->required();
    cmd->callback([=] {
      std::filesystem::path svg = *out;
      svg.replace_extension(".svg");
      CommandInputs in{{*expressions, *metric, feat->landmarks_file}, {}};
      add_rig_input(in, *rig_args);
      refuse_outputs_over_inputs(in, {*out, svg});
      Rig rig = load_rig_args(*rig_args);
      const FeatureOptions opt = feature_options(*feat, rig);
      const ExpressionSet e = read_expressions(*expressions, rig);
      std::string label;
      Progress bar("matrix", 1000);
      const Eigen::MatrixXd d = distance_matrix(
          rig, e.weights, *metric, opt, &label,
          RunControl{[&](const std::string&, double f) { bar.step(static_cast<long>(f * 1000)); }});
      const auto heat_map = side_output(*out, svg, "the SVG heat map");
      OutputBatch outputs;  // the CSV and its heat map together or not at all
      write_feature_table(*out, "id", FeatureTable{e.ids, e.ids, d});
      if (heat_map)
        write_file_atomically(*heat_map,
                              [&](std::ostream& o) { o << svg_heatmap(label, d, e.ids); });
      outputs.commit();
      std::printf("%s: %d x %d written to %s%s%s\n", label.c_str(), e.size(), e.size(),
                  shown_output(*out).c_str(), heat_map ? " and " : "",
                  heat_map ? heat_map->c_str() : "");
    });
  }
}

}  // namespace blendmetric::cli
