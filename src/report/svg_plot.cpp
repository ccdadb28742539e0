#include "ermcsi/report/svg_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ermcsi {
namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr double kLeft = 72, kRight = 18, kTop = 30, kBottom = 48;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string num(double v) {
  if (std::fabs(v) < 5e-3) v = 0.0;  // avoid "-0.00"
  return fmt::format("{:.2f}", v);
}

// Axis mapping data → pixels, linear or log10.
struct Axis {
  double lo = 0, hi = 1;  // in transformed units (log10 for log axes)
  double p0 = 0, p1 = 1;  // pixel positions of lo and hi
  bool log = false;
  double transform(double v) const { return log ? std::log10(v) : v; }
  bool usable(double v) const { return std::isfinite(v) && (!log || v > 0); }
  double pixel(double v) const { return p0 + (transform(v) - lo) / (hi - lo) * (p1 - p0); }
};

void finalize_range(Range& r, bool log, std::optional<double> lo_opt, std::optional<double> hi_opt,
                    double* lo, double* hi) {
  if (!r.valid()) {
    r.lo = log ? 0.0 : 0.0;
    r.hi = log ? 1.0 : 1.0;
  }
  double a = r.lo, b = r.hi;
  if (b - a <= 1e-300 * std::max(1.0, std::fabs(a))) {
    const double pad = a == 0 ? 1.0 : std::fabs(a) * 0.1;
    a -= pad;
    b += pad;
  } else if (!log) {
    const double pad = 0.04 * (b - a);
    a -= pad;
    b += pad;
  }
  if (lo_opt && (!log || *lo_opt > 0)) a = log ? std::log10(*lo_opt) : *lo_opt;
  if (hi_opt && (!log || *hi_opt > 0)) b = log ? std::log10(*hi_opt) : *hi_opt;
  if (b <= a) b = a + 1.0;
  *lo = a;
  *hi = b;
}

std::vector<double> linear_ticks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (span / step <= 8.0) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::fabs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

// Expands a zero-order-hold series into a staircase.
void staircase(const PlotSeries& s, std::vector<double>* x, std::vector<double>* y) {
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (i > 0) {
      x->push_back(s.x[i]);
      y->push_back(s.y[i - 1]);
    }
    x->push_back(s.x[i]);
    y->push_back(s.y[i]);
  }
}

// Converts to pixels, splitting at unusable points, decimating to what is visible: for
// monotone x, min and max per pixel column (keeps the envelope of chattering signals);
// otherwise drops points closer than a third of a pixel to the last kept one.
std::vector<std::vector<std::pair<double, double>>> to_pixels(const std::vector<double>& x,
                                                              const std::vector<double>& y,
                                                              const Axis& ax, const Axis& ay) {
  std::vector<std::vector<std::pair<double, double>>> runs(1);
  const size_t n = std::min(x.size(), y.size());
  bool monotone = true;
  for (size_t i = 1; i < n; ++i)
    if (x[i] < x[i - 1]) monotone = false;
  // Per pixel column: the first, lowest, highest and last points, emitted in the order they
  // occurred so that the drawn path never doubles back over itself.
  struct Sample {
    size_t index;
    std::pair<double, double> p;
  };
  long column = std::numeric_limits<long>::min();
  Sample first{}, lo{}, hi{}, last{};
  size_t in_column = 0;
  auto flush_column = [&](std::vector<std::pair<double, double>>& run) {
    if (in_column == 0) return;
    Sample order[4] = {first, lo, hi, last};
    std::sort(std::begin(order), std::end(order),
              [](const Sample& a, const Sample& b) { return a.index < b.index; });
    size_t previous = static_cast<size_t>(-1);
    for (const Sample& q : order) {
      if (q.index == previous) continue;
      run.push_back(q.p);
      previous = q.index;
    }
    in_column = 0;
  };
  for (size_t i = 0; i < n; ++i) {
    if (!ax.usable(x[i]) || !ay.usable(y[i])) {
      flush_column(runs.back());
      if (!runs.back().empty()) runs.emplace_back();
      continue;
    }
    const Sample q{i, {ax.pixel(x[i]), ay.pixel(y[i])}};
    auto& run = runs.back();
    if (monotone) {
      const long c = static_cast<long>(std::floor(q.p.first));
      if (c != column) {
        flush_column(run);
        column = c;
        first = lo = hi = last = q;
        in_column = 1;
      } else {
        if (q.p.second < lo.p.second) lo = q;
        if (q.p.second > hi.p.second) hi = q;
        last = q;
        ++in_column;
      }
    } else if (run.empty() ||
               std::hypot(q.p.first - run.back().first, q.p.second - run.back().second) > 0.33 ||
               i + 1 == n) {
      run.push_back(q.p);
    }
  }
  flush_column(runs.back());
  return runs;
}

