#include "filter_figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "ermcsi/report/markdown.h"
#include "ermcsi/report/svg_plot.h"

namespace ermcsi {
namespace {

constexpr const char* kFilterColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"};

std::string sig(double v) { return fmt_sig(v, 6); }

// Figures use the paper's symbols, as the Markdown does ("G_F/(s+ε₀)").
std::string name(const FilterVerdict& v) { return markdown_symbols(v.filter.name); }

std::string index_text(const IndexResult& r) {
  return r.boundary && r.value == 0.0 ? "0 (exactly)" : sig(r.value);
}

// "0.01", "1", "100" inside 1e-2 .. 1e3; "1e-4", "1e5" outside.
std::string decade_text(int k) {
  if (k >= -2 && k <= 3) return fmt::format("{:g}", std::pow(10.0, k));
  return fmt::format("1e{}", k);
}

// Grid indices sorted by ω (the grid appends pole/zero magnitudes and minimisers at its end).
std::vector<std::size_t> by_omega(const GridCheck& g) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < g.omega.size(); ++i)
    if (std::isfinite(g.re_g[i]) && std::isfinite(g.im_g[i]) && g.omega[i] > 0) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return g.omega[a] < g.omega[b]; });
  return idx;
}

// The grid point nearest to ω = 10^k in log ω, for each decade inside the grid.
std::vector<std::pair<int, std::size_t>> decade_points(const GridCheck& g,
                                                       const std::vector<std::size_t>& idx) {
  std::vector<std::pair<int, std::size_t>> out;
  if (idx.empty()) return out;
  const double lo = std::log10(g.omega[idx.front()]), hi = std::log10(g.omega[idx.back()]);
  for (int k = static_cast<int>(std::ceil(lo)); k <= static_cast<int>(std::floor(hi)); ++k) {
    std::size_t best = idx.front();
    for (std::size_t i : idx)
      if (std::fabs(std::log10(g.omega[i]) - k) < std::fabs(std::log10(g.omega[best]) - k)) best = i;
    out.push_back({k, best});
  }
  return out;
}

// Decade markers at (x, y), dropping any closer than `min_gap` (data units) to one already kept,
// so that the labels near the origin of a Nyquist plot do not pile up.
void add_markers(Plot& p, const std::vector<std::pair<int, std::pair<double, double>>>& points,
                 double min_gap) {
  std::vector<std::pair<double, double>> kept;
  for (const auto& [k, xy] : points) {
    bool clear = true;
    for (const auto& q : kept)
      if (std::hypot(xy.first - q.first, xy.second - q.second) < min_gap) clear = false;
    if (!clear) continue;
    kept.push_back(xy);
    p.markers.push_back({xy.first, xy.second, decade_text(k), "#333333"});
  }
}

Plot nyquist_linear(const FilterVerdict& v, const std::vector<std::size_t>& idx) {
  Plot p;
  const double rho = v.output_index.value;
  const bool disk = std::isfinite(rho) && rho != 0.0;
  p.title = disk ? fmt::format("Linear view with the OSP disk of ρ* = {}", sig(rho))
                 : fmt::format("Linear view (no OSP disk: ρ* = {})",
                               std::isinf(rho) && rho < 0 ? rho_star_text(rho) : index_text(v.output_index));
  p.x_label = "Re G(jω)";
  p.y_label = "Im G(jω)";
  PlotSeries pos{"G(jω), ω > 0", {}, {}, "#1f77b4", false, false, false};
  PlotSeries neg{"ω < 0 (mirror)", {}, {}, "#1f77b4", true, false, false};
  double x_lo = 0, x_hi = 0, y_hi = 0;
  for (std::size_t i : idx) {
    pos.x.push_back(v.grid.re_g[i]);
    pos.y.push_back(v.grid.im_g[i]);
    neg.x.push_back(v.grid.re_g[i]);
    neg.y.push_back(-v.grid.im_g[i]);
    x_lo = std::min(x_lo, v.grid.re_g[i]);
    x_hi = std::max(x_hi, v.grid.re_g[i]);
    y_hi = std::max(y_hi, std::fabs(v.grid.im_g[i]));
  }
  p.series = {pos, neg};
  if (disk)
    // Re G >= ρ|G|²  ⇔  |G − 1/(2ρ)| <= 1/(2ρ) for ρ > 0 (inside), >= for ρ < 0 (outside).
    p.circles.push_back({1.0 / (2 * rho), 0.0, 1.0 / (2 * std::fabs(rho)), "#d62728",
                         rho > 0 ? fmt::format("OSP disk, ρ* = {}", sig(rho))
                                 : fmt::format("excluded disk, ρ* = {} < 0", sig(rho))});
  // Equal scales show the disk as a disk; when one axis spans 50x the other (the PI law: Re G = β
  // while Im G = −α/ω grows without bound) that would flatten the curve into a line, so the axes
  // are scaled separately and the title says so.
  const double x_span = std::max(x_hi - x_lo, 1e-300), y_span = std::max(2 * y_hi, 1e-300);
  p.equal_aspect = std::max(x_span / y_span, y_span / x_span) <= 50.0;
  if (!p.equal_aspect) {
    p.title += " — axes scaled separately";
    // Room right of the curve for the marker labels (the PI law's curve is the line Re G = β).
    p.x_min = std::min(0.0, x_lo) - 0.05 * x_span;
    p.x_max = x_hi + 0.3 * x_span;
  }
  p.vlines = {0.0};
  p.hlines = {0.0};
  std::vector<std::pair<int, std::pair<double, double>>> pts;
  for (const auto& [k, i] : decade_points(v.grid, idx)) pts.push_back({k, {v.grid.re_g[i], v.grid.im_g[i]}});
  add_markers(p, pts, 0.04 * std::max(x_span, y_span / 2));
  return p;
}

