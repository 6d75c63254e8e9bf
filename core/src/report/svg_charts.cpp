#include "blendmetric/report/svg_charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "blendmetric/report/colormap.h"

namespace blendmetric {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

const char* kFont = "font-family=\"Helvetica, Arial, sans-serif\"";
const char* kPalette[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                          "#66a61e", "#e6ab02", "#a6761d", "#666666"};

void open_svg(std::ostringstream& s, int w, int h, const std::string& title) {
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" viewBox=\"0 0 " << w << ' ' << h << "\" " << kFont
    << " font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << w / 2
    << "\" y=\"20\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">"
    << xml_escape(title) << "</text>\n";
}

}  // namespace

std::string xml_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string svg_bar_chart(const std::string& title, const std::vector<std::string>& labels,
                          const std::vector<double>& values, const std::vector<double>& errors,
                          const std::string& unit) {
  const int n = static_cast<int>(values.size());
  const int left = 170, bar_h = 22, top = 40, plot_w = 360;
  const int w = left + plot_w + 150, h = top + n * bar_h + 40;
  double vmax = 0;
  for (int i = 0; i < n; ++i) vmax = std::max(vmax, values[i] + (errors.empty() ? 0 : errors[i]));
  if (!(vmax > 0)) vmax = 1;
  std::ostringstream s;
  open_svg(s, w, h, title);
  for (int i = 0; i < n; ++i) {
    const int y = top + i * bar_h;
    const double len = plot_w * std::max(0.0, values[i]) / vmax;
    s << "<text x=\"" << left - 6 << "\" y=\"" << y + 15 << "\" text-anchor=\"end\">"
      << xml_escape(labels[i]) << "</text>\n<rect x=\"" << left << "\" y=\"" << y + 3
      << "\" width=\"" << num(len) << "\" height=\"" << bar_h - 6 << "\" fill=\"#3b528b\"/>\n";
    double end = len;
    if (!errors.empty()) {
      const double lo = plot_w * std::max(0.0, values[i] - errors[i]) / vmax;
      const double hi = plot_w * (values[i] + errors[i]) / vmax;
      s << "<line x1=\"" << num(left + lo) << "\" x2=\"" << num(left + hi) << "\" y1=\"" << y + 11
        << "\" y2=\"" << y + 11 << "\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
      end = hi;
    }
    char value[64];
    if (errors.empty()) {
      std::snprintf(value, sizeof value, "%.4g", values[i]);
    } else {
      std::snprintf(value, sizeof value, "%.2f ± %.2f", values[i], errors[i]);
    }
    s << "<text x=\"" << num(left + end + 5) << "\" y=\"" << y + 15 << "\">" << value
      << xml_escape(unit) << "</text>\n";
  }
  s << "<line x1=\"" << left << "\" x2=\"" << left << "\" y1=\"" << top << "\" y2=\""
    << top + n * bar_h << "\" stroke=\"#333\"/>\n</svg>\n";
  return s.str();
}

std::string svg_heatmap(const std::string& title, const Eigen::MatrixXd& m,
                        const std::vector<std::string>& labels) {
  const int n = static_cast<int>(m.rows());
  const int cell = std::max(8, std::min(24, 560 / std::max(1, n)));
  const int left = 60, top = 40;
  const int w = left + n * cell + 90, h = top + n * cell + 60;
  const double lo = n ? m.minCoeff() : 0, hi = n ? m.maxCoeff() : 1;
  const double span = hi > lo ? hi - lo : 1;
  std::ostringstream s;
  open_svg(s, w, h, title);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      s << "<rect x=\"" << left + j * cell << "\" y=\"" << top + i * cell << "\" width=\"" << cell
        << "\" height=\"" << cell << "\" fill=\"" << to_hex(viridis((m(i, j) - lo) / span))
        << "\"><title>" << xml_escape(labels[i] + " / " + labels[j]) << ": " << num(m(i, j))
        << "</title></rect>\n";
    }
    const int fs = std::min(11, cell);
    s << "<text x=\"" << left - 4 << "\" y=\"" << top + i * cell + cell * 0.7
      << "\" text-anchor=\"end\" font-size=\"" << fs << "\">" << xml_escape(labels[i])
      << "</text>\n";
    s << "<text transform=\"translate(" << left + i * cell + cell * 0.7 << ',' << top + n * cell + 4
      << ") rotate(90)\" font-size=\"" << fs << "\">" << xml_escape(labels[i]) << "</text>\n";
  }
  const int bx = left + n * cell + 20, bh = n * cell;
  for (int k = 0; k < 32; ++k) {
    s << "<rect x=\"" << bx << "\" y=\"" << num(top + bh - (k + 1) * bh / 32.0)
      << "\" width=\"14\" height=\"" << num(bh / 32.0 + 0.5) << "\" fill=\""
      << to_hex(viridis((k + 0.5) / 32)) << "\"/>\n";
  }
  s << "<text x=\"" << bx + 18 << "\" y=\"" << top + 10 << "\">" << num(hi) << "</text>\n<text x=\""
    << bx + 18 << "\" y=\"" << top + bh << "\">" << num(lo) << "</text>\n</svg>\n";
  return s.str();
}