// Clips a polyline to a rectangle (Liang–Barsky per segment), splitting it where it leaves.
// Renderers draw points far outside the viewport badly (stray strokes), and the file shrinks.
std::vector<std::vector<std::pair<double, double>>> clip_run(
    const std::vector<std::pair<double, double>>& run, double xmin, double xmax, double ymin,
    double ymax) {
  std::vector<std::vector<std::pair<double, double>>> out(1);
  auto inside = [&](const std::pair<double, double>& p) {
    return p.first >= xmin && p.first <= xmax && p.second >= ymin && p.second <= ymax;
  };
  if (run.size() == 1) {
    if (inside(run[0])) out.back().push_back(run[0]);
    return out;
  }
  for (size_t i = 1; i < run.size(); ++i) {
    const auto a = run[i - 1], b = run[i];
    const double dx = b.first - a.first, dy = b.second - a.second;
    double t0 = 0.0, t1 = 1.0;
    bool visible = true;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {a.first - xmin, xmax - a.first, a.second - ymin, ymax - a.second};
    for (int k = 0; k < 4 && visible; ++k) {
      if (p[k] == 0.0) {
        if (q[k] < 0.0) visible = false;
      } else {
        const double t = q[k] / p[k];
        if (p[k] < 0.0)
          t0 = std::max(t0, t);
        else
          t1 = std::min(t1, t);
        if (t0 > t1) visible = false;
      }
    }
    if (!visible) {
      if (!out.back().empty()) out.emplace_back();
      continue;
    }
    const std::pair<double, double> c{a.first + t0 * dx, a.second + t0 * dy};
    const std::pair<double, double> d{a.first + t1 * dx, a.second + t1 * dy};
    if (out.back().empty() || out.back().back() != c) {
      if (!out.back().empty()) out.emplace_back();
      out.back().push_back(c);
    }
    out.back().push_back(d);
    if (t1 < 1.0) out.emplace_back();
  }
  return out;
}

