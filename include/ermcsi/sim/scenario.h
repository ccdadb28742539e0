// The simulated experiment (section IV-E): arm, torque limits, reference model, reference input,
// observation noise, duration; and the built-in scenarios of the paper.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/sim/arm.h"
#include "ermcsi/sim/noise.h"
#include "ermcsi/sim/reference.h"

namespace ermcsi {

struct Scenario {
  std::string name = "paper-normal";
  ArmParameters arm;                            ///< section IV-A
  std::vector<double> torque_limits = {30.0, 11.0};  ///< u_Li, N m, (0, inf), one per joint
  double settling_time = 0.3;   ///< t_s of the reference model, s, (0, inf); ω_n = 4/t_s (IV-B)
  double zeta = 1.0;            ///< ζ of the reference model, (0, inf) (IV-B)
  ReferenceSignal reference = ReferenceSignal::paper();  ///< r(t), section IV-E
  NoiseOptions noise;           ///< observation noise, section IV-E(3); off by default
  double duration = 20.0;       ///< simulated time, s, (0, 1e6]
  std::vector<double> initial_theta;   ///< θ(0), rad; empty = 0 (the paper's horizontal start)
  std::vector<double> initial_dtheta;  ///< θ̇(0), rad/s; empty = 0

  int dof() const { return arm.dof(); }
  Status Validate() const;
};

/// Names of the built-in scenarios, in display order.
std::vector<std::string> builtin_scenario_names();

/// paper-normal: limits 30/11 N m, t_s = 0.3 s, 20 s (Fig. 5).
/// paper-strict: limits 20/7.3 N m (Fig. 6).
/// paper-strict-slow: 20/7.3 N m with t_s = 0.35 s (Fig. 7).
/// paper-noise: paper-normal with velocity noise, hold 10 ms, σ = 2/3 rad/s, clip ±2 (Fig. 8).
/// paper-windup: paper-noise for 60 s (Fig. 9).
/// Unknown name → kInvalidInput naming `field` and listing the names.
Expected<Scenario> builtin_scenario(const std::string& name, const std::string& field = "scenario");

}  // namespace ermcsi
