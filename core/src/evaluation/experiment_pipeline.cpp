#include "blendmetric/evaluation/experiment_pipeline.h"

#include "blendmetric/evaluation/study_data.h"

#include "blendmetric/io/atomic_folder.h"


#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "blendmetric/evaluation/clustering.h"
#include "blendmetric/evaluation/correlation.h"
#include "blendmetric/evaluation/embedding.h"
#include "blendmetric/experiment/expression_grid.h"
#include "blendmetric/judgments/labels.h"
#include "blendmetric/experiment/response_triplets.h"
#include "blendmetric/features/feature_ranges.h"
#include "blendmetric/features/feature_table.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/baseline_distances.h"
#include "blendmetric/report/svg_charts.h"
#include "blendmetric/rig/rig_fingerprint.h"

namespace blendmetric {
namespace fs = std::filesystem;
namespace {

constexpr const char* kMarker = ".blendmetric-experiment";

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void write_text(const fs::path& p, const std::string& text) {
  write_file_atomically(p, [&](std::ostream& o) { o << text; });
}

void write_matrix(const fs::path& p, const std::vector<std::string>& ids, const Eigen::MatrixXd& m) {
  write_feature_table(p, "id", FeatureTable{ids, ids, m});
}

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
    if (it == by_id.end()) throw InputError(path.string(), 0, "no cluster for expression '" + id + "'");
    auto pos = std::find(names.begin(), names.end(), it->second);
    if (pos == names.end()) {
      names.push_back(it->second);
      pos = names.end() - 1;
    }
    out.push_back(static_cast<int>(pos - names.begin()));
  }
  return out;
}

void prepare_output(const fs::path& out) {
  if (fs::exists(out) && !fs::is_empty(out) && !fs::exists(out / kMarker)) {
    throw InputError(out.string(), 0, "exists and is not an earlier experiment report; choose another folder");
  }
}

}  // namespace