// Log-magnitude Nyquist view: G = |G| e^{jφ} drawn at radius log10(|G|/g0) with the same φ, so
// every decade of |G| gets the same room. g0 sits at most eight decades below max |G|.
Plot nyquist_log(const FilterVerdict& v, const std::vector<std::size_t>& idx, double g_lo,
                 double g_hi) {
  const double g0 = std::pow(10.0, std::floor(std::log10(std::max(g_lo, g_hi * 1e-8))));
  Plot p;
  p.title = fmt::format("Log-magnitude view: radius log10(|G|/g0), g0 = {}; angle arg G",
                        fmt_sig(g0, 3));
  p.x_label = "log10(|G|/g0) cos(arg G)";
  p.y_label = "log10(|G|/g0) sin(arg G)";
  p.equal_aspect = true;
  PlotSeries pos{"G(jω), ω > 0", {}, {}, "#1f77b4", false, false, false};
  PlotSeries neg{"ω < 0 (mirror)", {}, {}, "#1f77b4", true, false, false};
  auto map = [&](std::size_t i) {
    const double mag = std::hypot(v.grid.re_g[i], v.grid.im_g[i]);
    const double r = mag > g0 ? std::log10(mag / g0) : 0.0;
    const double phi = std::atan2(v.grid.im_g[i], v.grid.re_g[i]);
    return std::make_pair(r * std::cos(phi), r * std::sin(phi));
  };
  for (std::size_t i : idx) {
    const auto [x, y] = map(i);
    pos.x.push_back(x);
    pos.y.push_back(y);
    neg.x.push_back(x);
    neg.y.push_back(-y);
  }
  p.series = {pos, neg};
  const int decades = static_cast<int>(std::floor(std::log10(g_hi / g0)));
  for (int r = 1; r <= decades; ++r) {
    p.circles.push_back({0.0, 0.0, static_cast<double>(r), "#bbbbbb", ""});
    p.markers.push_back({0.0, static_cast<double>(r),
                         "|G| = " + decade_text(static_cast<int>(std::lround(std::log10(g0))) + r),
                         "#777777"});
  }
  p.vlines = {0.0};
  p.hlines = {0.0};
  std::vector<std::pair<int, std::pair<double, double>>> pts;
  for (const auto& [k, i] : decade_points(v.grid, idx)) pts.push_back({k, map(i)});
  add_markers(p, pts, 0.04 * 2 * std::max(1, decades));
  return p;
}

}  // namespace

std::string filter_nyquist_svg(const FilterVerdict& v) {
  const std::vector<std::size_t> idx = by_omega(v.grid);
  double g_lo = INFINITY, g_hi = 0;
  for (std::size_t i : idx) {
    const double mag = std::hypot(v.grid.re_g[i], v.grid.im_g[i]);
    if (mag > 0) g_lo = std::min(g_lo, mag);
    g_hi = std::max(g_hi, mag);
  }
  Figure f;
  f.columns = 1;
  f.panels.push_back(nyquist_linear(v, idx));
  if (g_hi > 0 && std::isfinite(g_lo) && g_hi / g_lo > 1e2)
    f.panels.push_back(nyquist_log(v, idx, g_lo, g_hi));
  f.title = name(v) + ": Nyquist plot (dots: ω in rad/s at each decade)";
  return render_svg(f);
}

