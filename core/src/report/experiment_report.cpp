#include "blendmetric/report/experiment_report.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "blendmetric/features/region_features.h"
#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/report/svg_charts.h"

namespace blendmetric {
namespace fs = std::filesystem;
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void write_text(const fs::path& p, const std::string& text) {
  write_file_atomically(p, [&](std::ostream& o) { o << text; });
}

// A row of face thumbnails with their ids, for the expressions `rows`.
std::string face_strip(const ExpressionSet& e, const std::vector<std::string>& faces,
                       const std::vector<int>& rows) {
  std::ostringstream strip;
  strip << "<div class=\"faces\">";
  for (int i : rows) {
    const std::string id = xml_escape(e.ids[static_cast<size_t>(i)]);
    strip << "<figure><img src=\"" << xml_escape(faces[static_cast<size_t>(i)]) << "\" alt=\"" << id
          << "\"><figcaption>" << id << "</figcaption></figure>";
  }
  strip << "</div>\n";
  return strip.str();
}

// Fig. 8: weights.csv (every weight, largest first) and the bars of the ten largest
// learning groups (a region's modes and halves share their weight).
void write_weights(const fs::path& dir, const std::vector<std::string>& names,
                   const Eigen::VectorXd& weights) {
  std::vector<int> order(names.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return weights[a] > weights[b]; });
  std::vector<std::string> top_names;
  std::vector<double> top_values;
  std::ostringstream weights_csv;
  weights_csv << "feature,weight\n";
  for (int j : order)
    weights_csv << names[static_cast<size_t>(j)] << ',' << fmt("%.10g", weights[j]) << '\n';
  for (size_t k = 0; k < order.size() && top_names.size() < 10 && weights[order[k]] > 0; ++k) {
    const std::string group = region_feature_group(names[static_cast<size_t>(order[k])]);
    if (std::find(top_names.begin(), top_names.end(), group) != top_names.end()) continue;
    top_names.push_back(group);
    top_values.push_back(weights[order[k]]);
  }
  write_text(dir / "weights.csv", weights_csv.str());
  write_text(dir / "weights.svg",
             svg_bar_chart("Largest feature weights of the learned metric", top_names, top_values));
}

// Table 1 of one kind of split as <name>.csv and a bar chart <name>.svg.
void write_table1(const fs::path& dir, const EvaluationResult& r, const std::string& name,
                  const std::string& title) {
  std::ostringstream t1;
  t1 << "metric,test_accuracy_mean,ci95_low,ci95_high,cv_accuracy_mean,repeats\n";
  std::vector<std::string> t1_names;
  std::vector<double> t1_means, t1_err;
  for (const auto& m : r.table1) {
    t1 << m.name << ',' << fmt("%.6f", m.test.mean) << ','
       << fmt("%.6f", m.test.mean - m.test.half_width) << ','
       << fmt("%.6f", m.test.mean + m.test.half_width) << ',' << fmt("%.6f", m.cv.mean) << ','
       << m.test.n << '\n';
    t1_names.push_back(m.name);
    t1_means.push_back(100 * m.test.mean);
    t1_err.push_back(100 * m.test.half_width);
  }
  write_text(dir / (name + ".csv"), t1.str());
  write_text(dir / (name + ".svg"), svg_bar_chart(title, t1_names, t1_means, t1_err, "%"));
}

// table2.csv; returns the rows of the page's table.
std::string write_table2(const fs::path& dir, const std::vector<DistanceCorrelation>& table2) {
  std::ostringstream t2, t2html;
  t2 << "pair,pearson,spearman\n";
  for (const auto& p : table2) {
    t2 << p.pair << ',' << fmt("%.6f", p.pearson) << ',' << fmt("%.6f", p.spearman) << '\n';
    t2html << "<tr><td>" << p.pair << "</td><td>" << fmt("%.3f", p.pearson) << "</td><td>"
           << fmt("%.3f", p.spearman) << "</td></tr>\n";
  }
  write_text(dir / "table2.csv", t2.str());
  return t2html.str();
}

