// SVG line plots and grouped bar charts (apps/report/plot.hpp).
#include "report/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "hot/core/error.hpp"

namespace hot::plot {

namespace {

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
constexpr int kPaletteSize = int(sizeof kPalette / sizeof kPalette[0]);

std::string num(double v) {  // coordinates
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// Tick label: %.3g with compact exponents (1e-05 -> 1e-5, 1e+04 -> 1e4).
std::string label(double v) {
  if (std::abs(v) < 1e-300) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  if (std::abs(v) >= 1e-3 && std::abs(v) < 1e6) {  // plain digits (1000, 0.002), 3 significant
    std::snprintf(buf, sizeof buf, "%.6g", std::strtod(buf, nullptr));
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.2e", v);  // mantissa without trailing zeros: 1e-4, 2.5e-5
  std::string s = buf;
  const size_t dot = s.find('.'), ee = s.find('e');
  if (dot != std::string::npos && ee != std::string::npos) {
    size_t end = ee;
    while (end > dot + 1 && s[end - 1] == '0') --end;
    if (end == dot + 1) --end;
    s = s.substr(0, end) + s.substr(ee);
  }
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  bool neg = false;
  if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) {
    neg = ex[0] == '-';
    ex.erase(0, 1);
  }
  while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
  return mant + "e" + (neg ? "-" : "") + ex;
}

struct Tick {
  double value;  // data space
  bool major;
  std::string text;
};

// One axis: data range -> pixel range, in log10 space when logarithmic.
struct Axis {
  bool log = false;
  double lo = 0, hi = 1;  // transformed space
  double p0 = 0, p1 = 1;  // pixels of lo and hi
  std::vector<Tick> ticks;

  double transform(double v) const { return log ? std::log10(v) : v; }
  double pixel(double v) const { return p0 + (transform(v) - lo) / (hi - lo) * (p1 - p0); }
  bool plottable(double v) const { return std::isfinite(v) && (!log || v > 0); }

  // Fit to data in [dmin, dmax] (data space, both plottable).
  void fit(double dmin, double dmax, bool include_zero) {
    ticks.clear();
    if (log) {
      double a = std::log10(dmin), b = std::log10(dmax);
      if (b - a < 1e-9) {
        a -= 0.5;
        b += 0.5;
      }
      const double pad = 0.05 * (b - a);
      lo = a - pad;
      hi = b + pad;
      const int k0 = int(std::floor(lo)), k1 = int(std::ceil(hi));
      std::vector<double> decades;
      for (int k = k0; k <= k1; ++k)
        if (k >= lo - 1e-12 && k <= hi + 1e-12) decades.push_back(k);
      // Major (labelled) ticks: decades, then 1-2-5, then every integer multiple, until there are >= 3.
      const std::vector<std::vector<int>> levels = {{1}, {1, 2, 5}, {1, 2, 3, 4, 5, 6, 7, 8, 9}};
      std::vector<int> major = levels[2];
      for (const auto& level : levels) {
        int count = 0;
        for (int k = k0; k <= k1; ++k)
          for (int m : level) {
            const double t = k + std::log10(double(m));
            if (t >= lo - 1e-12 && t <= hi + 1e-12) ++count;
          }
        if (count >= 3) {
          major = level;
          break;
        }
      }
      for (int k = k0; k <= k1; ++k)
        for (int m = 1; m <= 9; ++m) {
          const double t = k + std::log10(double(m));
          if (t < lo - 1e-12 || t > hi + 1e-12) continue;
          const bool is_major = std::find(major.begin(), major.end(), m) != major.end();
          const double v = m * std::pow(10.0, k);
          ticks.push_back({v, is_major, is_major ? label(v) : ""});
        }
      return;
    }
    double a = dmin, b = dmax;
    if (include_zero) {
      a = std::min(a, 0.0);
      b = std::max(b, 0.0);
    }
    if (b - a < 1e-300) {
      a -= 1;
      b += 1;
    }
    const double raw = (b - a) / 6;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10 * p;
    for (double m : {1.0, 2.0, 5.0})
      if (m * p >= raw) {
        step = m * p;
        break;
      }
    lo = std::floor(a / step + 1e-9) * step;
    hi = std::ceil(b / step - 1e-9) * step;
    if (hi <= lo) hi = lo + step;
    for (double t = lo; t <= hi + 1e-9 * step; t += step) {
      const double v = std::abs(t) < 1e-12 * step ? 0.0 : t;
      ticks.push_back({v, true, label(v)});
    }
  }
};

std::string marker(int shape, double x, double y, const char* color) {
  std::ostringstream o;
  const double r = 3.5;
  switch (shape % 4) {
    case 0:
      o << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << r << "\" fill=\"" << color << "\"/>";
      break;
    case 1:
      o << "<rect x=\"" << num(x - r) << "\" y=\"" << num(y - r) << "\" width=\"" << 2 * r << "\" height=\"" << 2 * r
        << "\" fill=\"" << color << "\"/>";
      break;
    case 2:
      o << "<path d=\"M" << num(x) << "," << num(y - 1.2 * r) << " L" << num(x + 1.1 * r) << "," << num(y + 0.8 * r)
        << " L" << num(x - 1.1 * r) << "," << num(y + 0.8 * r) << " Z\" fill=\"" << color << "\"/>";
      break;
    default:
      o << "<path d=\"M" << num(x) << "," << num(y - 1.3 * r) << " L" << num(x + 1.3 * r) << "," << num(y) << " L"
        << num(x) << "," << num(y + 1.3 * r) << " L" << num(x - 1.3 * r) << "," << num(y) << " Z\" fill=\"" << color
        << "\"/>";
  }
  return o.str();
}

std::string header(double width, double height) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << num(width) << "\" height=\""
    << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height)
    << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << num(width) << "\" height=\"" << num(height) << "\" fill=\"white\"/>\n";
  return o.str();
}

// Frame, grid, ticks and labels of the plot area [x0,x1] x [y0,y1] (pixels; y0 top).
void axes(std::ostringstream& o, const Axis* ax, const Axis& ay, double x0, double x1, double y0, double y1,
          const std::string& title, const std::string& xl, const std::string& yl, double width) {
  o << "<g stroke=\"#e4e4e4\" stroke-width=\"1\">\n";
  if (ax)
    for (const Tick& t : ax->ticks)
      o << "<line x1=\"" << num(ax->pixel(t.value)) << "\" y1=\"" << num(y0) << "\" x2=\"" << num(ax->pixel(t.value))
        << "\" y2=\"" << num(y1) << "\"" << (t.major ? "" : " stroke-dasharray=\"2,3\"") << "/>\n";
  for (const Tick& t : ay.ticks)
    o << "<line x1=\"" << num(x0) << "\" y1=\"" << num(ay.pixel(t.value)) << "\" x2=\"" << num(x1) << "\" y2=\""
      << num(ay.pixel(t.value)) << "\"" << (t.major ? "" : " stroke-dasharray=\"2,3\"") << "/>\n";
  o << "</g>\n<rect x=\"" << num(x0) << "\" y=\"" << num(y0) << "\" width=\"" << num(x1 - x0) << "\" height=\""
    << num(y1 - y0) << "\" fill=\"none\" stroke=\"black\" stroke-width=\"1\"/>\n";
  o << "<g stroke=\"black\" stroke-width=\"1\">\n";
  if (ax)
    for (const Tick& t : ax->ticks) {
      const double len = t.major ? 6 : 3;
      o << "<line x1=\"" << num(ax->pixel(t.value)) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(ax->pixel(t.value))
        << "\" y2=\"" << num(y1 - len) << "\"/>\n";
    }
  for (const Tick& t : ay.ticks) {
    const double len = t.major ? 6 : 3;
    o << "<line x1=\"" << num(x0) << "\" y1=\"" << num(ay.pixel(t.value)) << "\" x2=\"" << num(x0 + len) << "\" y2=\""
      << num(ay.pixel(t.value)) << "\"/>\n";
  }
  o << "</g>\n";
  if (ax)
    for (const Tick& t : ax->ticks)
      if (t.major)
        o << "<text x=\"" << num(ax->pixel(t.value)) << "\" y=\"" << num(y1 + 16) << "\" text-anchor=\"middle\">"
          << xml_escape(t.text) << "</text>\n";
  for (const Tick& t : ay.ticks)
    if (t.major)
      o << "<text x=\"" << num(x0 - 6) << "\" y=\"" << num(ay.pixel(t.value) + 4) << "\" text-anchor=\"end\">"
        << xml_escape(t.text) << "</text>\n";
  if (!title.empty())
    o << "<text x=\"" << num(width / 2) << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">"
      << xml_escape(title) << "</text>\n";
  if (!xl.empty())
    o << "<text x=\"" << num((x0 + x1) / 2) << "\" y=\"" << num(y1 + 36) << "\" text-anchor=\"middle\">"
      << xml_escape(xl) << "</text>\n";
  if (!yl.empty())
    o << "<text x=\"16\" y=\"" << num((y0 + y1) / 2) << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 "
      << num((y0 + y1) / 2) << ")\">" << xml_escape(yl) << "</text>\n";
}

// Legend box in the corner of the plot area [x0,x1] x [y0,y1] that covers the fewest of the given points
// (pixels, flat x y; none: top right).
void legend(std::ostringstream& o, const std::vector<Series>& series, double x0, double x1, double y0, double y1,
            bool bars, bool markers, const std::vector<double>& points = {}) {
  size_t longest = 0;
  int rows = 0;
  for (const Series& s : series)
    if (!s.label.empty()) {
      longest = std::max(longest, s.label.size());
      ++rows;
    }
  if (rows == 0) return;
  const double w = 40 + 7.0 * double(longest), h = 8 + 18.0 * rows;
  double lx = x1 - w - 8, ly = y0 + 8;
  if (!points.empty()) {
    int best = -1;
    const double cx[4] = {x1 - w - 8, x0 + 8, x1 - w - 8, x0 + 8}, cy[4] = {y0 + 8, y0 + 8, y1 - h - 8, y1 - h - 8};
    for (int c = 0; c < 4; ++c) {
      int inside = 0;
      for (size_t i = 0; i + 1 < points.size(); i += 2)
        if (points[i] >= cx[c] - 6 && points[i] <= cx[c] + w + 6 && points[i + 1] >= cy[c] - 6 &&
            points[i + 1] <= cy[c] + h + 6)
          ++inside;
      if (best < 0 || inside < best) {
        best = inside;
        lx = cx[c];
        ly = cy[c];
      }
    }
  }
  o << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly) << "\" width=\"" << num(w) << "\" height=\"" << num(h)
    << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
  int row = 0;
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    if (s.label.empty()) continue;
    const char* color = kPalette[i % kPaletteSize];
    const double y = ly + 4 + 18.0 * row + 9;
    if (bars) {
      o << "<rect x=\"" << num(lx + 8) << "\" y=\"" << num(y - 6) << "\" width=\"18\" height=\"12\" fill=\"" << color
        << "\"/>\n";
    } else {
      o << "<line x1=\"" << num(lx + 6) << "\" y1=\"" << num(y) << "\" x2=\"" << num(lx + 28) << "\" y2=\"" << num(y)
        << "\" stroke=\"" << color << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"6,4\"" : "")
        << "/>\n";
      if (markers && !s.dashed) o << marker(int(i), lx + 17, y, color) << "\n";
    }
    o << "<text x=\"" << num(lx + 34) << "\" y=\"" << num(y + 4) << "\">" << xml_escape(s.label) << "</text>\n";
    ++row;
  }
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string line_plot_svg(const std::vector<Series>& series, const LinePlotOptions& options) {
  Axis ax, ay;
  ax.log = options.log_x;
  ay.log = options.log_y;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Series& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (ax.plottable(s.x[i]) && ay.plottable(s.y[i])) {
        xmin = std::min(xmin, s.x[i]);
        xmax = std::max(xmax, s.x[i]);
        ymin = std::min(ymin, s.y[i]);
        ymax = std::max(ymax, s.y[i]);
      }
  if (!(xmin <= xmax)) throw Error("line plot '" + options.title + "': no plottable point");
  const double W = options.width, H = options.height;
  const double x0 = 78, x1 = W - 20, y0 = 36, y1 = H - 52;
  ax.fit(xmin, xmax, false);
  ay.fit(ymin, ymax, false);
  ax.p0 = x0;
  ax.p1 = x1;
  ay.p0 = y1;
  ay.p1 = y0;
  std::ostringstream o;
  o << header(W, H);
  axes(o, &ax, ay, x0, x1, y0, y1, options.title, options.x_label, options.y_label, W);
  o << "<defs><clipPath id=\"plot-area\"><rect x=\"" << num(x0) << "\" y=\"" << num(y0) << "\" width=\"" << num(x1 - x0)
    << "\" height=\"" << num(y1 - y0) << "\"/></clipPath></defs>\n";
  o << "<g clip-path=\"url(#plot-area)\">\n";
  for (size_t si = 0; si < series.size(); ++si) {
    const Series& s = series[si];
    const char* color = kPalette[si % kPaletteSize];
    std::string path;
    bool pen = false;
    const size_t count = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < count; ++i) {
      if (!ax.plottable(s.x[i]) || !ay.plottable(s.y[i])) {
        pen = false;
        continue;
      }
      path += (pen ? " L" : (path.empty() ? "M" : " M")) + num(ax.pixel(s.x[i])) + "," + num(ay.pixel(s.y[i]));
      pen = true;
    }
    if (!path.empty())
      o << "<path d=\"" << path << "\" fill=\"none\" stroke=\"" << color << "\" stroke-width=\"2\""
        << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
    if (options.markers && !s.dashed)
      for (size_t i = 0; i < count; ++i)
        if (ax.plottable(s.x[i]) && ay.plottable(s.y[i]))
          o << marker(int(si), ax.pixel(s.x[i]), ay.pixel(s.y[i]), color) << "\n";
  }
  o << "</g>\n";
  std::vector<double> pts;  // markers and points along the lines (the legend avoids them)
  for (const Series& s : series) {
    double px = NAN, py = NAN;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!ax.plottable(s.x[i]) || !ay.plottable(s.y[i])) {
        px = py = NAN;
        continue;
      }
      const double qx = ax.pixel(s.x[i]), qy = ay.pixel(s.y[i]);
      const int steps = std::isfinite(px) ? 20 : 0;
      for (int k = 0; k <= steps; ++k) {
        const double t = steps ? double(k) / steps : 1.0;
        pts.push_back(std::isfinite(px) ? px + t * (qx - px) : qx);
        pts.push_back(std::isfinite(py) ? py + t * (qy - py) : qy);
      }
      px = qx;
      py = qy;
    }
  }
  legend(o, series, x0, x1, y0, y1, false, options.markers, pts);
  o << "</svg>\n";
  return o.str();
}

