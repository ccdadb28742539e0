#include "ermcsi/report/simulation_report.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "ermcsi/report/svg_plot.h"
#include "ermcsi/report/json_values.h"
#include "ermcsi/studies/paper_claims.h"
#include "simulation_figures.h"
#include "simulation_tables.h"

namespace ermcsi {
namespace {

nlohmann::json arr(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(json_number(x));
  return a;
}

std::string list(const std::vector<double>& v, int digits = 4) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + fmt_sig(x, digits);
  return s;
}

std::string stem_of(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}
std::string dir_of(const std::string& path) {
  const std::string d = std::filesystem::path(path).parent_path().string();
  return d.empty() ? "." : d;
}

}  // namespace

nlohmann::json simulation_json(const SimulationResult& r) {
  const Metrics& m = r.metrics;
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["controller"] = r.controller;
  j["metrics"] = {{"iae", arr(m.iae)},
                  {"ise", arr(m.ise)},
                  {"itae", arr(m.itae)},
                  {"max_abs_error", arr(m.max_abs_error)},
                  {"max_sink_theta1", json_number(m.max_sink_theta1)},
                  {"peak_commanded_torque", arr(m.peak_commanded_torque)},
                  {"peak_applied_torque", arr(m.peak_applied_torque)},
                  {"saturated_fraction", arr(m.saturated_fraction)},
                  {"saturated_time", arr(m.saturated_time)},
                  {"switching_rate", arr(m.switching_rate)},
                  {"torque_variation_rate", arr(m.torque_variation_rate)},
                  {"control_effort", arr(m.control_effort)},
                  {"kp_norm_final", json_number(m.kp_norm_final)},
                  {"kp_norm_max", json_number(m.kp_norm_max)},
                  {"kf_norm_final", json_number(m.kf_norm_final)},
                  {"kf_norm_max", json_number(m.kf_norm_max)},
                  {"kf_integrator_norm_final", json_number(m.kf_integrator_norm_final)},
                  {"kf_norm_slope_last_third", json_number(m.kf_norm_slope_last_third)}};
  j["solver"] = {{"steps", r.solver.steps},
                 {"rhs_evaluations", r.solver.rhs_evaluations},
                 {"jacobian_evaluations", r.solver.jacobian_evaluations},
                 {"restarts", r.solver.restarts},
                 {"saturation_events", r.solver.saturation_events},
                 {"wall_seconds", json_number(r.solver.wall_seconds)}};
  if (r.convergence_error >= 0.0) j["solver"]["convergence_error"] = json_number(r.convergence_error);
  if (r.sensitivity_error >= 0.0) j["solver"]["sensitivity_error"] = json_number(r.sensitivity_error);
  return j;
}

std::vector<TrajectoryColumn> trajectory_columns(const Trajectory& tr) {
  const int m = tr.theta.empty() ? 0 : static_cast<int>(tr.theta[0].size());
  std::vector<TrajectoryColumn> columns{{"t", "s"}};
  const std::pair<const char*, const char*> signals[] = {
      {"r", "rad"},       {"theta_bar", "rad"}, {"theta", "rad"},
      {"dtheta", "rad/s"}, {"u_cmd", "N m"},    {"u", "N m"}};
  for (const auto& [name, unit] : signals)
    for (int j = 0; j < m; ++j) columns.push_back({fmt::format("{}{}", name, j + 1), unit});
  for (int i = 0; i < tr.kf_rows; ++i)
    for (int j = 0; j < tr.kf_cols; ++j)
      columns.push_back({fmt::format("KF_{}_{}", i + 1, j + 1), "gain"});
  return columns;
}

