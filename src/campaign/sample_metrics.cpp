#include "ermcsi/campaign/sample_metrics.h"

#include <algorithm>
#include <numeric>

namespace ermcsi {

namespace {

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }
double largest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

}  // namespace

const std::vector<std::string>& sample_metric_names() {
  static const std::vector<std::string> names = {
      "iae", "ise", "itae", "max_abs_error", "max_sink_theta1", "peak_commanded_torque",
      "peak_applied_torque", "saturated_fraction", "control_effort", "position_limit_time",
      "kf_norm_max", "kf_norm_slope"};
  return names;
}

const std::vector<std::string>& sample_metric_units() {
  static const std::vector<std::string> units = {
      "rad s", "rad^2 s", "rad s^2", "rad", "rad", "N m", "N m", "", "N^2 m^2 s", "s", "", "1/s"};
  return units;
}

int sample_metric_index(const std::string& name) {
  const auto& n = sample_metric_names();
  const auto it = std::find(n.begin(), n.end(), name);
  return it == n.end() ? -1 : static_cast<int>(it - n.begin());
}

bool sample_metric_applies(int index, ControllerKind kind) {
  const bool gains = kind != ControllerKind::kPid && kind != ControllerKind::kOff;
  return gains || index < sample_metric_index("kf_norm_max");
}

std::vector<double> sample_metrics(const Metrics& m) {
  return {sum(m.iae),
          sum(m.ise),
          sum(m.itae),
          largest(m.max_abs_error),
          m.max_sink_theta1,
          largest(m.peak_commanded_torque),
          largest(m.peak_applied_torque),
          largest(m.saturated_fraction),
          sum(m.control_effort),
          sum(m.position_limit_time),
          m.has_gains ? m.kf_norm_max : 0.0,
          m.has_gains ? m.kf_norm_slope_last_third : 0.0};
}

}  // namespace ermcsi
