// The scalar metrics of one campaign sample, taken from simulate()'s Metrics (metrics.h):
// integrals summed over the joints, peaks and fractions the largest over the joints.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/sim/closed_loop_spec.h"
#include "ermcsi/sim/controllers.h"
#include "ermcsi/sim/metrics.h"
#include "ermcsi/sim/step_info.h"

namespace ermcsi {

/// In order: iae, ise, itae (Σ_i, rad s, rad² s, rad s²), max_abs_error (max_i, rad),
/// max_sink_theta1 (rad), peak_commanded_torque, peak_applied_torque (max_i, N m),
/// saturated_fraction (max_i, [0, 1]), control_effort (Σ_i, N² m² s), position_limit_time
/// (Σ_i, s), kf_norm_max (‖K_F‖_F), kf_norm_slope (wind-up slope of Fig. 9, ‖K_F‖_F/s), and the
/// stepinfo characteristics of θ against the reference steps (step_info.h, MATLAB's
/// definitions, worst over the joints and steps): rise_time (10–90 %, s), settling_time (2 %
/// band, s), overshoot (% of the step), steady_state_error (|r − θ| at the end of each step's
/// window, rad). A step that never rises or never settles counts as its whole window (the time
/// to the next step), as the tuner's settling requirement counts it, so the metric stays defined
/// and larger is worse. Larger is worse for every metric.
const std::vector<std::string>& sample_metric_names();
/// Unit of each metric, for reports.
const std::vector<std::string>& sample_metric_units();
/// Index of `name` in sample_metric_names(), or −1.
int sample_metric_index(const std::string& name);
/// Whether metric `index` applies to a closed loop: the gain metrics need adaptive gains (not
/// PID / off), the stepinfo metrics a reference with steps (reference_steps from θ(0)).
bool sample_metric_applies(int index, const ClosedLoopSpec& loop);
/// Whether the stepinfo metrics apply to `loop` (its run must then record the trajectory).
bool step_metrics_apply(const ClosedLoopSpec& loop);
/// The values of sample_metric_names() for one run (0 for the gain metrics of PID / off); the
/// stepinfo metrics from `steps` (trajectory_step_response of the run), 0 when null.
std::vector<double> sample_metrics(const Metrics& m,
                                   const std::vector<JointStepResponse>* steps = nullptr);

}  // namespace ermcsi