nlohmann::json step_response_json(const std::vector<JointStepResponse>& joints,
                                  const StepInfoOptions& options) {
  const auto opt = [](const std::optional<double>& v) {
    return v ? json_number(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json j;
  j["signal"] = "theta_i against the steps of r_i";
  j["units"] = {{"time", "s"}, {"angle", "rad"}, {"overshoot", "%"}};
  j["rise_limits"] = {options.rise_low, options.rise_high};
  j["settling_band"] = options.settling_band;
  j["joints"] = nlohmann::json::array();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const StepInfoSummary& s = joints[i].summary;
    nlohmann::json joint;
    joint["joint"] = i + 1;
    joint["summary"] = {{"steps", s.steps},
                        {"risen", s.risen},
                        {"settled", s.settled},
                        {"max_rise_time", opt(s.max_rise_time)},
                        {"max_settling_time", opt(s.max_settling_time)},
                        {"max_overshoot_percent", json_number(s.max_overshoot_percent)},
                        {"max_undershoot_percent", json_number(s.max_undershoot_percent)},
                        {"max_abs_steady_state_error", json_number(s.max_abs_steady_state_error)}};
    joint["steps"] = nlohmann::json::array();
    for (const StepInfo& st : joints[i].steps)
      joint["steps"].push_back({{"start_time", json_number(st.step.start_time)},
                                {"end_time", json_number(st.step.end_time)},
                                {"initial", json_number(st.step.initial)},
                                {"final", json_number(st.step.final)},
                                {"status", to_string(st.status)},
                                {"rise_time", opt(st.rise_time)},
                                {"settling_time", opt(st.settling_time)},
                                {"overshoot_percent", json_number(st.overshoot_percent)},
                                {"undershoot_percent", json_number(st.undershoot_percent)},
                                {"peak", json_number(st.peak)},
                                {"peak_time", json_number(st.peak_time)},
                                {"steady_state_error", json_number(st.steady_state_error)}});
    j["joints"].push_back(std::move(joint));
  }
  return j;
}

std::vector<ReportFile> simulation_report_files(const SimulationResult& r, const Scenario& sc,
                                                const ControllerSpec& spec,
                                                const SimulatorOptions& opt,
                                                const std::string& md_path,
                                                const std::string& command) {
  const std::string dir = dir_of(md_path), stem = stem_of(md_path);
  const std::string title = fmt::format("{} / {}", r.scenario, r.controller);
  std::vector<ReportFile> files;
  const auto add_fig = [&](const std::string& suffix, const std::string& svg) {
    if (svg.empty()) return std::string();
    const std::string p = dir + "/" + stem + "-" + suffix + ".svg";
    files.push_back({p, svg});
    return relative_link(md_path, p);
  };
  const std::string fj = add_fig("joints", joints_figure(r, title)),
                    fe = add_fig("error", tracking_error_figure(r, title)),
                    ft = add_fig("torques", torques_figure(r, sc.torque_limits, title)),
                    fp = add_fig("kp", gains_figure(r, 0, title)),
                    fk = add_fig("kf", gains_figure(r, 1, title)),
                    fd = add_fig("kf-integrator", gains_figure(r, 2, title));
  std::string md = fmt::format("# Simulation: {} with {}\n\nRegenerate with:\n\n```\n{}\n```\n\n",
                               r.scenario, r.controller, command);
  md += "## Setup\n\n";
  md += markdown_table(
      {"item", "value"},
      {{"scenario", sc.name},
       {"torque limits (N m)", list(sc.torque_limits)},
       {"t_s, ζ (reference model, sec. IV-B)", fmt::format("{} s, {}", fmt_sig(sc.settling_time), fmt_sig(sc.zeta))},
       {"duration", fmt::format("{} s", fmt_sig(sc.duration))},
       {"noise", sc.noise.enabled()
                     ? fmt::format("velocity σ {} rad/s, clip ±{}, hold {} s, seed {}",
                                   fmt_sig(sc.noise.velocity_sigma), fmt_sig(sc.noise.velocity_clip),
                                   fmt_sig(sc.noise.hold), sc.noise.seed)
                     : std::string("none")},
       {"controller", to_string(spec.kind)},
       {"filter verdict", [&] {
          const std::string v = osp_sentence(run_osp_verdict(spec));
          return v.empty() ? std::string("n/a (no adaptive gain filters)") : v;
        }()},
       {"α, β, ε, ε₀, γ, τ, d",
        fmt::format("{}, {}, {}, {}, {}, {}, {}", fmt_sig(spec.filters.alpha),
                    fmt_sig(spec.filters.beta), fmt_sig(spec.filters.eps),
                    fmt_sig(spec.filters.eps0), fmt_sig(spec.filters.gamma),
                    fmt_sig(spec.filters.tau), fmt_sig(spec.d))},
       {"PID kp, ki, kd", fmt::format("[{}], [{}], [{}]{}", list(spec.kp), list(spec.ki),
                                      list(spec.kd), spec.anti_windup ? ", anti-windup" : "")},
       {"solver", fmt::format("CVODE BDF, rtol {}, atol θ {} / θ̇ {} / x_FE {} / gains {}{}",
                              fmt_sig(opt.rtol), fmt_sig(opt.atol_angle),
                              fmt_sig(opt.atol_velocity), fmt_sig(opt.atol_error_state),
                              fmt_sig(opt.atol_gain),
                              opt.sample_rate > 0 ? fmt::format(", controller sampled at {} Hz",
                                                                fmt_sig(opt.sample_rate))
                                                  : std::string())}});
  const std::vector<TableRun> runs{{r.controller, &r, sc.torque_limits}};
  md += "\n## Metrics\n\nTracking errors (θ̄ − θ, the model output minus the arm):\n\n" +
        tracking_table(runs) + "\n" + error_effort_table(runs);
  md += "\nActuators (sat(u) is the applied torque; a switch is u_cmd − sat(u) changing sign, "
        "the command jumping from one limit to the other):\n\n" + actuator_table(runs);
  if (const std::string g = gains_table(runs); !g.empty())
    md += fmt::format("\nAdaptive gains (settle time: every entry within {} % of ‖K(T)‖_F of "
                      "its final value from then on):\n\n{}",
                      fmt_sig(100 * kGainSettleBand), g);
  md += "\n" + numerics_table(runs);
  md += fmt::format(
      "\nSolver: {} steps, {} RHS evaluations, {} Jacobians, {} restarts, {:.3f} s wall.\n",
      r.solver.steps, r.solver.rhs_evaluations, r.solver.jacobian_evaluations, r.solver.restarts,
      r.solver.wall_seconds);
  md += "\n## Figures\n\n";
  if (!fj.empty()) md += fmt::format("![joints]({})\n\n", fj);
  if (!fe.empty()) md += fmt::format("![tracking error]({})\n\n", fe);
  if (!ft.empty()) md += fmt::format("![torques]({})\n\n", ft);
  if (!fp.empty()) md += fmt::format("![K_P]({})\n\n", fp);
  if (!fk.empty()) md += fmt::format("![K_F]({})\n\n", fk);
  if (!fd.empty()) md += fmt::format("![integrator part of K_F]({})\n\n", fd);
  md += provenance_footer(command);
  files.push_back({md_path, md});
  return files;
}

}  // namespace ermcsi
