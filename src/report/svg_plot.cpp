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

std::string tick_label(double v) {
  if (std::fabs(v) < 1e-12) return "0";
  return fmt::format("{:g}", v);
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

}  // namespace

std::string render_svg(const Plot& plot) {
  Range rx, ry;
  for (const auto& s : plot.series) {
    const size_t n = std::min(s.x.size(), s.y.size());
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (plot.log_x && s.x[i] <= 0) continue;
      if (plot.log_y && s.y[i] <= 0) continue;
      rx.add(plot.log_x ? std::log10(s.x[i]) : s.x[i]);
      ry.add(plot.log_y ? std::log10(s.y[i]) : s.y[i]);
    }
  }
  for (const auto& c : plot.circles) {
    if (plot.log_x || plot.log_y || !std::isfinite(c.r)) continue;
    rx.add(c.cx - c.r);
    rx.add(c.cx + c.r);
    ry.add(c.cy - c.r);
    ry.add(c.cy + c.r);
  }
  for (double h : plot.hlines)
    if (!plot.log_y) ry.add(h);
  for (double v : plot.vlines)
    if (!plot.log_x) rx.add(v);

  Axis ax, ay;
  ax.log = plot.log_x;
  ay.log = plot.log_y;
  finalize_range(rx, ax.log, plot.x_min, plot.x_max, &ax.lo, &ax.hi);
  finalize_range(ry, ay.log, plot.y_min, plot.y_max, &ay.lo, &ay.hi);
  const double w = plot.width, h = plot.height;
  ax.p0 = kLeft;
  ax.p1 = w - kRight;
  ay.p0 = h - kBottom;
  ay.p1 = kTop;
  if (plot.equal_aspect && !ax.log && !ay.log) {
    const double sx = (ax.hi - ax.lo) / (ax.p1 - ax.p0);
    const double sy = (ay.hi - ay.lo) / (ay.p0 - ay.p1);
    if (sx > sy) {
      const double mid = 0.5 * (ay.lo + ay.hi), half = 0.5 * sx * (ay.p0 - ay.p1);
      ay.lo = mid - half;
      ay.hi = mid + half;
    } else {
      const double mid = 0.5 * (ax.lo + ax.hi), half = 0.5 * sy * (ax.p1 - ax.p0);
      ax.lo = mid - half;
      ax.hi = mid + half;
    }
  }

  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<defs><clipPath id=\"plot-area\"><rect x=\"{2}\" y=\"{3}\" width=\"{4}\" height=\"{5}\"/>"
      "</clipPath></defs>\n",
      num(w), num(h), num(kLeft), num(kTop), num(ax.p1 - ax.p0), num(ay.p0 - ay.p1));

  // Grid and tick labels.
  auto ticks_for = [](const Axis& a) {
    if (!a.log) return linear_ticks(a.lo, a.hi);
    std::vector<double> t;
    const double first = std::ceil(a.lo - 1e-9), last = std::floor(a.hi + 1e-9);
    const double every = std::max(1.0, std::ceil((last - first + 1) / 10.0));
    for (double d = first; d <= last; d += every) t.push_back(d);
    return t;
  };
  for (double t : ticks_for(ax)) {
    const double px = ax.p0 + (t - ax.lo) / (ax.hi - ax.lo) * (ax.p1 - ax.p0);
    const std::string label = ax.log ? fmt::format("1e{}", static_cast<int>(t)) : tick_label(t);
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#e0e0e0\"/>"
        "<text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n",
        num(px), num(ay.p1), num(ay.p0), num(ay.p0 + 16), escape(label));
  }
  for (double t : ticks_for(ay)) {
    const double py = ay.p0 + (t - ay.lo) / (ay.hi - ay.lo) * (ay.p1 - ay.p0);
    const std::string label = ay.log ? fmt::format("1e{}", static_cast<int>(t)) : tick_label(t);
    svg += fmt::format(
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#e0e0e0\"/>"
        "<text x=\"{3}\" y=\"{4}\" text-anchor=\"end\">{5}</text>\n",
        num(ax.p0), num(py), num(ax.p1), num(ax.p0 - 6), num(py + 4), escape(label));
  }
  svg += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>\n",
      num(ax.p0), num(ay.p1), num(ax.p1 - ax.p0), num(ay.p0 - ay.p1));

  svg += "<g clip-path=\"url(#plot-area)\">\n";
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
  std::vector<std::string> colors;
  size_t auto_index = 0;
  for (const auto& s : plot.series) {
    const std::string color =
        s.color.empty() ? kPalette[auto_index++ % (sizeof(kPalette) / sizeof(kPalette[0]))]
                        : s.color;
    colors.push_back(color);
    std::vector<double> xs, ys;
    if (s.step) {
      staircase(s, &xs, &ys);
    } else {
      xs = s.x;
      ys = s.y;
    }
    std::vector<std::vector<std::pair<double, double>>> runs;
    for (const auto& raw : to_pixels(xs, ys, ax, ay))
      for (auto& clipped : clip_run(raw, ax.p0 - 2, ax.p1 + 2, ay.p1 - 2, ay.p0 + 2))
        runs.push_back(std::move(clipped));
    for (const auto& run : runs) {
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
      svg += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.4\"{}/>\n", d,
                         color, s.dashed ? " stroke-dasharray=\"6,4\"" : "");
    }
  }
  svg += "</g>\n";

  // Legend, top right inside the plot area.
  struct Entry {
    std::string label, color;
    bool dashed;
  };
  std::vector<Entry> entries;
  for (size_t i = 0; i < plot.series.size(); ++i)
    if (!plot.series[i].label.empty())
      entries.push_back({plot.series[i].label, colors[i], plot.series[i].dashed});
  for (const auto& c : plot.circles)
    if (!c.label.empty()) entries.push_back({c.label, c.color, true});
  if (!entries.empty()) {
    size_t longest = 0;
    for (const auto& e : entries) longest = std::max(longest, e.label.size());
    const double bw = 34 + 6.8 * static_cast<double>(longest);
    const double bh = 8 + 16 * static_cast<double>(entries.size());
    const double bx = ax.p1 - bw - 6, by = ay.p1 + 6;
    svg += fmt::format(
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" fill-opacity=\"0.85\" "
        "stroke=\"#bbb\"/>\n",
        num(bx), num(by), num(bw), num(bh));
    for (size_t i = 0; i < entries.size(); ++i) {
      const double y = by + 14 + 16 * static_cast<double>(i);
      svg += fmt::format(
          "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"{7}/>"
          "<text x=\"{4}\" y=\"{5}\">{6}</text>\n",
          num(bx + 6), num(y - 4), num(bx + 26), entries[i].color, num(bx + 30), num(y),
          escape(entries[i].label), entries[i].dashed ? " stroke-dasharray=\"5,3\"" : "");
    }
  }

  if (!plot.title.empty())
    svg += fmt::format("<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n",
                       num(0.5 * (ax.p0 + ax.p1)), escape(plot.title));
  if (!plot.x_label.empty())
    svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                       num(0.5 * (ax.p0 + ax.p1)), num(h - 10), escape(plot.x_label));
  if (!plot.y_label.empty())
    svg += fmt::format(
        "<text x=\"14\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 14 {0})\">{1}"
        "</text>\n",
        num(0.5 * (ay.p0 + ay.p1)), escape(plot.y_label));
  svg += "</svg>\n";
  return svg;
}

}  // namespace ermcsi
