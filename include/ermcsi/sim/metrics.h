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
  std::vector<double> saturated_time;         ///< time with |u_i| >= u_Li, s
  /// Chattering (ActuatorChatter): Σ_k |sat(u_i)(t_k) − sat(u_i)(t_{k−1})| over the accepted
  /// steps / duration, N m/s. A smooth torque varies by a few limits per reference step; a
  /// relay-like one by 2 u_Li per switch.
  std::vector<double> torque_variation_rate;
  /// Sign changes of u_cmd_i − sat(u_i) (the saturation switching from one limit to the other)
  /// per second of saturated time, 1/s; 0 when never saturated.
  std::vector<double> switching_rate;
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
  /// Least-squares slope of ‖K_F(t)‖_F over the last third of the run (wind-up, Fig. 9), in
  /// ‖K_F‖_F per second (K_F's entries mix N m/(rad s) and N m/rad: no single SI unit).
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

/// Chattering of one actuator with torque limit u_L > 0 (N m), from the commanded torque u at
/// increasing times. Time saturated: trapezoid rule on the indicator |u| >= u_L within segments;
/// total variation of sat(u) over every sample, across segments too (a torque jump at an event is
/// a real change); a switch: the sign of u − sat(u) becoming the opposite of its last non-zero
/// sign (from one limit to the other, with or without unsaturated time between).
class ActuatorChatter {
 public:
  explicit ActuatorChatter(double limit) : limit_(limit) {}
  /// First sample of an integration segment (the run's start, or after a restart).
  void begin(double t, double u);
  /// The next sample of the segment.
  void step(double t, double u);
  double saturated_time() const { return saturated_time_; }  ///< s
  double total_variation() const { return variation_; }     ///< N m
  long switches() const { return switches_; }
  /// total_variation / duration (N m/s) and switches / saturated_time (1/s; 0 if never saturated).
  double variation_rate(double duration) const;
  double switching_rate() const;

 private:
  void sample(double t, double u);
  double limit_;
  double t_ = 0.0, saturated_ = 0.0, applied_ = 0.0;
  bool has_sample_ = false;
  int last_sign_ = 0;
  long switches_ = 0;
  double saturated_time_ = 0.0, variation_ = 0.0;
};

/// The earliest sample time after which |y_k − y_final| <= band for every later sample k, with
/// y_final the last sample (band >= 0, in the unit of y): when a gain has settled to within the
/// band of its final value, s. t[0] when every sample is within the band; the last time when
/// only the last is (the signal has not settled within the record); NaN for an empty record.
double settle_time(const std::vector<double>& t, const std::vector<double>& y, double band);

/// Least-squares slope of y over t (0 for fewer than two points).
double least_squares_slope(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace ermcsi
