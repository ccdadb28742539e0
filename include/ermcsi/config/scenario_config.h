// TOML input of `ermcsi-tune simulate --config`: a scenario (built-in base plus overrides), a
// controller and simulator options. Every key is checked; unknown keys are errors.
//
//   [scenario]   base = "paper-normal", duration, torque_limits = [..], settling_time, zeta,
//                initial_theta, initial_dtheta
//   [scenario.arm]   length, com, mass, inertia (lists), payload, gravity, friction
//   [scenario.noise] velocity, position (bools), hold, velocity_sigma, velocity_clip,
//                    position_sigma, position_clip, seed
//   [[scenario.reference]]  kind, amplitude, offset, period, delay, duty (one table per joint)
//   [controller] kind, alpha, beta, eps, eps0, gamma, tau, d, kp, ki, kd, anti_windup,
//                g_p_num, g_p_den, g_f_num, g_f_den (kind = "generalized")
//   [simulator]  rtol, atol_angle, atol_velocity, atol_error_state, atol_gain, sample_rate,
//                max_wall_seconds, check_convergence, output_interval
#pragma once

#include <string>

#include "ermcsi/core/status.h"
#include "ermcsi/sim/simulator.h"

namespace ermcsi {

struct SimulationConfig {
  Scenario scenario;
  ControllerSpec controller;
  SimulatorOptions simulator;
};

/// Parses TOML text (`source` names it in messages) on top of the defaults in `config`.
Status apply_simulation_toml(const std::string& text, const std::string& source,
                             SimulationConfig* config);
/// Reads a file and applies it on top of `config`.
Status load_simulation_config(const std::string& path, SimulationConfig* config);

}  // namespace ermcsi