const char* const kSuperscripts[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

// "10⁻¹²" for exponent -12.
std::string power_of_ten(int e) {
  std::string s = "10";
  if (e < 0) s += "⁻";
  const std::string digits = std::to_string(e < 0 ? -e : e);
  for (char c : digits) s += kSuperscripts[c - '0'];
  return s;
}

// A linear tick value: {:g}, with "e+09" written as "×10⁹" (readable on a report axis).
std::string linear_label(double v) {
  if (std::fabs(v) < 1e-12) return "0";
  std::string g = fmt::format("{:g}", v);
  const size_t e = g.find('e');
  if (e == std::string::npos) return g;
  const int exponent = std::stoi(g.substr(e + 1));
  const std::string mantissa = g.substr(0, e);
  return (mantissa == "1" ? "" : mantissa == "-1" ? "-" : mantissa + "×") + power_of_ten(exponent);
}

// A log-axis tick at m × 10^e (m in 1..9): plain digits when the whole axis lies within
// 1e-3 .. 1e4 (`plain`), else m×10ᵉ, so one axis never mixes the two styles.
std::string log_label(int m, int e, bool plain) {
  if (plain) return fmt::format("{:g}", m * std::pow(10.0, e));
  return (m == 1 ? "" : fmt::format("{}×", m)) + power_of_ten(e);
}

struct Tick {
  double at;          // transformed units (log10 for log axes)
  std::string label;  // empty = grid line only (minor)
};

std::vector<Tick> axis_ticks(double lo, double hi, bool log) {
  std::vector<Tick> ticks;
  if (!log) {
    for (double t : linear_ticks(lo, hi)) ticks.push_back({t, linear_label(t)});
    return ticks;
  }
  const double span = hi - lo;
  const int first = static_cast<int>(std::floor(lo + 1e-9)), last = static_cast<int>(std::ceil(hi));
  const int every = std::max(1, static_cast<int>(std::ceil(span / 10.0)));
  const bool plain = first >= -3 && last <= 4;
  for (int e = first; e <= last; ++e) {
    for (int m = 1; m <= 9; ++m) {
      const double at = e + std::log10(static_cast<double>(m));
      if (at < lo - 1e-9 || at > hi + 1e-9) continue;
      if (m == 1) {
        if ((e - first) % every == 0) ticks.push_back({at, log_label(1, e, plain)});
      } else if (span <= 6.0) {
        const bool labelled = span <= 2.0 && (m == 2 || m == 5);
        ticks.push_back({at, labelled ? log_label(m, e, plain) : std::string()});
      }
    }
  }
  // Less than a decade and no decade inside: label the ends so the scale can be read.
  size_t labelled = 0;
  for (const Tick& t : ticks) labelled += t.label.empty() ? 0 : 1;
  if (labelled < 2) {
    ticks.push_back({lo, fmt::format("{:.3g}", std::pow(10.0, lo))});
    ticks.push_back({hi, fmt::format("{:.3g}", std::pow(10.0, hi))});
  }
  return ticks;
}

std::string dash_attribute(bool dashed, bool dotted) {
  if (dotted) return " stroke-dasharray=\"1.5,2.5\" stroke-linecap=\"round\"";
  if (dashed) return " stroke-dasharray=\"6,4\"";
  return "";
}

struct LegendEntry {
  std::string label, color;
  bool dashed = false, dotted = false, band = false, dot = false;
};

std::vector<LegendEntry> legend_entries(const Plot& plot, const std::vector<std::string>& colors) {
  std::vector<LegendEntry> entries;
  for (size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    if (!s.label.empty())
      entries.push_back({s.label, colors[i], s.dashed, s.dotted, false, s.markers});
  }
  for (const auto& c : plot.circles)
    if (!c.label.empty()) entries.push_back({c.label, c.color, true, false, false, false});
  for (const auto& b : plot.xbands)
    if (!b.label.empty()) entries.push_back({b.label, b.color, false, false, true, false});
  return entries;
}

// Approximate rendered width of `text` at 12 px (UTF-8 continuation bytes do not count).
double text_width(const std::string& text) {
  double n = 0;
  for (unsigned char c : text)
    if ((c & 0xC0) != 0x80) n += 1;
  return 6.8 * n;
}

std::string series_colour(const PlotSeries& s, size_t* auto_index) {
  if (!s.color.empty()) return s.color;
  return kPalette[(*auto_index)++ % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

struct Panel {
  std::string body;  // SVG elements, in panel pixel coordinates
  double width = 0, height = 0;
};

// y range from the points whose x is inside the x limits (all points when none are set).
void data_ranges(const Plot& plot, Range* rx, Range* ry) {
  const auto in_x = [&](double x) {
    return (!plot.x_min || x >= *plot.x_min) && (!plot.x_max || x <= *plot.x_max);
  };
  for (const auto& s : plot.series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (plot.log_x && s.x[i] <= 0) continue;
      if (plot.log_y && s.y[i] <= 0) continue;
      rx->add(plot.log_x ? std::log10(s.x[i]) : s.x[i]);
      if (in_x(s.x[i])) ry->add(plot.log_y ? std::log10(s.y[i]) : s.y[i]);
    }
  }
  for (const auto& c : plot.circles) {
    if (plot.log_x || plot.log_y || !std::isfinite(c.r)) continue;
    rx->add(c.cx - c.r);
    rx->add(c.cx + c.r);
    ry->add(c.cy - c.r);
    ry->add(c.cy + c.r);
  }
  for (const auto& m : plot.markers) {
    if ((plot.log_x && !(m.x > 0)) || (plot.log_y && !(m.y > 0))) continue;
    rx->add(plot.log_x ? std::log10(m.x) : m.x);
    ry->add(plot.log_y ? std::log10(m.y) : m.y);
  }
  for (double h : plot.hlines)
    if (!plot.log_y) ry->add(h);
  for (double v : plot.vlines)
    if (!plot.log_x) rx->add(v);
}

void equalize_aspect(Axis* ax, Axis* ay) {
  const double sx = (ax->hi - ax->lo) / (ax->p1 - ax->p0);
  const double sy = (ay->hi - ay->lo) / (ay->p0 - ay->p1);
  if (sx > sy) {
    const double mid = 0.5 * (ay->lo + ay->hi), half = 0.5 * sx * (ay->p0 - ay->p1);
    ay->lo = mid - half;
    ay->hi = mid + half;
  } else {
    const double mid = 0.5 * (ax->lo + ax->hi), half = 0.5 * sy * (ax->p1 - ax->p0);
    ax->lo = mid - half;
    ax->hi = mid + half;
  }
}

std::string grid_and_frame(const Axis& ax, const Axis& ay) {
  std::string svg;
  for (const Tick& t : axis_ticks(ax.lo, ax.hi, ax.log)) {
    const double px = ax.p0 + (t.at - ax.lo) / (ax.hi - ax.lo) * (ax.p1 - ax.p0);
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"{3}\"/>", num(px),
                       num(ay.p1), num(ay.p0), t.label.empty() ? "#f0f0f0" : "#e0e0e0");
    if (!t.label.empty())
      svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", num(px),
                         num(ay.p0 + 16), escape(t.label));
    svg += "\n";
  }
  for (const Tick& t : axis_ticks(ay.lo, ay.hi, ay.log)) {
    const double py = ay.p0 + (t.at - ay.lo) / (ay.hi - ay.lo) * (ay.p1 - ay.p0);
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\"/>",
                       num(ax.p0), num(py), num(ax.p1), t.label.empty() ? "#f0f0f0" : "#e0e0e0");
    if (!t.label.empty())
      svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>", num(ax.p0 - 6),
                         num(py + 4), escape(t.label));
    svg += "\n";
  }
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>\n",
      num(ax.p0), num(ay.p1), num(ax.p1 - ax.p0), num(ay.p0 - ay.p1));
  return svg;
}

