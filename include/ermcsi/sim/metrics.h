// Run metrics (issue 4): model-following errors on the true angles, the θ1 sink of Figs. 6–8,
// torques, effort, the adaptive-gain sizes and the wind-up slope of Fig. 9, solver statistics.
#pragma once

#include <string>
#include <vector>

namespace ermcsi {

/// Per joint vectors have m entries. All integrals are over [0, duration], taken on the
/// integrator's accepted steps (IAE, ISE, ITAE fourth-order accurate, effort and saturated time
/// second order; see MetricsAccumulator); peaks and maxima are over the accepted steps, the gain
/// norms over the 1 ms output grid.
struct Metrics {
  std::vector<double> iae;   ///< ∫|θ̄_i − θ_i| dt, rad s
  std::vector<double> ise;   ///< ∫(θ̄_i − θ_i)² dt, rad² s
  std::vector<double> itae;  ///< ∫ t |θ̄_i − θ_i| dt, rad s²
  double max_sink_theta1 = 0.0;  ///< largest −θ_1 while r_1 = 0 (0 if θ_1 never < 0), rad
  std::vector<double> peak_commanded_torque;  ///< max |u_i| before saturation, N m
  std::vector<double> peak_applied_torque;    ///< max |sat(u_i)|, N m
  std::vector<double> saturated_fraction;     ///< time with |u_i| >= u_Li / duration, [0, 1]
  std::vector<double> control_effort;         ///< ∫ sat(u_i)² dt, N² m² s
  std::vector<double> max_abs_error;          ///< max |θ̄_i − θ_i|, rad
  /// Time θ_i spent outside the robot's position limits [lower_i, upper_i], s (trapezoid rule
  /// on the accepted steps; the limits are reported, not enforced: there are no joint stops).
  std::vector<double> position_limit_time;
  std::vector<double> max_position_limit_excess;  ///< largest distance outside the limits, rad
  bool has_gains = false;      ///< false for PID (the gain fields are then 0)
  double kp_norm_final = 0.0;  ///< ‖K_P(T)‖_F
  double kp_norm_max = 0.0;    ///< max_t ‖K_P(t)‖_F
  double kf_norm_final = 0.0;  ///< ‖K_F(T)‖_F
  double kf_norm_max = 0.0;    ///< max_t ‖K_F(t)‖_F
  double kf_integrator_norm_final = 0.0;  ///< ‖strictly proper part of G_F{…}‖_F at T
  double kf_integrator_norm_max = 0.0;
  /// Least-squares slope of ‖K_F(t)‖_F over the last third of the run (wind-up, Fig. 9), 1/s units
  /// of the gain per second.
  double kf_norm_slope_last_third = 0.0;
};

struct SolverStats {
  long steps = 0;
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long linear_setups = 0;
  long error_test_failures = 0;
  long nonlinear_failures = 0;
  long restarts = 0;  ///< CVodeReInit at breakpoints (reference edges, noise holds, samples)
  /// Saturation events located and restarted at (SimulatorOptions::saturation_events): the
  /// times where some |u_i| crossed u_Li. 0 without events.
  long saturation_events = 0;
  double wall_seconds = 0.0;
};

/// Least-squares slope of y over t (0 for fewer than two points).
double least_squares_slope(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace ermcsi
