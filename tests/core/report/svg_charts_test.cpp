#include "blendmetric/report/svg_charts.h"

#include <gtest/gtest.h>

#include "blendmetric/report/colormap.h"

namespace blendmetric {
namespace {

TEST(Colormap, ViridisEndpointsAndDivergingCentre) {
  EXPECT_EQ(to_hex(viridis(0)), "#440154");
  EXPECT_EQ(to_hex(viridis(1)), "#fde725");
  EXPECT_EQ(to_hex(viridis(0.5)), "#21918c");
  EXPECT_EQ(to_hex(viridis(-3)), "#440154");  // clamped
  EXPECT_EQ(to_hex(diverging(0.5)), "#f7f7f7");
}

TEST(SvgCharts, LabelsAreEscaped) {
  const std::string svg = svg_bar_chart("t", {"<script>alert(1)</script>"}, {1.0});
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;script&gt;"), std::string::npos);
  Eigen::MatrixXd m(2, 2);
  m << 0, 1, 1, 0;
  const std::string h = svg_heatmap("h", m, {"a&b", "c"});
  EXPECT_NE(h.find("a&amp;b"), std::string::npos);
  // Four cells, min mapped to the first viridis colour and max to the last.
  EXPECT_NE(h.find("fill=\"#440154\""), std::string::npos);
  EXPECT_NE(h.find("fill=\"#fde725\""), std::string::npos);
}

TEST(SvgCharts, LineChartMapsPointsOntoThePlotAndEscapesNames) {
  // One line from (0, 0) to (10, 1) with no band. The plot spans x 70..550 and y
  // 40..340; the y axis is padded by 5% of the data range each side, to [-0.05, 1.05],
  // so y = 0 maps to 40 + 300 (1 - 0.05 / 1.1) = 326.36 and y = 1 to 40 + 300 (0.05 / 1.1) = 53.64.
  const std::string svg = svg_line_chart("t", "x", "y", {{"a<b", {0, 10}, {0, 1}, {}}});
  EXPECT_NE(svg.find("points=\"70,326.4 550,53.64 \""), std::string::npos) << svg;
  EXPECT_NE(svg.find("a&lt;b"), std::string::npos);
  EXPECT_EQ(svg.find("<polygon"), std::string::npos) << "no band without half-widths";
  const std::string banded = svg_line_chart("t", "x", "y", {{"s", {0, 1}, {1, 1}, {0.5, 0.5}}});
  EXPECT_NE(banded.find("<polygon"), std::string::npos);
}

}  // namespace
}  // namespace blendmetric