std::string reference_lines(const Plot& plot, const Axis& ax, const Axis& ay) {
  std::string svg;
  for (const auto& b : plot.xbands) {
    if (!ax.usable(b.lo) || !ax.usable(b.hi) || !(b.hi > b.lo)) continue;
    const double x0 = std::clamp(ax.pixel(b.lo), ax.p0, ax.p1);
    const double x1 = std::clamp(ax.pixel(b.hi), ax.p0, ax.p1);
    svg += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"{}\"/>\n",
        num(x0), num(ay.p1), num(x1 - x0), num(ay.p0 - ay.p1), b.color, num(b.opacity));
  }
  for (double v : plot.hlines) {
    if (!ay.usable(v)) continue;
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#888\" "
                       "stroke-dasharray=\"2,3\"/>\n",
                       num(ax.p0), num(ay.pixel(v)), num(ax.p1));
  }
  for (double v : plot.vlines) {
    if (!ax.usable(v)) continue;
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#888\" "
                       "stroke-dasharray=\"2,3\"/>\n",
                       num(ax.pixel(v)), num(ay.p1), num(ay.p0));
  }
  for (const auto& c : plot.circles) {
    if (ax.log || ay.log || !std::isfinite(c.r) || !std::isfinite(c.cx) || !std::isfinite(c.cy))
      continue;
    const double rx_px = c.r / (ax.hi - ax.lo) * (ax.p1 - ax.p0);
    const double ry_px = c.r / (ay.hi - ay.lo) * (ay.p0 - ay.p1);
    svg += fmt::format(
        "<ellipse cx=\"{}\" cy=\"{}\" rx=\"{}\" ry=\"{}\" fill=\"{}\" fill-opacity=\"0.08\" "
        "stroke=\"{}\" stroke-dasharray=\"5,3\"/>\n",
        num(ax.pixel(c.cx)), num(ay.pixel(c.cy)), num(rx_px), num(ry_px), c.color, c.color);
  }
  return svg;
}

