#include "simulation_figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "ermcsi/report/svg_plot.h"

namespace ermcsi {
namespace {

constexpr double kFullWidth = 640, kZoomWidth = 380, kPanelHeight = 340;

std::vector<double> column(const std::vector<Eigen::VectorXd>& rows, int k) {
  std::vector<double> c;
  c.reserve(rows.size());
  for (const auto& r : rows) c.push_back(r(k));
  return c;
}

int joints_of(const Trajectory& tr) {
  return tr.theta.empty() ? 0 : static_cast<int>(tr.theta[0].size());
}

// The full-run panel (legend on the right) and its zoom on [0, kZoomSeconds] (no legend); the
// full run alone when it is no longer than the zoom.
std::string full_and_zoom(Plot full, const std::string& title, double t_end,
                          double zoom_end = kZoomSeconds) {
  full.width = kFullWidth + 150;
  full.height = kPanelHeight;
  full.title = "whole run";
  if (!(t_end > zoom_end)) {
    full.title = title;
    return render_svg(full);
  }
  Plot zoom = full;
  zoom.width = kZoomWidth;
  zoom.title = fmt::format("zoom: 0–{} s", zoom_end);
  zoom.x_min = 0.0;
  zoom.x_max = zoom_end;
  zoom.legend = LegendPlacement::kNone;
  Figure f;
  f.title = title;
  f.columns = 2;
  f.panels = {zoom, full};
  return render_svg(f);
}

}  // namespace

std::string joint_colour(int joint) {
  static const char* const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b",
                                        "#e377c2"};
  return colours[static_cast<size_t>(joint) % 6];
}

std::string joints_figure(const SimulationResult& r, const std::string& title) {
  const Trajectory& tr = r.trajectory;
  Plot p;
  p.x_label = "t (s)";
  p.y_label = "angle (rad)";
  for (int j = 0; j < joints_of(tr); ++j) {
    const std::string c = joint_colour(j);
    PlotSeries ref{fmt::format("r{}, reference (dashed)", j + 1), tr.t, column(tr.r, j), c, true,
                   true};
    ref.width = 1.0;
    PlotSeries model{fmt::format("θ̄{}, model (dotted)", j + 1), tr.t, column(tr.theta_bar, j), c};
    model.dotted = true;
    model.width = 2.2;
    p.series.push_back(ref);
    p.series.push_back(model);
    p.series.push_back({fmt::format("θ{}, arm (solid)", j + 1), tr.t, column(tr.theta, j), c});
  }
  p.hlines = {0.0};
  return full_and_zoom(p, title + ": reference r, model θ̄ and arm θ (joint 1 blue, joint 2 red)",
                       tr.t.empty() ? 0.0 : tr.t.back());
}

std::string tracking_error_figure(const SimulationResult& r, const std::string& title) {
  const Trajectory& tr = r.trajectory;
  Plot p;
  p.x_label = "t (s)";
  p.y_label = "|θ̄ − θ| (rad)";
  p.log_y = true;
  double peak = 0.0;
  for (int j = 0; j < joints_of(tr); ++j) {
    PlotSeries s{fmt::format("joint {}", j + 1), tr.t, {}, joint_colour(j)};
    for (size_t k = 0; k < tr.t.size(); ++k) {
      s.y.push_back(std::abs(tr.theta_bar[k](j) - tr.theta[k](j)));
      peak = std::max(peak, s.y.back());
    }
    p.series.push_back(std::move(s));
  }
  // Six decades below the peak: errors at rounding level would stretch the axis to 1e-16.
  if (peak > 0.0) {
    p.y_min = peak * 1e-6;
    p.y_max = peak * 2.0;
  }
  return full_and_zoom(p, title + ": tracking error e = θ̄ − θ (log scale)",
                       tr.t.empty() ? 0.0 : tr.t.back());
}

std::string torques_figure(const SimulationResult& r, const std::vector<double>& limits,
                           const std::string& title) {
  const Trajectory& tr = r.trajectory;
  Plot p;
  p.x_label = "t (s)";
  p.y_label = "applied torque sat(u) (N m)";
  for (int j = 0; j < joints_of(tr); ++j)
    p.series.push_back({fmt::format("u{} (joint {})", j + 1, j + 1), tr.t, column(tr.u, j),
                        joint_colour(j)});
  for (double l : limits)
    if (std::isfinite(l)) {
      p.hlines.push_back(l);
      p.hlines.push_back(-l);
    }
  return full_and_zoom(p, title + ": applied torques (grey dotted lines: the limits ±u_L)",
                       tr.t.empty() ? 0.0 : tr.t.back());
}

