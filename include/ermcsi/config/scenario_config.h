// TOML input of `ermcsi-tune simulate --config`: a scenario (built-in base plus overrides), a
// controller and simulator options. Every key is checked; unknown keys are errors.
//
//   [scenario]   base = "paper-normal", duration, torque_limits = [..], settling_time, zeta,
//                initial_theta, initial_dtheta
//   [scenario.arm]   length, com, mass, inertia (lists), payload, gravity, friction
//   [scenario.noise] velocity, position (bools), hold, velocity_sigma, velocity_clip,
//                    position_sigma, position_clip, seed
//   [[scenario.reference]]  kind, amplitude, offset, period, delay, duty, waypoint_times,
//                waypoint_values (kind = "quintic"; one table per joint)
//   [controller] kind, alpha, beta, eps, eps0, gamma, tau, d, kp, ki, kd, anti_windup,
//                g_p_num, g_p_den, g_f_num, g_f_den (kind = "generalized")
//   [simulator]  rtol, atol_angle, atol_velocity, atol_error_state, atol_gain, sample_rate,
//                max_wall_seconds, check_convergence, output_interval, saturation_events,
//                newton_convergence_coefficient
//   [robot]      urdf (path, relative to the file), base, tip, payload, gravity = [x, y, z],
//                mass_scale, com_scale, inertia_scale (per link factors, InertialScales),
//                damping (per joint, N m s/rad, replaces the URDF's <dynamics damping>)
//   [design]     file (a JSON design of `ermcsi-design synthesize --json`, relative to the file)
//   [scenario] reference_csv = "file.csv" (t, r1..rm) replaces [[scenario.reference]]
// With [robot], [scenario] base names a robot scenario (point-to-point, point-to-point-noise,
// hold; the paper's for a two-joint robot) and defaults to point-to-point.
#pragma once

#include <string>

#include <optional>

#include "ermcsi/core/status.h"
#include "ermcsi/robot/urdf_robot.h"
#include "ermcsi/sim/simulator.h"

namespace ermcsi {

struct SimulationConfig {
  /// The robot (URDF); unset = the paper's arm of the scenario (scenario.arm).
  std::optional<RobotModel> robot;
  std::string robot_file;  ///< where `robot` was read from (for reports)
  /// The design (from a design file); unset = synthesized from the scenario's t_s, ζ and the
  /// controller's d with DesignOptions::paper (section IV-C), for the robot's joint count.
  std::optional<DesignResult> design;
  std::string design_file;  ///< where `design` was read from
  Scenario scenario;
  ControllerSpec controller;
  SimulatorOptions simulator;
};

/// Loads the URDF `path` into config->robot and, unless `keep_scenario`, makes the robot's
/// default scenario (point-to-point) the scenario.
Status set_robot(const std::string& path, const ChainOptions& chain, bool keep_scenario,
                 SimulationConfig* config);
/// Puts the results together: robot (or the paper's arm), design (or the synthesized one),
/// controller and scenario. Validates the whole ClosedLoopSpec.
Expected<ClosedLoopSpec> closed_loop_spec(const SimulationConfig& config);

/// Parses TOML text (`source` names it in messages) on top of the defaults in `config`.
Status apply_simulation_toml(const std::string& text, const std::string& source,
                             SimulationConfig* config);
/// Reads a file and applies it on top of `config`.
Status load_simulation_config(const std::string& path, SimulationConfig* config);

}  // namespace ermcsi
