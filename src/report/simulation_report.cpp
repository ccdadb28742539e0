#include "ermcsi/report/simulation_report.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "ermcsi/report/svg_plot.h"
#include "ermcsi/report/json_values.h"
#include "ermcsi/studies/mrac_verdict.h"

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

std::vector<double> column(const std::vector<Eigen::VectorXd>& rows, int k) {
  std::vector<double> c;
  c.reserve(rows.size());
  for (const auto& r : rows) c.push_back(r(k));
  return c;
}

std::string stem_of(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}
std::string dir_of(const std::string& path) {
  const std::string d = std::filesystem::path(path).parent_path().string();
  return d.empty() ? "." : d;
}

// Figures of one run: per joint r, θ̄, θ (Figs. 5–8); applied torques; K_F entries (Fig. 9).
struct RunFigures {
  std::string joints, torques, kf, kf_dynamic;
};

RunFigures run_figures(const SimulationResult& r, const std::string& title) {
  const Trajectory& tr = r.trajectory;
  RunFigures f;
  const int m = tr.theta.empty() ? 0 : static_cast<int>(tr.theta[0].size());
  Plot pj;
  pj.title = title + ": reference r, model θ̄ and arm θ";
  pj.x_label = "t (s)";
  pj.y_label = "rad";
  pj.height = 380;
  const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  for (int j = 0; j < m; ++j) {
    const std::string c = colors[(2 * j) % 4];
    pj.series.push_back({fmt::format("r{}", j + 1), tr.t, column(tr.r, j), "#999999", true, true});
    pj.series.push_back({fmt::format("θ̄{}", j + 1), tr.t, column(tr.theta_bar, j), "#222222", true});
    pj.series.push_back({fmt::format("θ{}", j + 1), tr.t, column(tr.theta, j), colors[j % 4]});
  }
  pj.hlines = {0.0};
  f.joints = render_svg(pj);
  Plot pt;
  pt.title = title + ": applied torque sat(u)";
  pt.x_label = "t (s)";
  pt.y_label = "N m";
  for (int j = 0; j < m; ++j)
    pt.series.push_back({fmt::format("u{}", j + 1), tr.t, column(tr.u, j), colors[j % 4]});
  f.torques = render_svg(pt);
  if (!tr.kf.empty()) {
    Plot pk;
    pk.title = title + ": adaptive gains K_F (entries)";
    pk.x_label = "t (s)";
    pk.y_label = "gain";
    for (int i = 0; i < tr.kf_rows; ++i)
      for (int j = 0; j < tr.kf_cols; ++j)
        pk.series.push_back({fmt::format("KF_{}_{}", i + 1, j + 1), tr.t,
                             column(tr.kf, i * tr.kf_cols + j), ""});
    f.kf = render_svg(pk);
    pk.title = title + ": integrator part of K_F (entries)";
    pk.series.clear();
    for (int i = 0; i < tr.kf_rows; ++i)
      for (int j = 0; j < tr.kf_cols; ++j)
        pk.series.push_back({fmt::format("KF_{}_{}", i + 1, j + 1), tr.t,
                             column(tr.kf_dynamic, i * tr.kf_cols + j), ""});
    f.kf_dynamic = render_svg(pk);
  }
  return f;
}

std::vector<std::string> metric_row(const std::string& name, const SimulationResult& r) {
  const Metrics& m = r.metrics;
  return {name,
          list(m.iae),
          list(m.ise),
          list(m.itae),
          list(m.max_abs_error),
          fmt_sig(m.max_sink_theta1, 3),
          list(m.peak_commanded_torque, 3),
          list(m.saturated_fraction, 3),
          list(m.control_effort, 4),
          m.has_gains ? fmt_sig(m.kf_norm_final, 3) : "n/a",
          m.has_gains ? fmt_sig(m.kf_norm_slope_last_third, 3) : "n/a",
          r.convergence_error >= 0.0 ? fmt_sig(r.convergence_error, 2) : "not checked",
          r.sensitivity_error >= 0.0 ? fmt_sig(r.sensitivity_error, 2) : "not checked",
          fmt::format("{} / {:.2f} s", r.solver.steps, r.solver.wall_seconds)};
}