namespace {

// What a gain figure's panels show: the gain's name and, per panel, the signal it multiplies
// and the unit of its entries; `stride` columns per joint (2: [e_j, ė_j], 1: r_j).
struct GainLabels {
  std::string name;
  std::vector<std::string> signal, unit;
  int stride = 2;
};

GainLabels gain_labels(const SimulationResult& r, int which) {
  if (r.controller == to_string(ControllerKind::kMrac)) {
    // Eq. (3): u = −(K − δK) x + (K_r + δK_r) r with x = [θ1, θ̇1, …]; gains() records δK − K.
    if (which == 0) return {"δK − K", {"θ", "θ̇"}, {"N m/rad", "N m s/rad"}, 2};
    return {which == 1 ? "K_r + δK_r" : "integrator part of δK_r", {"r"}, {"N m/rad"}, 1};
  }
  // Er-MCSI: x_PE = [e1, ė1, e2, ė2] (K_P, eq. (18)) and x_FE = ∫x_PE (K_F, eq. (19)).
  if (which == 0) return {"K_P", {"e", "ė"}, {"N m/rad", "N m s/rad"}, 2};
  return {which == 1 ? "K_F" : "integrator part of K_F", {"∫e", "∫ė"}, {"N m/(rad s)", "N m/rad"}, 2};
}

}  // namespace

std::string gains_figure(const SimulationResult& r, int which, const std::string& title) {
  const Trajectory& tr = r.trajectory;
  const std::vector<Eigen::VectorXd>& g = which == 0 ? tr.kp : which == 1 ? tr.kf : tr.kf_dynamic;
  const int rows = which == 0 ? tr.kp_rows : tr.kf_rows, cols = which == 0 ? tr.kp_cols : tr.kf_cols;
  if (g.empty() || rows == 0 || cols == 0) return "";
  // One panel per unit: the columns of each joint alternate between the signal's panels.
  const GainLabels l = gain_labels(r, which);
  Figure f;
  f.title = title + (which == 2 ? ": " : ": adaptive gains ") + l.name + " (entries)";
  f.columns = 2;
  for (int part = 0; part < l.stride; ++part) {
    Plot p;
    p.width = 560;
    p.height = kPanelHeight;
    p.title = fmt::format("entries on {}_j", l.signal[part]);
    p.x_label = "t (s)";
    p.y_label = fmt::format("{} ({})", l.name, l.unit[part]);
    size_t colour = 0;
    const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                             "#9467bd", "#8c564b", "#e377c2", "#17becf"};
    for (int i = 0; i < rows; ++i)
      for (int j = part; j < cols; j += l.stride)
        p.series.push_back({fmt::format("u{} ← {}{}", i + 1, l.signal[part], j / l.stride + 1),
                            tr.t, column(g, i * cols + j), palette[colour++ % 8]});
    p.hlines = {0.0};
    f.panels.push_back(std::move(p));
  }
  return render_svg(f);
}

SwitchingWindow busiest_switching_window(const SimulationResult& r, int joint, double width) {
  const Trajectory& tr = r.trajectory;
  std::vector<double> at;  // times of the sign changes of u_cmd − u
  int last = 0;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    const double x = tr.u_cmd[k](joint) - tr.u[k](joint);
    const int s = x > 0 ? 1 : x < 0 ? -1 : 0;
    if (s != 0 && last != 0 && s != last) at.push_back(tr.t[k]);
    if (s != 0) last = s;
  }
  SwitchingWindow best;
  size_t lo = 0;
  for (size_t hi = 0; hi < at.size(); ++hi) {
    while (at[hi] - at[lo] > width) ++lo;
    const int n = static_cast<int>(hi - lo + 1);
    if (n > best.changes) best = {at[lo], at[lo] + width, n};
  }
  // Start a few samples before the first switch, so the zoom shows the torque before it.
  const double lead = std::min(0.1 * width, best.t0);
  best.t0 -= lead;
  best.t1 -= lead;
  return best;
}