std::string filter_inverse_real_svg(const FilterVerdict& v) {
  Plot p;
  p.title = fmt::format("Re G(jω)/|G(jω)|² = Re[1/G(jω)] of {}", name(v));
  p.x_label = "ω (rad/s)";
  p.y_label = "Re[1/G(jω)]";
  p.log_x = true;
  PlotSeries s{"Re[1/G(jω)] (grid)", {}, {}, "#1f77b4", false, false, false};
  for (std::size_t i : by_omega(v.grid))
    if (std::isfinite(v.grid.re_inv_g[i])) {
      s.x.push_back(v.grid.omega[i]);
      s.y.push_back(v.grid.re_inv_g[i]);
    }
  p.series = {s};
  // When Re[1/G] → −∞ the fall would flatten everything else; show the positive part and the
  // zero crossing instead (the curve is clipped, the text gives the exact values).
  double top = 0.0, bottom = 0.0;
  for (double y : s.y) {
    top = std::max(top, y);
    bottom = std::min(bottom, y);
  }
  if (top > 0.0 && bottom < -10.0 * top) {
    p.y_min = -3.0 * top;
    p.y_max = 1.5 * top;
    // Points ~1e6 plot heights away render as stray strokes; park them just below the axis.
    for (double& y : p.series[0].y) y = std::max(y, -3.3 * top);
    p.series[0].label += ", clipped: falls to −∞";
  }
  if (std::isfinite(v.output_index.value) && v.output_index.value != 0.0) {
    PlotSeries r{fmt::format("exact ρ* = {}", sig(v.output_index.value)),
                 {v.grid.omega_min, v.grid.omega_max},
                 {v.output_index.value, v.output_index.value},
                 "#d62728", true, false, false};
    p.series.push_back(r);
  }
  p.hlines = {0.0};
  for (const auto& b : v.negative_real_bands) {
    if (b.low > 0) p.vlines.push_back(b.low);
    if (std::isfinite(b.high)) p.vlines.push_back(b.high);
  }
  return render_svg(p);
}

std::string filter_bode_svg(const std::vector<FilterVerdict>& verdicts, double band_high) {
  Plot mag, phase;
  mag.title = "|G(jω)|";
  mag.y_label = "|G(jω)|";
  phase.title = "arg G(jω); shaded: Re G(jω) < 0 (|arg G| > 90°)";
  phase.y_label = "arg G(jω) (deg)";
  mag.x_label = phase.x_label = "ω (rad/s)";
  mag.log_x = mag.log_y = phase.log_x = true;
  double w_hi = 0;
  for (const auto& v : verdicts) w_hi = std::max(w_hi, v.grid.omega_max);
  for (std::size_t f = 0; f < verdicts.size(); ++f) {
    const FilterVerdict& v = verdicts[f];
    const std::string color = kFilterColors[f % 4];
    PlotSeries m{name(v), {}, {}, color, false, false, false};
    PlotSeries a{name(v), {}, {}, color, false, false, false};
    double previous = 0;
    for (std::size_t i : by_omega(v.grid)) {
      const double w = v.grid.omega[i];
      double deg = std::atan2(v.grid.im_g[i], v.grid.re_g[i]) * 180.0 / M_PI;
      if (!a.y.empty())  // unwrap: continuous phase along increasing ω
        deg += 360.0 * std::round((previous - deg) / 360.0);
      previous = deg;
      m.x.push_back(w);
      m.y.push_back(std::hypot(v.grid.re_g[i], v.grid.im_g[i]));
      a.x.push_back(w);
      a.y.push_back(deg);
    }
    mag.series.push_back(m);
    phase.series.push_back(a);
    for (const auto& b : v.negative_real_bands) {
      const double hi = std::isfinite(b.high) ? b.high : w_hi;
      const std::string label =
          fmt::format("Re {} < 0 on ({}, {}) rad/s", name(v), fmt_sig(b.low, 4),
                      std::isfinite(b.high) ? fmt_sig(b.high, 4) : std::string("∞"));
      // Named in both legends, so that both panels keep the same width and share the ω axis.
      for (Plot* p : {&mag, &phase}) p->xbands.push_back({b.low, hi, color, label, 0.15});
    }
  }
  phase.hlines = {-90.0, 90.0};
  if (std::isfinite(band_high) && band_high > 0) {
    mag.vlines.push_back(band_high);
    phase.vlines.push_back(band_high);
    phase.x_label += fmt::format("   (grey dotted: band edge {} rad/s)", fmt_sig(band_high, 4));
  }
  Figure f;
  f.title = "Bode plot of the filter pair";
  f.columns = 1;
  f.panels = {mag, phase};
  return render_svg(f);
}

}  // namespace ermcsi