// The MDS scatter plots and clustering.csv; returns the page's clustering section.
std::string write_clustering(const fs::path& dir, const ExpressionSet& e,
                             const std::vector<std::string>& faces, const ExperimentClustering& c) {
  std::ostringstream html;
  if (c.experimental.empty()) {
    html
        << "<p>No clustering evaluation: the rig has no happy, angry, surprised and sad targets to "
           "seed a categorisation experiment and no clusters file was given (--clusters).</p>\n";
    return html.str();
  }
  const int k = static_cast<int>(c.names.size());
  html << "<table><tr><th>Metric</th><th>Clustering accuracy (Eq. 7)</th></tr>\n";
  for (const ClusteredMetric& m : c.metrics) {
    write_text(dir / ("mds_" + m.file + ".svg"),
               svg_scatter("MDS + k-means, " + m.name + " (red ring: differs from experiment)",
                           m.embedding, m.mapped, c.names, e.ids, m.flagged));
    html << "<tr><td>" << m.name << "</td><td>" << fmt("%.1f", m.accuracy) << "%</td></tr>\n";
  }
  html << "</table>\n<p>Experimental clusters: " << xml_escape(c.source) << ". k-means (k = " << k
       << ", seeded, 20 restarts) on the 2D classical MDS embedding of each "
       << "metric; clusters matched one-to-one to the categories in the best way.</p>\n<div "
          "class=\"row\">";
  for (const ClusteredMetric& m : c.metrics)
    html << "<img src=\"mds_" << m.file << ".svg\" alt=\"MDS " << m.name << "\">";
  html << "</div>\n";
  if (!faces.empty()) {
    html << "<h3>Faces by experimental category</h3>\n";
    for (int cat = 0; cat < k; ++cat) {
      std::vector<int> rows;
      for (size_t i = 0; i < c.experimental.size(); ++i) {
        if (c.experimental[i] == cat) rows.push_back(static_cast<int>(i));
      }
      html << "<p>" << xml_escape(c.names[static_cast<size_t>(cat)]) << "</p>\n"
           << face_strip(e, faces, rows);
    }
  }
  std::ostringstream csv;
  csv << "id,experimental";
  for (const ClusteredMetric& m : c.metrics) csv << ',' << m.file;
  csv << '\n';
  for (size_t i = 0; i < c.experimental.size(); ++i) {
    csv << csv_escape(e.ids[i]) << ',' << c.names[c.experimental[i]];
    for (const ClusteredMetric& m : c.metrics) csv << ',' << c.names[m.mapped[i]];
    csv << '\n';
  }
  write_text(dir / "clustering.csv", csv.str());
  return html.str();
}

const char* const kStyle =
    "<style>body{font-family:Helvetica,Arial,sans-serif;max-width:1100px;margin:2em "
    "auto;color:#222;padding:0 1em}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px "
    "10px;text-align:left}"
    "th{background:#f3f3f3}.note{background:#fff6d6;border:1px solid #e6c84f;padding:.6em 1em}"
    ".row{display:flex;flex-wrap:wrap;gap:8px}.row img{width:32%;min-width:300px}"
    "img{max-width:100%;margin:.5em 0}.faces{display:flex;flex-wrap:wrap;gap:4px}"
    ".faces figure{margin:0;width:96px;text-align:center;font-size:11px}.faces "
    "img{width:96px;margin:0}"
    "pre{background:#f7f7f7;padding:1em;overflow:auto}</style>";

}  // namespace