const std::vector<std::string> kMetricHeader = {
    "run", "IAE (rad s)", "ISE (rad² s)", "ITAE (rad s²)", "max |θ̄−θ| (rad)", "θ1 sink (rad)",
    "peak commanded u (N m)", "saturated fraction", "effort ∫u² (N² m² s)", "‖K_F‖ final",
    "‖K_F‖ slope, last third (1/s)", "convergence error (rad)",
    "sensitivity error (rad)", "steps / wall"};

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
  const RunFigures fig = run_figures(r, fmt::format("{} / {}", r.scenario, r.controller));
  std::vector<ReportFile> files;
  const auto add_fig = [&](const std::string& suffix, const std::string& svg) {
    if (svg.empty()) return std::string();
    const std::string p = dir + "/" + stem + "-" + suffix + ".svg";
    files.push_back({p, svg});
    return relative_link(md_path, p);
  };
  const std::string fj = add_fig("joints", fig.joints), ft = add_fig("torques", fig.torques),
                    fk = add_fig("kf", fig.kf), fd = add_fig("kf-integrator", fig.kf_dynamic);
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
       {"α, β, ε, ε0, γ, τ, d",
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
  md += "\n## Metrics\n\n" + markdown_table(kMetricHeader, {metric_row(r.controller, r)});
  md += fmt::format(
      "\nSolver: {} steps, {} RHS evaluations, {} Jacobians, {} restarts, {:.3f} s wall.\n",
      r.solver.steps, r.solver.rhs_evaluations, r.solver.jacobian_evaluations, r.solver.restarts,
      r.solver.wall_seconds);
  md += "\n## Figures\n\n";
  if (!fj.empty()) md += fmt::format("![joints]({})\n\n", fj);
  if (!ft.empty()) md += fmt::format("![torques]({})\n\n", ft);
  if (!fk.empty()) md += fmt::format("![K_F]({})\n\n", fk);
  if (!fd.empty()) md += fmt::format("![integrator part of K_F]({})\n\n", fd);
  files.push_back({md_path, md});
  return files;
}

namespace {
// What the extra MRAC runs were given that the Er-MCSI runs were not (studies/mrac_verdict.h).
std::string mrac_knowledge_section() {
  std::string md = "\n**What each controller is given.** ";
  for (const ControllerKnowledge& k : controller_knowledge()) {
    md += fmt::format("{}: ", k.controller);
    for (size_t i = 0; i < k.needs.size(); ++i) md += (i ? "; " : "") + k.needs[i];
    md += ". ";
  }
  return md + "\n";
}
}  // namespace