std::string draw_series(const PlotSeries& s, const std::string& color, const Axis& ax,
                        const Axis& ay) {
  std::vector<double> xs, ys;
  if (s.step) {
    staircase(s, &xs, &ys);
  } else {
    xs = s.x;
    ys = s.y;
  }
  std::string svg;
  for (const auto& raw : to_pixels(xs, ys, ax, ay))
    for (const auto& run : clip_run(raw, ax.p0 - 2, ax.p1 + 2, ay.p1 - 2, ay.p0 + 2)) {
      if (run.empty()) continue;
      if (s.markers) {
        for (const auto& p : run)
          svg += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"2\" fill=\"{}\"/>", num(p.first),
                             num(p.second), color);
        svg += "\n";
        continue;
      }
      std::string d;
      for (size_t i = 0; i < run.size(); ++i)
        d += fmt::format("{}{} {}", i == 0 ? "M" : " L", num(run[i].first), num(run[i].second));
      svg += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{}/>\n", d,
                         color, num(s.width), dash_attribute(s.dashed, s.dotted));
    }
  return svg;
}

std::string draw_markers(const Plot& plot, const Axis& ax, const Axis& ay) {
  std::string svg;
  for (const auto& m : plot.markers) {
    if (!ax.usable(m.x) || !ay.usable(m.y)) continue;
    const double px = ax.pixel(m.x), py = ay.pixel(m.y);
    if (px < ax.p0 || px > ax.p1 || py < ay.p1 || py > ay.p0) continue;
    svg += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{}\"/>", num(px), num(py),
                       m.color);
    if (!m.text.empty())
      svg += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"{}\">{}</text>",
                         num(px + 5), num(py - 5), m.color, escape(m.text));
    svg += "\n";
  }
  return svg;
}

// Legend box of the entries with its top-left corner at (bx, by).
std::string draw_legend(const std::vector<LegendEntry>& entries, double bx, double by, double bw) {
  const double bh = 8 + 16 * static_cast<double>(entries.size());
  std::string svg = fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" fill-opacity=\"0.85\" "
      "stroke=\"#bbb\"/>\n",
      num(bx), num(by), num(bw), num(bh));
  for (size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double y = by + 14 + 16 * static_cast<double>(i);
    if (e.band)
      svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"20\" height=\"10\" fill=\"{}\" "
                         "fill-opacity=\"0.3\"/>",
                         num(bx + 6), num(y - 9), e.color);
    else if (e.dot)
      svg += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{}\"/>", num(bx + 16),
                         num(y - 4), e.color);
    else
      svg += fmt::format(
          "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"{4}/>",
          num(bx + 6), num(y - 4), num(bx + 26), e.color, dash_attribute(e.dashed, e.dotted));
    svg += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", num(bx + 30), num(y),
                       escape(e.label));
  }
  return svg;
}

std::vector<std::string> series_colours(const Plot& plot) {
  std::vector<std::string> colors;
  size_t auto_index = 0;
  for (const auto& s : plot.series) colors.push_back(series_colour(s, &auto_index));
  return colors;
}