std::string bar_chart_svg(const std::vector<std::string>& categories, const std::vector<Series>& series,
                          const BarChartOptions& options) {
  Axis ay;
  ay.log = options.log_y;
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  for (const Series& s : series)
    for (size_t c = 0; c < std::min(s.y.size(), categories.size()); ++c)
      if (ay.plottable(s.y[c])) {
        ymin = std::min(ymin, s.y[c]);
        ymax = std::max(ymax, s.y[c]);
      }
  if (categories.empty() || !(ymin <= ymax)) throw Error("bar chart '" + options.title + "': no plottable value");
  const double W = options.width, H = options.height;
  const double x0 = 78, x1 = W - 20, y0 = 36, y1 = H - 52;
  ay.fit(ymin, ymax, true);
  ay.p0 = y1;
  ay.p1 = y0;
  std::ostringstream o;
  o << header(W, H);
  axes(o, nullptr, ay, x0, x1, y0, y1, options.title, "", options.y_label, W);
  const double group = (x1 - x0) / double(categories.size());
  const double bar = 0.8 * group / double(std::max<size_t>(series.size(), 1));
  const double base = ay.log ? y1 : ay.pixel(0.0);
  for (size_t c = 0; c < categories.size(); ++c) {
    const double gx = x0 + group * double(c) + 0.1 * group;
    for (size_t si = 0; si < series.size(); ++si) {
      if (c >= series[si].y.size() || !ay.plottable(series[si].y[c])) continue;
      const double py = ay.pixel(series[si].y[c]);
      const double top = std::min(py, base), h = std::abs(base - py);
      o << "<rect x=\"" << num(gx + bar * double(si)) << "\" y=\"" << num(top) << "\" width=\"" << num(bar * 0.92)
        << "\" height=\"" << num(h) << "\" fill=\"" << kPalette[si % kPaletteSize] << "\"><title>"
        << xml_escape(series[si].label + " / " + categories[c] + ": " + label(series[si].y[c])) << "</title></rect>\n";
    }
    o << "<text x=\"" << num(x0 + group * (double(c) + 0.5)) << "\" y=\"" << num(y1 + 16)
      << "\" text-anchor=\"middle\">" << xml_escape(categories[c]) << "</text>\n";
  }
  legend(o, series, x0, x1, y0, y1, true, false);
  o << "</svg>\n";
  return o.str();
}

}  // namespace hot::plot
