// Rendering of simulation results (issue 4): the `--json` object, the 1 ms CSV, the Markdown
// report of one run with its SVG figures (Figs. 5–8 style joint plots, torques, K_F entries as in
// Fig. 9), and the paper reproduction report reports/paper/simulation.md.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ermcsi/report/markdown.h"
#include "ermcsi/sim/simulator.h"
#include "ermcsi/sim/step_info.h"
#include "ermcsi/studies/paper_reproduction.h"

namespace ermcsi {

/// {"scenario", "controller", "metrics": {iae, ise, itae, max_sink_theta1, peak_commanded_torque,
/// peak_applied_torque, saturated_fraction, saturated_time (s), switching_rate (1/s),
/// torque_variation_rate (N m/s), control_effort, max_abs_error, kp_norm_final,
/// kp_norm_max, kf_norm_final, kf_norm_max, kf_integrator_norm_final, kf_norm_slope_last_third},
/// "solver": {steps, rhs_evaluations, jacobian_evaluations, restarts, wall_seconds,
/// convergence_error (only when checked)}}. Per-joint values are arrays; non-finite → null.
nlohmann::json simulation_json(const SimulationResult& result);

/// One column of the recorded trajectory: its name and unit.
struct TrajectoryColumn {
  std::string name;  ///< "t", "r1", "theta_bar1", "theta1", "dtheta1", "u_cmd1", "u1", "KF_1_1"
  std::string unit;  ///< "s", "rad", "rad/s", "N m"; "gain" for the K_F entries (their unit is
                     ///< N m per unit of the signal they multiply, which depends on the controller)
};

/// The columns of simulation_csv (and of `simulate --mat`), in order: t, r1.., theta_bar1..,
/// theta1.., dtheta1.., u_cmd1.., u1.., KF_1_1, KF_1_2, … (row-major).
std::vector<TrajectoryColumn> trajectory_columns(const Trajectory& trajectory);
inline std::vector<TrajectoryColumn> simulation_columns(const SimulationResult& result) {
  return trajectory_columns(result.trajectory);
}

/// The trajectory as CSV: one header line naming every column with its unit in brackets,
/// "t [s],r1 [rad],...,theta1 [rad],...,dtheta1 [rad/s],...,u1 [N m],...,KF_1_1 [gain]", then one
/// row per `stride`-th sample (1 = every sample, the first sample always included; stride >= 1)
/// in the shortest decimal that reads back to the same double ("0.001", "-1.2345678901234567e-05"),
/// so every value round-trips exactly. Empty trajectory → header only. (src/report/trajectory_csv.cpp)
std::string simulation_csv(const SimulationResult& result, int stride = 1);

/// simulation_csv(result, stride) written atomically to `path` (as write_file_atomic: complete or
/// untouched), streamed through a small reused buffer instead of the whole text in memory: what
/// `simulate --csv` uses. Same bytes as simulation_csv. (src/report/trajectory_csv.cpp)
Status write_simulation_csv(const std::string& path, const SimulationResult& result, int stride = 1);

/// The "step_response" object of `simulate --json`: {"signal", "units", "rise_limits",
/// "settling_band", "joints": [{"joint", "summary": {steps, risen, settled, max_rise_time,
/// max_settling_time, max_overshoot_percent, max_undershoot_percent,
/// max_abs_steady_state_error}, "steps": [{start_time, end_time, initial, final, status,
/// rise_time, settling_time, overshoot_percent, undershoot_percent, peak, peak_time,
/// steady_state_error}]}]}; undefined times are null (see step_info.h).
nlohmann::json step_response_json(const std::vector<JointStepResponse>& joints,
                                  const StepInfoOptions& options);

/// The Markdown report of one run and its figures (beside it, "<stem>-joints.svg",
/// "<stem>-torques.svg", "<stem>-kf.svg"). `command` is the regeneration command line.
std::vector<ReportFile> simulation_report_files(const SimulationResult& result,
                                                const Scenario& scenario,
                                                const ControllerSpec& controller,
                                                const SimulatorOptions& options,
                                                const std::string& markdown_path,
                                                const std::string& command);

/// reports/paper/simulation.md (the claims with to_string(Verdict), every run's metrics and
/// figures) and its figures under "<dir>/figures/".
std::vector<ReportFile> paper_simulation_report_files(const PaperReproduction& paper,
                                                      const std::string& markdown_path,
                                                      const std::string& command);

}  // namespace ermcsi