void write_experiment_report(const fs::path& dir, const Rig& rig, unsigned long seed,
                             const ExperimentResults& r) {
  const ExpressionSet& e = r.expressions.expressions;
  const EvaluationResult& ev = r.evaluation.triplet_splits;
  const EvaluationResult& exv = r.evaluation.expression_splits;
  const MetricLearningSummary& ls = r.learning.solver;
  const bool given = r.judgments.given;
  const ExperimentComparison& cmp = r.comparison;

  write_text(dir / "heatmap_euclidean.svg",
             svg_heatmap("Euclidean distance", cmp.euclidean, e.ids));
  write_text(dir / "heatmap_parametric.svg",
             svg_heatmap("Parametric distance", cmp.parametric, e.ids));
  write_text(dir / "heatmap_perceptual.svg",
             svg_heatmap("Perceptual distance", cmp.perceptual, e.ids));
  write_weights(dir, r.data.feature_names, r.learning.metric.weights);
  write_table1(dir, ev, "table1", "Prediction accuracy on test triplets (mean, 95% interval)");
  write_table1(dir, exv, "table1_heldout_expressions",
               "Prediction accuracy on triplets of held-out expressions (mean, 95% interval)");
  const std::string table2_rows = write_table2(dir, cmp.table2);
  const std::string clustering_html = write_clustering(dir, e, r.faces, r.clustering);

  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Blendmetric "
       "experiment report</title>\n"
    << kStyle << "</head><body>\n";
  h << "<h1>Blendmetric experiment report</h1>\n<p>Rig <b>" << xml_escape(rig.name) << "</b> ("
    << rig.num_vertices() << " vertices, " << rig.num_targets() << " targets, "
    << to_string(rig.constraint) << " constraint). " << e.size() << " expressions";
  if (r.expressions.grid_size > 0) h << " selected from a grid of " << r.expressions.grid_size;
  h << ", " << r.judgments.triplets.size() << " triplets, " << r.judgments.responses.size()
    << " responses, " << r.labels.labels.size() << " labelled triplets. Seed " << seed << "; "
    << fmt("%.1f", r.seconds) << " s.</p>\n";
  h << "<p class=\"note\">Judgments: <b>" << xml_escape(r.judgments.observers) << "</b>."
    << (given ? "" : " These are simulated observers for demonstration and testing, not people.")
    << "</p>\n";
  h << "<h2>Table 1: prediction accuracy</h2>\n<p>Mean over " << ev.repeats
    << " seeded 70/30 splits (" << ev.train_tuples << " training / " << ev.test_tuples
    << " test triplets each) with the 95% interval of the mean; the learned metrics' lambda chosen "
       "by "
    << r.evaluation.triplet_options.folds
    << "-fold cross-validation on each training part.</p>\n<table><tr><th>Metric</th><th>Test "
       "accuracy</th>"
       "<th>95% interval</th><th>Cross-validated / training accuracy</th></tr>\n";
  auto table1_html = [&](const EvaluationResult& t) {
    for (const auto& m : t.table1) {
      h << "<tr><td>" << m.name << "</td><td>" << fmt("%.2f", 100 * m.test.mean) << "%</td><td>± "
        << fmt("%.2f", 100 * m.test.half_width) << "</td><td>" << fmt("%.2f", 100 * m.cv.mean)
        << "%</td></tr>\n";
    }
  };
  table1_html(ev);
  h << "</table>\n<img src=\"table1.svg\" alt=\"Table 1 chart\">\n";
  h << "<h3>Held-out expressions</h3>\n<p>Mean over " << exv.repeats
    << " seeded splits of the expressions ("
    << fmt("%.0f", 100 * r.evaluation.expression_options.expression_train_share)
    << "% train; on average " << exv.train_tuples << " training / " << exv.test_tuples
    << " test triplets): every test triplet is made of three expressions the metric never saw, the "
       "figure that "
       "predicts judgments of new faces.</p>\n<table><tr><th>Metric</th><th>Test accuracy</th>"
       "<th>95% interval</th><th>Cross-validated / training accuracy</th></tr>\n";
  table1_html(exv);
  h << "</table>\n<img src=\"table1_heldout_expressions.svg\" alt=\"Table 1, held-out "
       "expressions\">\n";
  h << "<p>Lambda: " << fmt("%g", ev.chosen_lambda) << " (grid:";
  for (const auto& [l, i] : ev.lambda_cv)
    h << ' ' << fmt("%g", l) << " → " << fmt("%.2f", 100 * i.mean) << "%";
  h << "). The metric learned on all labels has " << ls.nonzero << " of "
    << r.data.feature_names.size() << " non-zero weights (objective " << fmt("%.4g", ls.objective)
    << ", " << ls.iterations << " iterations).</p>\n";
  h << "<h2>Table 2: correlation of distance "
       "matrices</h2>\n<table><tr><th>Pair</th><th>Pearson</th><th>Spearman</th></tr>\n"
    << table2_rows << "</table>\n";
  h << "<h2>Feature weights (Fig. 8)</h2>\n<img src=\"weights.svg\" alt=\"feature weights\">\n";
  h << "<h2>Distance matrices (Fig. 10)</h2>\n<div class=\"row\"><img "
       "src=\"heatmap_euclidean.svg\" alt=\"Euclidean\">"
       "<img src=\"heatmap_parametric.svg\" alt=\"parametric\"><img src=\"heatmap_perceptual.svg\" "
       "alt=\"perceptual\"></div>\n";
  if (!r.faces.empty()) {
    std::vector<int> all(static_cast<size_t>(e.size()));
    std::iota(all.begin(), all.end(), 0);
    h << "<p>The faces, in the matrices' order (rendered identically framed by the Studio's "
         "renderer):</p>\n"
      << face_strip(e, r.faces, all);
  }
  h << "<h2>Clustering (Fig. 14, Eq. 7)</h2>\n" << clustering_html;
  h << "<h2>Quality control</h2>\n<pre>" << xml_escape(quality_report_text(r.labels.report))
    << "</pre>\n";
  h << "<h2>Files</h2>\n<p>expressions.csv, "
    << (given ? "" : "triplets.csv, responses.csv, qualification.csv, ")
    << "labels.csv, quality.json, features.csv, metric.json, weights.csv, table1.csv, "
       "table1_heldout_expressions.csv, "
       "table2.csv, distances_*.csv, clustering.csv and the SVG figures are beside this "
       "page.</p>\n</body></html>\n";
  write_text(dir / "index.html", h.str());
}

}  // namespace blendmetric
