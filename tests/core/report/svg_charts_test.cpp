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

}  // namespace
}  // namespace blendmetric