Panel render_panel(const Plot& plot, const std::string& clip_id) {
  Range rx, ry;
  data_ranges(plot, &rx, &ry);
  const std::vector<std::string> colors = series_colours(plot);
  const std::vector<LegendEntry> entries =
      plot.legend == LegendPlacement::kNone ? std::vector<LegendEntry>{}
                                            : legend_entries(plot, colors);
  double longest = 0;
  for (const auto& e : entries) longest = std::max(longest, text_width(e.label));
  const double legend_w = 34 + longest;
  const double legend_h = 8 + 16 * static_cast<double>(entries.size());
  const bool right = !entries.empty() && plot.legend == LegendPlacement::kRight;
  const bool below = !entries.empty() && plot.legend == LegendPlacement::kBelow;
  Axis ax, ay;
  ax.log = plot.log_x;
  ay.log = plot.log_y;
  finalize_range(rx, ax.log, plot.x_min, plot.x_max, &ax.lo, &ax.hi);
  finalize_range(ry, ay.log, plot.y_min, plot.y_max, &ay.lo, &ay.hi);
  const double w = plot.width, h = plot.height;
  ax.p0 = kLeft;
  ax.p1 = std::max(kLeft + 60, w - kRight - (right ? legend_w + 8 : 0.0));
  ay.p0 = std::max(kTop + 60, h - kBottom - (below ? legend_h + 4 : 0.0));
  ay.p1 = kTop;
  if (plot.equal_aspect && !ax.log && !ay.log) equalize_aspect(&ax, &ay);

  Panel out;
  out.width = w;
  out.height = h;
  std::string& svg = out.body;
  svg += fmt::format("<defs><clipPath id=\"{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" "
                     "height=\"{}\"/></clipPath></defs>\n",
                     clip_id, num(ax.p0), num(ay.p1), num(ax.p1 - ax.p0), num(ay.p0 - ay.p1));
  svg += grid_and_frame(ax, ay);
  svg += fmt::format("<g clip-path=\"url(#{})\">\n", clip_id);
  svg += reference_lines(plot, ax, ay);
  for (size_t i = 0; i < plot.series.size(); ++i)
    svg += draw_series(plot.series[i], colors[i], ax, ay);
  svg += draw_markers(plot, ax, ay);
  svg += "</g>\n";
  if (!entries.empty()) {
    if (right)
      svg += draw_legend(entries, ax.p1 + 8, ay.p1, legend_w);
    else if (below)
      svg += draw_legend(entries, ax.p0, h - legend_h - 4, legend_w);
    else
      svg += draw_legend(entries, ax.p1 - legend_w - 6, ay.p1 + 6, legend_w);
  }
  if (!plot.title.empty())
    svg += fmt::format("<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n",
                       num(0.5 * (ax.p0 + ax.p1)), escape(plot.title));
  if (!plot.x_label.empty())
    svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                       num(0.5 * (ax.p0 + ax.p1)), num(ay.p0 + 38), escape(plot.x_label));
  if (!plot.y_label.empty())
    svg += fmt::format(
        "<text x=\"14\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 14 {0})\">{1}"
        "</text>\n",
        num(0.5 * (ay.p0 + ay.p1)), escape(plot.y_label));
  return out;
}

std::string svg_header(double w, double h) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      num(w), num(h));
}

}  // namespace

std::string render_svg(const Plot& plot) {
  const Panel p = render_panel(plot, "plot-area");
  return svg_header(p.width, p.height) + p.body + "</svg>\n";
}

std::string render_svg(const Figure& figure) {
  const int columns = std::max(1, figure.columns);
  const double title_h = figure.title.empty() ? 0.0 : 26.0;
  std::vector<Panel> panels;
  for (size_t i = 0; i < figure.panels.size(); ++i)
    panels.push_back(render_panel(figure.panels[i], fmt::format("plot-area-{}", i)));
  double width = 0, y = title_h;
  std::string body;
  for (size_t row = 0; row * static_cast<size_t>(columns) < panels.size(); ++row) {
    double x = 0, row_h = 0;
    for (size_t k = row * static_cast<size_t>(columns);
         k < std::min(panels.size(), (row + 1) * static_cast<size_t>(columns)); ++k) {
      body += fmt::format("<g transform=\"translate({},{})\">\n", num(x), num(y)) + panels[k].body +
              "</g>\n";
      x += panels[k].width;
      row_h = std::max(row_h, panels[k].height);
    }
    width = std::max(width, x);
    y += row_h;
  }
  std::string svg = svg_header(width, y);
  if (!figure.title.empty())
    svg += fmt::format("<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"15\" "
                       "font-weight=\"bold\">{}</text>\n",
                       num(0.5 * width), escape(figure.title));
  return svg + body + "</svg>\n";
}

}  // namespace ermcsi