std::vector<ReportFile> paper_simulation_report_files(const PaperReproduction& paper,
                                                      const std::string& md_path,
                                                      const std::string& command) {
  const std::string dir = dir_of(md_path), stem = stem_of(md_path);
  std::vector<ReportFile> files;
  std::string md = "# Paper reproduction: simulations of section IV-E (Figs. 5–9)\n\n";
  md += fmt::format("Regenerate with (from the repository root):\n\n```\n{}\n```\n\n", command);
  const SimulatorOptions& o = paper.options;
  md += fmt::format(
      "All runs: the paper's two-link arm (section IV-A), reference model ω_n = 4/t_s, ζ = 1, "
      "C_E of eq. (20) with d = 1, square-wave references (2 s period, 0.5 rad amplitude about "
      "0.5 rad, joint 2 delayed 0.5 s), arm at rest at θ = 0. CVODE BDF with rtol {}, atol θ {} "
      "rad, θ̇ {} rad/s, x_FE {}, gains {}. Each run's convergence error is the largest θ "
      "difference against a rerun with every tolerance 100x tighter; its sensitivity error the largest "
      "θ difference between that tighter rerun and one more with θ1(0) = {} rad (the dynamics' "
      "own amplification of a rounding-sized perturbation). Total wall time {:.1f} s.\n\n",
      fmt_sig(o.rtol), fmt_sig(o.atol_angle), fmt_sig(o.atol_velocity), fmt_sig(o.atol_error_state),
      fmt_sig(o.atol_gain), fmt_sig(o.sensitivity_perturbation), paper.wall_seconds);
  md += "The PID gains are ours (the paper does not give its \"best tuned\" gains): kp = (600, 80) "
        "N m/rad, ki = (1500, 200) N m/(rad s), kd = (40, 5) N m s/rad on θ̄ − θ, the same under "
        "strict limits with conditional-integration anti-windup.\n\n";
  md += "## The paper's claims\n\n";
  std::vector<std::vector<std::string>> rows;
  for (const ClaimVerdict& c : paper.claims)
    rows.push_back({c.claim, c.measured, to_string(c.verdict)});
  md += markdown_table({"claim", "measured", "verdict"}, rows);
  md += mrac_knowledge_section();
  md += "\n## Metrics of every run\n\n";
  rows.clear();
  for (const PaperRun& r : paper.runs) {
    if (!r.error.empty()) {
      rows.push_back({r.id + " (" + r.figure + ")", "failed: " + r.error});
      continue;
    }
    rows.push_back(metric_row(r.id + " (" + r.figure + ")", r.result));
  }
  md += markdown_table(kMetricHeader, rows);
  // A run whose tolerance change and whose 1e-10 rad change of θ1(0) move θ by similar amounts is
  // limited by its dynamics (sensitive dependence), not by the solver.
  std::string loose, sensitive;
  for (const PaperRun& r : paper.runs) {
    if (!r.error.empty() || !(r.result.convergence_error > 1e-6)) continue;
    const double c = r.result.convergence_error, s = r.result.sensitivity_error;
    std::string& list = (s >= 0.1 * c) ? sensitive : loose;
    list += fmt::format("{}{} ({} rad{})", list.empty() ? "" : ", ", r.id, fmt_sig(c, 2),
                        s >= 0.0 ? ", sensitivity " + fmt_sig(s, 2) + " rad" : "");
  }
  if (!loose.empty())
    md += fmt::format(
        "\n**Numerical accuracy.** These runs changed by more than 1e-6 rad when every tolerance "
        "was made 100x tighter, so their trajectories are not converged at the default tolerances "
        "and their metrics carry that uncertainty: {}.\n",
        loose);
  if (!sensitive.empty())
    md += fmt::format(
        "\n**Sensitive dynamics.** These runs changed by more than 1e-6 rad when every tolerance "
        "was made 100x tighter, and their tighter reruns changed by a similar amount when θ1(0) was "
        "moved by {} rad: {}. Their closed loop amplifies rounding-sized perturbations (a "
        "tolerance change is one), so no tolerance makes the trajectory converge; each run is "
        "reproducible bit for bit from its inputs, but its curves and metrics are meaningful only "
        "to about that size, and a claim must not rest on smaller differences.\n",
        fmt_sig(paper.options.sensitivity_perturbation), sensitive);
  md += "\n## Runs and figures\n\n";
  for (const PaperRun& r : paper.runs) {
    md += fmt::format("### {} — {}\n\n{}; scenario `{}`.\n\n", r.figure, r.id, r.description,
                      r.scenario.name);
    if (!r.error.empty()) {
      md += fmt::format("This run failed: {}\n\n", r.error);
      continue;
    }
    const RunFigures fig = run_figures(r.result, r.figure + " " + r.id);
    const auto add = [&](const std::string& suffix, const std::string& svg, const char* alt) {
      if (svg.empty()) return;
      const std::string p = dir + "/figures/" + stem + "-" + r.id + "-" + suffix + ".svg";
      files.push_back({p, svg});
      md += fmt::format("![{}]({})\n\n", alt, relative_link(md_path, p));
    };
    add("joints", fig.joints, "joints");
    if (r.id.rfind("fig9", 0) == 0) {
      add("kf", fig.kf, "K_F");
      add("kf-integrator", fig.kf_dynamic, "integrator part of K_F");
    } else
      add("torques", fig.torques, "torques");
  }
  files.push_back({md_path, md});
  return files;
}

}  // namespace ermcsi