ExperimentSummary run_experiment(const Rig& rig, const ExperimentOptions& o, const fs::path& out_dir,
                                 const std::function<void(const std::string&, double)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  auto stage = [&](const std::string& s, double f) {
    if (progress) progress(s, f);
  };
  prepare_output(out_dir);
  ExperimentSummary summary;
  write_folder_atomically(out_dir, [&](const fs::path& tmp) {
    const bool given = !o.responses_file.empty();
    // 1. Expressions.
    stage("expressions", 0.0);
    ExpressionSet e;
    double grid_count = 0;
    if (!o.expressions_file.empty()) {
      e = read_expression_set(o.expressions_file, rig);
    } else {
      const ExpressionSet grid = expression_grid(rig, o.grid_step);
      grid_count = grid.size();
      e = select_uniform_by_distance(rig, grid, o.count);
    }
    if (given && o.expressions_file.empty()) throw InputError("--responses: give the --expressions they judged");
    Eigen::MatrixXd params = e.weights;
    std::vector<std::string> param_names = rig.target_names;
    if (!o.parametric_columns.empty()) {
      ExtraColumns cols;
      try {
        cols = extra_columns(e, o.parametric_columns);
      } catch (const InputError& err) {
        throw InputError(std::string("--parametric-columns: ") + err.what());
      }
      params = cols.values;
      param_names = cols.names;
    }
    write_expression_set(tmp / "expressions.csv", rig, e);
    std::vector<std::string> faces;  // thumbnail per expression, relative to the report
    if (o.thumbnails) {
      stage("thumbnails", 0.02);
      fs::create_directories(tmp / "faces");
      for (const auto& f : o.thumbnails(rig, e, tmp / "faces")) faces.push_back("faces/" + f);
    }
    // A row of face thumbnails with their ids, for the expressions `rows`.
    auto face_strip = [&](const std::vector<int>& rows) {
      std::ostringstream strip;
      strip << "<div class=\"faces\">";
      for (int i : rows) {
        const std::string id = xml_escape(e.ids[static_cast<size_t>(i)]);
        strip << "<figure><img src=\"" << xml_escape(faces[static_cast<size_t>(i)]) << "\" alt=\"" << id
              << "\"><figcaption>" << id << "</figcaption></figure>";
      }
      strip << "</div>\n";
      return strip.str();
    };

    // 2-4. Triplets, responses, labels.
    stage("judgments", 0.05);
    std::vector<Triplet> triplets;
    std::vector<std::string> triplet_ids;
    std::vector<Response> responses;
    std::vector<QualificationItem> qualification;
    std::string observers = o.observers;
    ExpressionSet label_space = e;
    if (given) {
      responses = read_responses(o.responses_file);
      const ResponseTriplets rt = triplets_from_responses(responses);
      for (const auto& id : rt.expressions.ids) {
        if (e.index_of(id) < 0) {
          throw InputError(o.responses_file.string(), 0, "expression '" + id + "' is not in the expressions file");
        }
      }
      for (size_t t = 0; t < rt.triplets.size(); ++t) {
        const Triplet& q = rt.triplets[t];
        triplets.push_back({e.index_of(rt.expressions.ids[q.ref]), e.index_of(rt.expressions.ids[q.a]),
                            e.index_of(rt.expressions.ids[q.c])});
      }
      triplet_ids = rt.triplet_ids;
      if (observers.empty()) observers = "observers of " + o.responses_file.filename().string();
    } else {
      triplets = all_triplets(rig, e, o.min_distance);
      char id[32];
      for (size_t t = 0; t < triplets.size(); ++t) {
        std::snprintf(id, sizeof id, "q%04zu", t + 1);
        triplet_ids.emplace_back(id);
      }
      write_triplets(tmp / "triplets.csv", e, triplets);
      const PerceptionModel model = make_perception_model(rig.target_names);
      QualificationOptions q;
      q.seed = o.seed;
      qualification = qualification_test(model.distances(e.weights), q);
      SimulationOptions sim = o.simulation;
      sim.seed = o.seed;
      responses = simulate_triplet_study(e, model, triplets, triplet_ids, qualification, sim).responses;
      write_responses(tmp / "responses.csv", responses);
      write_qualification(tmp / "qualification.csv", e, qualification);
      if (observers.empty()) {
        observers = "SIMULATED observers (Blendmetric perception model, seed " + std::to_string(o.seed) + ")";
      }
    }
    summary.triplets = static_cast<int>(triplets.size());
    summary.responses = static_cast<int>(responses.size());
    const AggregationResult agg = aggregate_responses(responses, e, triplets, triplet_ids, qualification, o.aggregation);
    write_labels(tmp / "labels.csv", e, agg.labels);
    write_quality_report(tmp / "quality.json", agg.report);
    write_text(tmp / "quality.txt", quality_report_text(agg.report));
    summary.labels = static_cast<int>(agg.labels.size());
    summary.expressions = e.size();

    // 5. Features.
    stage("features", 0.15);
    StudyData data = study_data(rig, e, o.features, o.learned);
    write_feature_table(tmp / "features.csv", "id", FeatureTable{e.ids, data.feature_names, data.features});

    // 6. Table 1, over splits of the triplets (the paper's) and of the expressions.
    data.params = params;
    data.param_names = param_names;
    data.labels = agg.labels;
    EvaluationOptions eo = o.evaluation;
    eo.seed = o.seed;
    summary.evaluation = evaluate_metrics(data, eo, [&](int done, int total) {
      stage("evaluation", 0.2 + 0.45 * done / std::max(1, total));
    });
    EvaluationOptions ex = eo;
    ex.unit = SplitUnit::kExpressions;
    ex.repeats = o.expression_repeats;
    summary.expression_evaluation = evaluate_metrics(data, ex, [&](int done, int total) {
      stage("evaluation (held-out expressions)", 0.65 + 0.25 * done / std::max(1, total));
    });
    const EvaluationResult& ev = summary.evaluation;

    // 7. The metric learned on all labels.
    stage("metric", 0.9);
    const Eigen::MatrixXd fn = normalized_features(data);
    MetricLearningOptions lo = eo.learning;
    lo.lambda = ev.chosen_lambda;
    lo.seed = static_cast<unsigned>(o.seed);
    if (data.learned != LearnedFeatures::kPaper) lo.groups = learning_groups(data.feature_names);
    MetricLearningSummary ls;
    LearnedMetric metric = study_metric(data, learn_metric(fn, agg.labels, lo, &ls));
    const std::vector<std::string>& names = data.feature_names;
    const EvaluationResult& exv = summary.expression_evaluation;
    metric.observers = observers;
    metric.rig_fingerprint = rig_fingerprint(rig);
    metric.face = o.face.empty() ? rig.name : o.face;
    metric.protocol = !o.protocol.empty() ? o.protocol
                      : given ? "judgments from " + o.responses_file.filename().string()
                              : "simulated triplet study: 12-question HITs with 2 swapped controls, " +
                                    std::to_string(o.simulation.votes_per_triplet) + " votes per triplet";
    {
      const std::time_t now = std::time(nullptr);
      char date[16];
      std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
      metric.created = date;
    }
    double euclid_cv = 0;
    const double perceptual_cv =
        cross_validated_accuracy(fn, agg.labels, eo.folds, o.seed, lo, &data.euclidean, &euclid_cv);
    metric.accuracy = {{"perceptual_cv", perceptual_cv},
                       {"euclidean_cv", euclid_cv},
                       {"perceptual_test_mean", ev.table1[4].test.mean},
                       {"euclidean_test_mean", ev.table1[0].test.mean},
                       {"perceptual_heldout_expressions_mean", exv.table1[4].test.mean},
                       {"euclidean_heldout_expressions_mean", exv.table1[0].test.mean}};
    save_metric(metric, tmp / "metric.json");
    const Eigen::MatrixXd D_perc = weighted_feature_distance_matrix(fn, metric.weights);
    const Eigen::MatrixXd D_param = parametric_distance_matrix(params);
    write_matrix(tmp / "distances_euclidean.csv", e.ids, data.euclidean);
    write_matrix(tmp / "distances_parametric.csv", e.ids, D_param);
    write_matrix(tmp / "distances_perceptual.csv", e.ids, D_perc);
    write_text(tmp / "heatmap_euclidean.svg", svg_heatmap("Euclidean distance", data.euclidean, e.ids));
    write_text(tmp / "heatmap_parametric.svg", svg_heatmap("Parametric distance", D_param, e.ids));
    write_text(tmp / "heatmap_perceptual.svg", svg_heatmap("Perceptual distance", D_perc, e.ids));

    // Fig. 8: the largest weights.
    std::vector<int> order(names.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return metric.weights[a] > metric.weights[b]; });
    std::vector<std::string> top_names;
    std::vector<double> top_values;
    std::ostringstream weights_csv;
    weights_csv << "feature,weight\n";
    for (int j : order) weights_csv << names[static_cast<size_t>(j)] << ',' << fmt("%.10g", metric.weights[j]) << '\n';
    // One bar per learning group: a region's modes and halves share their weight.
    for (size_t k = 0; k < order.size() && top_names.size() < 10 && metric.weights[order[k]] > 0; ++k) {
      const std::string group = region_feature_group(names[static_cast<size_t>(order[k])]);
      if (std::find(top_names.begin(), top_names.end(), group) != top_names.end()) continue;
      top_names.push_back(group);
      top_values.push_back(metric.weights[order[k]]);
    }
    write_text(tmp / "weights.csv", weights_csv.str());
    write_text(tmp / "weights.svg", svg_bar_chart("Largest feature weights of the learned metric", top_names, top_values));

    // Table 1 figures and CSVs, for both kinds of split.
    auto write_table1 = [&](const EvaluationResult& r, const std::string& name, const std::string& title) {
      std::ostringstream t1;
      t1 << "metric,test_accuracy_mean,ci95_low,ci95_high,cv_accuracy_mean,repeats\n";
      std::vector<std::string> t1_names;
      std::vector<double> t1_means, t1_err;
      for (const auto& m : r.table1) {
        t1 << m.name << ',' << fmt("%.6f", m.test.mean) << ',' << fmt("%.6f", m.test.mean - m.test.half_width) << ','
           << fmt("%.6f", m.test.mean + m.test.half_width) << ',' << fmt("%.6f", m.cv.mean) << ',' << m.test.n << '\n';
        t1_names.push_back(m.name);
        t1_means.push_back(100 * m.test.mean);
        t1_err.push_back(100 * m.test.half_width);
      }
      write_text(tmp / (name + ".csv"), t1.str());
      write_text(tmp / (name + ".svg"), svg_bar_chart(title, t1_names, t1_means, t1_err, "%"));
    };
    write_table1(ev, "table1", "Prediction accuracy on test triplets (mean, 95% interval)");
    write_table1(exv, "table1_heldout_expressions",
                 "Prediction accuracy on triplets of held-out expressions (mean, 95% interval)");

    // 8. Table 2.
    const Eigen::VectorXd ue = upper_triangle(data.euclidean), up = upper_triangle(D_param),
                          uq = upper_triangle(D_perc);
    struct Pair {
      const char* name;
      const Eigen::VectorXd *x, *y;
    } pairs[] = {{"Euclidean vs parametric", &ue, &up},
                 {"Euclidean vs perceptual", &ue, &uq},
                 {"Parametric vs perceptual", &up, &uq}};
    std::ostringstream t2;
    t2 << "pair,pearson,spearman\n";
    std::ostringstream t2html;
    for (const auto& p : pairs) {
      const double pr = pearson(*p.x, *p.y), sr = spearman(*p.x, *p.y);
      t2 << p.name << ',' << fmt("%.6f", pr) << ',' << fmt("%.6f", sr) << '\n';
      t2html << "<tr><td>" << p.name << "</td><td>" << fmt("%.3f", pr) << "</td><td>" << fmt("%.3f", sr)
             << "</td></tr>\n";
    }
    write_text(tmp / "table2.csv", t2.str());

    // 9. Clustering (4.4.2).
    stage("clustering", 0.95);
    std::vector<std::string> cluster_names;
    std::vector<int> experimental;
    std::string cluster_source;
    if (!o.clusters_file.empty()) {
      experimental = read_clusters(o.clusters_file, e.ids, cluster_names);
      cluster_source = "imported from " + o.clusters_file.filename().string();
    } else {
      bool has_seeds = true;
      for (const char* s : {"happy", "angry", "surprised", "sad"}) has_seeds = has_seeds && rig.target_index(s) >= 0;
      if (has_seeds && !given) {
        CategorisationOptions co;
        co.seed = o.seed;
        const auto cat = simulate_categorisation(e.weights, seed_faces(rig.target_names),
                                                 make_perception_model(rig.target_names), co);
        experimental = cat.clusters;
        cluster_names = {"happy", "angry", "surprised", "sad"};
        cluster_source = "SIMULATED categorisation experiment (50 simulated observers)";
      }
    }
    std::ostringstream clustering_html;
    if (!experimental.empty()) {
      const int k = static_cast<int>(cluster_names.size());
      std::ostringstream csv;
      csv << "id,experimental";
      struct Named {
        const char* name;
        const char* file;
        const Eigen::MatrixXd* D;
      } metrics[] = {{"Euclidean", "euclidean", &data.euclidean},
                     {"Parametric", "parametric", &D_param},
                     {"Perceptual", "perceptual", &D_perc}};
      std::vector<std::vector<int>> assignments;
      clustering_html << "<table><tr><th>Metric</th><th>Clustering accuracy (Eq. 7)</th></tr>\n";
      for (const auto& m : metrics) {
        csv << ',' << m.file;
        const Eigen::MatrixXd sym = 0.5 * (*m.D + m.D->transpose());
        const Eigen::MatrixXd xy = classical_mds(sym, 2);
        KMeansOptions ko;
        ko.k = k;
        ko.seed = o.seed;
        const KMeansResult km = kmeans(xy, ko);
        const double acc = clustering_accuracy(km.assignment, experimental);
        // Colour points by the matched experimental category and flag disagreements.
        Eigen::MatrixXd table = Eigen::MatrixXd::Zero(k, k);
        for (size_t i = 0; i < experimental.size(); ++i) table(km.assignment[i], experimental[i]) += 1;
        const std::vector<int> match = max_weight_assignment(table);
        std::vector<int> mapped(experimental.size());
        std::vector<bool> flagged(experimental.size());
        for (size_t i = 0; i < experimental.size(); ++i) {
          mapped[i] = match[km.assignment[i]];
          flagged[i] = mapped[i] != experimental[i];
        }
        assignments.push_back(mapped);
        write_text(tmp / (std::string("mds_") + m.file + ".svg"),
                   svg_scatter(std::string("MDS + k-means, ") + m.name + " (red ring: differs from experiment)", xy,
                               mapped, cluster_names, e.ids, flagged));
        clustering_html << "<tr><td>" << m.name << "</td><td>" << fmt("%.1f", acc) << "%</td></tr>\n";
      }
      clustering_html << "</table>\n<p>Experimental clusters: " << xml_escape(cluster_source)
                      << ". k-means (k = " << k << ", seeded, 20 restarts) on the 2D classical MDS embedding of each "
                      << "metric; clusters matched one-to-one to the categories in the best way.</p>\n<div class=\"row\">";
      for (const auto& m : metrics) {
        clustering_html << "<img src=\"mds_" << m.file << ".svg\" alt=\"MDS " << m.name << "\">";
      }
      clustering_html << "</div>\n";
      if (!faces.empty()) {
        clustering_html << "<h3>Faces by experimental category</h3>\n";
        for (int c = 0; c < k; ++c) {
          std::vector<int> rows;
          for (size_t i = 0; i < experimental.size(); ++i) {
            if (experimental[i] == c) rows.push_back(static_cast<int>(i));
          }
          clustering_html << "<p>" << xml_escape(cluster_names[static_cast<size_t>(c)]) << "</p>\n" << face_strip(rows);
        }
      }
      csv << '\n';
      for (size_t i = 0; i < experimental.size(); ++i) {
        csv << csv_escape(e.ids[i]) << ',' << cluster_names[experimental[i]];
        for (const auto& a : assignments) csv << ',' << cluster_names[a[i]];
        csv << '\n';
      }
      write_text(tmp / "clustering.csv", csv.str());
    } else {
      clustering_html << "<p>No clustering evaluation: the rig has no happy, angry, surprised and sad targets to "
                         "seed a categorisation experiment and no clusters file was given (--clusters).</p>\n";
    }

    // 10. The report page.
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ostringstream h;
    h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Blendmetric experiment report</title>\n"
         "<style>body{font-family:Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;color:#222;padding:0 1em}"
         "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 10px;text-align:left}"
         "th{background:#f3f3f3}.note{background:#fff6d6;border:1px solid #e6c84f;padding:.6em 1em}"
         ".row{display:flex;flex-wrap:wrap;gap:8px}.row img{width:32%;min-width:300px}"
         "img{max-width:100%;margin:.5em 0}.faces{display:flex;flex-wrap:wrap;gap:4px}"
         ".faces figure{margin:0;width:96px;text-align:center;font-size:11px}.faces img{width:96px;margin:0}pre{background:#f7f7f7;padding:1em;overflow:auto}</style></head><body>\n";
    h << "<h1>Blendmetric experiment report</h1>\n<p>Rig <b>" << xml_escape(rig.name) << "</b> ("
      << rig.num_vertices() << " vertices, " << rig.num_targets() << " targets, " << to_string(rig.constraint)
      << " constraint). " << e.size() << " expressions";
    if (grid_count > 0) h << " selected from a grid of " << static_cast<long>(grid_count);
    h << ", " << triplets.size() << " triplets, " << responses.size() << " responses, " << agg.labels.size()
      << " labelled triplets. Seed " << o.seed << "; " << fmt("%.1f", summary.seconds) << " s.</p>\n";
    h << "<p class=\"note\">Judgments: <b>" << xml_escape(observers) << "</b>."
      << (given ? "" : " These are simulated observers for demonstration and testing, not people.") << "</p>\n";
    h << "<h2>Table 1: prediction accuracy</h2>\n<p>Mean over " << ev.repeats << " seeded 70/30 splits ("
      << ev.train_tuples << " training / " << ev.test_tuples
      << " test triplets each) with the 95% interval of the mean; the learned metrics' lambda chosen by "
      << eo.folds << "-fold cross-validation on each training part.</p>\n<table><tr><th>Metric</th><th>Test accuracy</th>"
         "<th>95% interval</th><th>Cross-validated / training accuracy</th></tr>\n";
    auto table1_html = [&](const EvaluationResult& r) {
      for (const auto& m : r.table1) {
        h << "<tr><td>" << m.name << "</td><td>" << fmt("%.2f", 100 * m.test.mean) << "%</td><td>± "
          << fmt("%.2f", 100 * m.test.half_width) << "</td><td>" << fmt("%.2f", 100 * m.cv.mean) << "%</td></tr>\n";
      }
    };
    table1_html(ev);
    h << "</table>\n<img src=\"table1.svg\" alt=\"Table 1 chart\">\n";
    h << "<h3>Held-out expressions</h3>\n<p>Mean over " << exv.repeats << " seeded splits of the expressions ("
      << fmt("%.0f", 100 * ex.expression_train_share) << "% train; on average " << exv.train_tuples << " training / "
      << exv.test_tuples
      << " test triplets): every test triplet is made of three expressions the metric never saw, the figure that "
         "predicts judgments of new faces.</p>\n<table><tr><th>Metric</th><th>Test accuracy</th>"
         "<th>95% interval</th><th>Cross-validated / training accuracy</th></tr>\n";
    table1_html(exv);
    h << "</table>\n<img src=\"table1_heldout_expressions.svg\" alt=\"Table 1, held-out expressions\">\n";
    h << "<p>Lambda: " << fmt("%g", ev.chosen_lambda) << " (grid:";
    for (const auto& [l, i] : ev.lambda_cv) h << ' ' << fmt("%g", l) << " → " << fmt("%.2f", 100 * i.mean) << "%";
    h << "). The metric learned on all labels has " << ls.nonzero << " of " << names.size()
      << " non-zero weights (objective " << fmt("%.4g", ls.objective) << ", " << ls.iterations << " iterations).</p>\n";
    h << "<h2>Table 2: correlation of distance matrices</h2>\n<table><tr><th>Pair</th><th>Pearson</th><th>Spearman</th></tr>\n"
      << t2html.str() << "</table>\n";
    h << "<h2>Feature weights (Fig. 8)</h2>\n<img src=\"weights.svg\" alt=\"feature weights\">\n";
    h << "<h2>Distance matrices (Fig. 10)</h2>\n<div class=\"row\"><img src=\"heatmap_euclidean.svg\" alt=\"Euclidean\">"
         "<img src=\"heatmap_parametric.svg\" alt=\"parametric\"><img src=\"heatmap_perceptual.svg\" alt=\"perceptual\"></div>\n";
    if (!faces.empty()) {
      std::vector<int> all(static_cast<size_t>(e.size()));
      std::iota(all.begin(), all.end(), 0);
      h << "<p>The faces, in the matrices' order (rendered identically framed by the Studio's renderer):</p>\n"
        << face_strip(all);
    }
    h << "<h2>Clustering (Fig. 14, Eq. 7)</h2>\n" << clustering_html.str();
    h << "<h2>Quality control</h2>\n<pre>" << xml_escape(quality_report_text(agg.report)) << "</pre>\n";
    h << "<h2>Files</h2>\n<p>expressions.csv, " << (given ? "" : "triplets.csv, responses.csv, qualification.csv, ")
      << "labels.csv, quality.json, features.csv, metric.json, weights.csv, table1.csv, table1_heldout_expressions.csv, table2.csv, "
         "distances_*.csv, clustering.csv and the SVG figures are beside this page.</p>\n</body></html>\n";
    write_text(tmp / "index.html", h.str());
    write_text(tmp / kMarker, "blendmetric experiment report\n");
  }, [](const fs::path& old) { return fs::exists(old / kMarker); });
  summary.index_html = out_dir / "index.html";
  stage("done", 1.0);
  return summary;
}

}  // namespace blendmetric