std::string actuator_figure(const SimulationResult& r, int joint, double limit,
                            const SwitchingWindow& w, const std::string& title) {
  const Trajectory& tr = r.trajectory;
  Plot p;
  p.x_label = "t (s)";
  p.y_label = fmt::format("torque of joint {} (N m)", joint + 1);
  PlotSeries cmd{"commanded u_cmd (cut at ±3 u_L)", tr.t, column(tr.u_cmd, joint), "#7f7f7f"};
  cmd.width = 0.8;
  p.series.push_back(cmd);
  p.series.push_back({"applied sat(u_cmd)", tr.t, column(tr.u, joint), joint_colour(joint)});
  p.hlines = {limit, -limit};
  p.y_min = -3.0 * limit;
  p.y_max = 3.0 * limit;
  Plot full = p, zoom = p;
  full.width = kFullWidth + 200;
  full.height = kPanelHeight;
  full.title = "whole run";
  zoom.width = kZoomWidth;
  zoom.height = kPanelHeight;
  zoom.title = fmt::format("zoom: {}–{} s ({} switches)", fmt::format("{:.3f}", w.t0),
                           fmt::format("{:.3f}", w.t1), w.changes);
  zoom.x_min = w.t0;
  zoom.x_max = w.t1;
  zoom.legend = LegendPlacement::kNone;
  Figure f;
  f.title = title + fmt::format(": commanded and applied torque of joint {} (1 ms samples)",
                                joint + 1);
  f.panels = {zoom, full};
  return render_svg(f);
}

std::string windup_overlay_figure(const SimulationResult& z, const SimulationResult& e,
                                  const std::string& title) {
  const auto norms = [](const std::vector<Eigen::VectorXd>& g) {
    std::vector<double> y;
    y.reserve(g.size());
    for (const auto& v : g) y.push_back(v.norm());
    return y;
  };
  const Trajectory &tz = z.trajectory, &te = e.trajectory;
  // The whole gain chatters over two decades within each period, so one run's band would hide
  // the other's: each gets its own panel on the same log axis. The integrator part is smooth,
  // so its two runs share one panel (solid ε = 0.1, dashed ε = 0).
  PlotSeries wz{"", tz.t, norms(tz.kf), "#d62728"}, we{"", te.t, norms(te.kf), "#1f77b4"};
  PlotSeries iz{"ε = ε₀ = 0 (dashed)", tz.t, norms(tz.kf_dynamic), "#d62728", true};
  PlotSeries ie{"ε = ε₀ = 0.1 (solid)", te.t, norms(te.kf_dynamic), "#1f77b4"};
  wz.width = we.width = ie.width = 1.0;
  iz.width = 1.4;
  // The axis starts where the gains have built up (after 1 s): the zero initial gains would
  // otherwise stretch it over many empty decades.
  const auto range = [](std::initializer_list<const PlotSeries*> series, Plot* p) {
    double lo = INFINITY, hi = 0.0;
    for (const PlotSeries* s : series)
      for (size_t k = 0; k < s->x.size(); ++k) {
        hi = std::max(hi, s->y[k]);
        if (s->x[k] >= 1.0 && s->y[k] > 0.0) lo = std::min(lo, s->y[k]);
      }
    if (std::isfinite(lo) && hi > lo) {
      p->y_min = lo / 2.0;
      p->y_max = hi * 1.5;
    }
  };
  Figure f;
  f.title = title + ": ε = ε₀ = 0 (red) against 0.1 (blue), log scale; K_F entries in "
                    "N m/(rad s) on ∫e, N m/rad on ∫ė";
  f.columns = 3;
  const auto panel = [&](const std::string& name, const std::string& y_label) {
    Plot p;
    p.width = 460;
    p.height = 380;
    p.log_y = true;
    p.legend = LegendPlacement::kBelow;
    p.x_label = "t (s)";
    p.title = name;
    p.y_label = y_label;
    return p;
  };
  Plot pz = panel("‖K_F‖_F (whole gain), ε = ε₀ = 0", "‖K_F‖_F");
  Plot pe = panel("‖K_F‖_F (whole gain), ε = ε₀ = 0.1", "‖K_F‖_F");
  pz.series = {wz};
  pe.series = {we};
  range({&wz, &we}, &pz);
  pe.y_min = pz.y_min;
  pe.y_max = pz.y_max;
  Plot pi = panel("integrator part of K_F, both runs", "‖integrator part of K_F‖_F");
  pi.series = {ie, iz};
  range({&iz, &ie}, &pi);
  f.panels = {pz, pe, pi};
  return render_svg(f);
}

}  // namespace ermcsi
