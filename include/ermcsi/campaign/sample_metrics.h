// The scalar metrics of one campaign sample, taken from simulate()'s Metrics (metrics.h):
// integrals summed over the joints, peaks and fractions the largest over the joints.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/sim/controllers.h"
#include "ermcsi/sim/metrics.h"

namespace ermcsi {

/// In order: iae, ise, itae (Σ_i, rad s, rad² s, rad s²), max_abs_error (max_i, rad),
/// max_sink_theta1 (rad), peak_commanded_torque, peak_applied_torque (max_i, N m),
/// saturated_fraction (max_i, [0, 1]), control_effort (Σ_i, N² m² s), position_limit_time
/// (Σ_i, s), kf_norm_max (‖K_F‖_F), kf_norm_slope (wind-up slope of Fig. 9, 1/s). Larger is
/// worse for every one.
const std::vector<std::string>& sample_metric_names();
/// Unit of each metric, for reports.
const std::vector<std::string>& sample_metric_units();
/// Index of `name` in sample_metric_names(), or −1.
int sample_metric_index(const std::string& name);
/// Whether metric `index` applies to a controller kind (the gain metrics need adaptive gains).
bool sample_metric_applies(int index, ControllerKind kind);
/// The values of sample_metric_names() for one run (0 for the gain metrics of PID / off).
std::vector<double> sample_metrics(const Metrics& m);

}  // namespace ermcsi
