#include "ermcsi/report/robot_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ermcsi/report/svg_plot.h"

namespace ermcsi {
namespace {

std::string list(const std::vector<double>& v, int digits = 3) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + fmt_sig(x, digits);
  return s;
}

// One panel of every joint's trace f(k, joint) for one run.
std::string joint_plot(const RobotRun& run, const std::string& title, const std::string& y_label,
                       double (*value)(const Trajectory&, size_t, int, const RobotModel&),
                       const RobotModel& robot, std::vector<double> hlines = {}) {
  const Trajectory& tr = run.result.trajectory;
  if (tr.t.empty()) return {};
  Plot p;
  p.title = title;
  p.x_label = "t (s)";
  p.y_label = y_label;
  p.hlines = std::move(hlines);
  for (int j = 0; j < robot.dof(); ++j) {
    PlotSeries s;
    s.label = robot.joints()[static_cast<size_t>(j)].name;
    for (size_t k = 0; k < tr.t.size(); k += 5) {  // 5 ms: every transient still resolved
      s.x.push_back(tr.t[k]);
      s.y.push_back(value(tr, k, j, robot));
    }
    p.series.push_back(std::move(s));
  }
  return render_svg(p);
}

double tracking_error_mrad(const Trajectory& tr, size_t k, int j, const RobotModel&) {
  return 1e3 * (tr.theta_bar[k](j) - tr.theta[k](j));
}

double torque_fraction(const Trajectory& tr, size_t k, int j, const RobotModel& robot) {
  const double lim = robot.joints()[static_cast<size_t>(j)].effort_limit;
  return std::isfinite(lim) ? tr.u[k](j) / lim : 0.0;
}

double joint_angle(const Trajectory& tr, size_t k, int j, const RobotModel&) {
  return tr.theta[k](j);
}

std::string joint_table(const RobotModel& robot, const std::vector<RobotRun>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (int j = 0; j < robot.dof(); ++j) {
    const JointInfo& info = robot.joints()[static_cast<size_t>(j)];
    for (const RobotRun& r : runs) {
      const Metrics& m = r.result.metrics;
      const size_t J = static_cast<size_t>(j);
      rows.push_back({fmt::format("{} {}", j + 1, info.name), r.label, fmt_sig(m.iae[J], 4),
                      fmt_sig(1e3 * m.max_abs_error[J], 4),
                      fmt::format("{} / {}", fmt_sig(m.peak_applied_torque[J], 4),
                                  fmt_sig(info.effort_limit, 4)),
                      fmt_sig(m.peak_commanded_torque[J], 4), fmt_sig(m.saturated_fraction[J], 3),
                      fmt_sig(m.position_limit_time[J], 3)});
    }
  }
  return markdown_table({"joint", "controller", "IAE (rad s)", "max |θ̄ − θ| (mrad)",
                         "peak applied / limit (N m)", "peak commanded (N m)",
                         "saturated fraction", "time outside position limits (s)"},
                        rows);
}

std::string evidence_table(const std::vector<RobotRun>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const RobotRun& r : runs) {
    const SimulationResult& s = r.result;
    rows.push_back({r.label, to_string(s.termination),
                    s.convergence_error >= 0 ? fmt_sig(s.convergence_error, 3) : "not run",
                    s.sensitivity_error >= 0 ? fmt_sig(s.sensitivity_error, 3) : "not run",
                    fmt::format("{}", s.solver.steps), fmt::format("{}", s.solver.rhs_evaluations),
                    fmt::format("{}", s.solver.jacobian_evaluations),
                    fmt::format("{:.2f}", s.solver.wall_seconds)});
  }
  return markdown_table({"controller", "outcome", "convergence error vs 100x tighter (rad)",
                         "sensitivity to θ1(0) + 1e-10 (rad)", "steps", "RHS calls", "Jacobians",
                         "wall (s)"},
                        rows);
}

}  // namespace

std::vector<ReportFile> robot_report_files(const RobotModel& robot, const std::string& robot_file,
                                           const Scenario& scenario,
                                           const SimulatorOptions& options,
                                           const std::vector<RobotRun>& runs,
                                           const std::string& md_path, const std::string& command) {
  const std::filesystem::path md(md_path);
  const std::string dir = md.parent_path().string(), stem = md.stem().string();
  std::vector<ReportFile> files;
  std::string figures;
  const auto add = [&](const std::string& suffix, const std::string& svg, const std::string& alt) {
    if (svg.empty()) return;
    const std::string p = (dir.empty() ? "" : dir + "/") + stem + "-" + suffix + ".svg";
    files.push_back({p, svg});
    figures += fmt::format("![{}]({})\n\n", alt, relative_link(md_path, p));
  };
  for (size_t i = 0; i < runs.size(); ++i) {
    const RobotRun& r = runs[i];
    const std::string id = fmt::format("run{}", i + 1);
    add(id + "-angles", joint_plot(r, r.label + ": joint angles θ", "θ (rad)", joint_angle, robot),
        r.label + " joint angles");
    add(id + "-error",
        joint_plot(r, r.label + ": tracking error θ̄ − θ", "θ̄ − θ (mrad)", tracking_error_mrad,
                   robot, {0.0}),
        r.label + " tracking error");
    add(id + "-torque",
        joint_plot(r, r.label + ": applied torque / effort limit", "u / u_L", torque_fraction,
                   robot, {-1.0, 1.0}),
        r.label + " torque against limits");
  }
  std::string labels;
  for (const RobotRun& r : runs) labels += (labels.empty() ? "" : " vs ") + r.label;
  std::string text =
      fmt::format("# {}: {} on the {} task\n\n", robot.name(), labels, scenario.name);
  text += fmt::format("Regenerate with (from the repository root):\n\n```\n{}\n```\n\n", command);
  text += "## Setup\n\n";
  std::vector<std::vector<std::string>> setup = {
      {"robot", fmt::format("{} ({} joints): {}", robot.name(), robot.dof(), robot.source())},
      {"model file", robot_file},
      {"payload at the tip", fmt::format("{} kg", fmt_sig(robot.payload()))},
      {"effort limits (N m)", list(robot.effort_limits())},
      {"joint damping (N m s/rad)", list(robot.damping())},
      {"task", fmt::format("{}, {} s; every joint moves 0.5 rad by a rest-to-rest quintic and back",
                           scenario.name, fmt_sig(scenario.duration))},
      {"solver", fmt::format("CVODE BDF, rtol {}", fmt_sig(options.rtol))}};
  for (const RobotRun& r : runs) setup.push_back({r.label, r.description});
  text += markdown_table({"item", "value"}, setup);
  text += "\n## Per joint\n\n" + joint_table(robot, runs);
  text += "\n## Numerical evidence\n\nEach run is rerun at 100x tighter tolerances (convergence) "
          "and with θ1(0) moved by 1e-10 rad (sensitivity); a figure is trustworthy to about the "
          "larger of the two.\n\n" +
          evidence_table(runs);
  text += "\n## Figures\n\n" + figures;
  text += provenance_footer(command);
  files.push_back({md_path, text});
  return files;
}

}  // namespace ermcsi
