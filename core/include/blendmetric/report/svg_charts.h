// Self-contained SVG figures for reports: bar charts, heat maps and scatter plots.
// Text is XML-escaped, so labels from user files cannot inject markup.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace blendmetric {

// Horizontal bars, one per label, longest first as given; `errors` (optional, same
// length) draws +/- whiskers.
std::string svg_bar_chart(const std::string& title, const std::vector<std::string>& labels,
                          const std::vector<double>& values, const std::vector<double>& errors = {},
                          const std::string& unit = "");

// A square heat map of `m` (viridis from its min to max) with row/column labels and a
// colour bar.
std::string svg_heatmap(const std::string& title, const Eigen::MatrixXd& m,
                        const std::vector<std::string>& labels);

// 2D points coloured by group (0-based, -1 for none), each labelled; groups named in
// a legend; points whose `flagged` entry is true get a red ring (e.g. disagreeing with
// the experimental clusters).
std::string svg_scatter(const std::string& title, const Eigen::MatrixXd& xy,
                        const std::vector<int>& group, const std::vector<std::string>& group_names,
                        const std::vector<std::string>& labels,
                        const std::vector<bool>& flagged = {});

struct LineSeries {
  std::string name;
  std::vector<double> x, y;
  std::vector<double> band;  // optional +/- half-width drawn as a shaded band
};
// Lines over a shared x axis with a legend; axes span the data (y padded a little).
std::string svg_line_chart(const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<LineSeries>& series);

std::string xml_escape(const std::string& s);

}  // namespace blendmetric
