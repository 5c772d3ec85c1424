#pragma once
// Small SVG charts for experiment reports: line plots (linear or logarithmic axes, legend, ticks) and
// grouped bar charts. Self-contained SVG 1.1 documents, no scripts, no external resources.
#include <string>
#include <vector>

namespace hot::plot {

// One curve (line plot) or one colour of bars (bar chart: y[i] is the bar of category i; x is unused).
// Points with a non-finite coordinate, or a non-positive one on a logarithmic axis, are skipped (the line
// is broken there).
struct Series {
  std::string label;
  std::vector<double> x, y;
  bool dashed = false;  // line plots: a dashed line (e.g. a reference slope)
};

struct LinePlotOptions {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  double width = 720, height = 480;  // pixels
  bool markers = true;               // a dot at every point
};

// Line plot of the series, axes fitted to the data (decades on logarithmic axes, 1-2-5 steps on linear
// ones), a legend in the top-right corner. Throws hot::Error when there is no plottable point.
std::string line_plot_svg(const std::vector<Series>& series, const LinePlotOptions& options = {});

struct BarChartOptions {
  std::string title, y_label;
  bool log_y = false;
  double width = 720, height = 480;
};

// Grouped bar chart: one group per category, one bar per series in each group (series[s].y[c]; missing or
// non-finite values leave a gap). Linear axes start at 0 (or include the negative minimum).
std::string bar_chart_svg(const std::vector<std::string>& categories, const std::vector<Series>& series,
                          const BarChartOptions& options = {});

// Text safe inside SVG/XML character data and attribute values.
std::string xml_escape(const std::string& text);

}  // namespace hot::plot