std::string svg_scatter(const std::string& title, const Eigen::MatrixXd& xy,
                        const std::vector<int>& group, const std::vector<std::string>& group_names,
                        const std::vector<std::string>& labels, const std::vector<bool>& flagged) {
  const int w = 560, h = 470, pad = 30, top = 40;
  const double S = 400;  // square plot: one scale for both axes, as MDS distances demand
  const Eigen::Index n = xy.rows();
  const double x0 = n ? xy.col(0).minCoeff() : 0, x1 = n ? xy.col(0).maxCoeff() : 1;
  const double y0 = n ? xy.col(1).minCoeff() : 0, y1 = n ? xy.col(1).maxCoeff() : 1;
  const double span = 1.15 * std::max({x1 - x0, y1 - y0, 1e-12});
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  auto px = [&](double x) { return pad + S / 2 + (x - cx) / span * S; };
  auto py = [&](double y) { return top + S / 2 - (y - cy) / span * S; };
  std::ostringstream s;
  open_svg(s, w, h, title);
  s << "<rect x=\"" << pad << "\" y=\"" << top << "\" width=\"" << S << "\" height=\"" << S
    << "\" fill=\"none\" stroke=\"#ccc\"/>\n";
  for (Eigen::Index i = 0; i < n; ++i) {
    const int g = group.empty() ? -1 : group[static_cast<size_t>(i)];
    const char* color = g >= 0 ? kPalette[g % 8] : "#999";
    if (!flagged.empty() && flagged[static_cast<size_t>(i)]) {
      s << "<circle cx=\"" << num(px(xy(i, 0))) << "\" cy=\"" << num(py(xy(i, 1)))
        << "\" r=\"9\" fill=\"none\" stroke=\"red\" stroke-width=\"2\"/>\n";
    }
    s << "<circle cx=\"" << num(px(xy(i, 0))) << "\" cy=\"" << num(py(xy(i, 1)))
      << "\" r=\"5\" fill=\"" << color << "\"/>\n<text x=\"" << num(px(xy(i, 0)) + 7) << "\" y=\""
      << num(py(xy(i, 1)) - 5) << "\" font-size=\"10\">"
      << xml_escape(labels[static_cast<size_t>(i)]) << "</text>\n";
  }
  for (size_t g = 0; g < group_names.size(); ++g) {
    const int y = top + 10 + static_cast<int>(g) * 18;
    s << "<circle cx=\"" << w - 110 << "\" cy=\"" << y << "\" r=\"5\" fill=\"" << kPalette[g % 8]
      << "\"/>\n<text x=\"" << w - 100 << "\" y=\"" << y + 4 << "\">" << xml_escape(group_names[g])
      << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

std::string svg_line_chart(const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<LineSeries>& series) {
  const int left = 70, top = 40, plot_w = 480, plot_h = 300, w = left + plot_w + 240,
            h = top + plot_h + 50;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const LineSeries& l : series) {
    for (size_t i = 0; i < l.x.size(); ++i) {
      const double b = l.band.empty() ? 0 : l.band[i];
      x0 = std::min(x0, l.x[i]);
      x1 = std::max(x1, l.x[i]);
      y0 = std::min(y0, l.y[i] - b);
      y1 = std::max(y1, l.y[i] + b);
    }
  }
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  auto px = [&](double x) { return left + plot_w * (x - x0) / (x1 - x0); };
  auto py = [&](double y) { return top + plot_h * (1 - (y - y0) / (y1 - y0)); };
  std::ostringstream s;
  open_svg(s, w, h, title);
  for (int k = 0; k <= 5; ++k) {
    const double yv = y0 + (y1 - y0) * k / 5, xv = x0 + (x1 - x0) * k / 5;
    s << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << num(py(yv))
      << "\" y2=\"" << num(py(yv)) << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 6 << "\" y=\""
      << num(py(yv) + 4) << "\" text-anchor=\"end\">" << num(yv) << "</text>\n<text x=\""
      << num(px(xv)) << "\" y=\"" << top + plot_h + 16 << "\" text-anchor=\"middle\">" << num(xv)
      << "</text>\n";
  }
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
    << plot_h << "\" fill=\"none\" stroke=\"black\"/>\n<text x=\"" << left + plot_w / 2 << "\" y=\""
    << h - 8 << "\" text-anchor=\"middle\">" << xml_escape(x_label)
    << "</text>\n<text transform=\"translate(16 " << top + plot_h / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(y_label) << "</text>\n";
  for (size_t k = 0; k < series.size(); ++k) {
    const LineSeries& l = series[k];
    const char* colour = kPalette[k % 8];
    if (!l.band.empty() && !l.x.empty()) {
      s << "<polygon fill=\"" << colour << "\" fill-opacity=\"0.18\" stroke=\"none\" points=\"";
      for (size_t i = 0; i < l.x.size(); ++i)
        s << num(px(l.x[i])) << ',' << num(py(l.y[i] + l.band[i])) << ' ';
      for (size_t i = l.x.size(); i-- > 0;)
        s << num(px(l.x[i])) << ',' << num(py(l.y[i] - l.band[i])) << ' ';
      s << "\"/>\n";
    }
    s << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
    for (size_t i = 0; i < l.x.size(); ++i) s << num(px(l.x[i])) << ',' << num(py(l.y[i])) << ' ';
    s << "\"/>\n<line x1=\"" << left + plot_w + 15 << "\" x2=\"" << left + plot_w + 40 << "\" y1=\""
      << top + 10 + 20 * k << "\" y2=\"" << top + 10 + 20 * k << "\" stroke=\"" << colour
      << "\" stroke-width=\"2\"/>\n<text x=\"" << left + plot_w + 46 << "\" y=\""
      << top + 14 + 20 * k << "\">" << xml_escape(l.name) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace blendmetric
