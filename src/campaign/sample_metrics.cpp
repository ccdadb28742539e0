#include "ermcsi/campaign/sample_metrics.h"

#include <algorithm>
#include <cmath>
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
      "kf_norm_max", "kf_norm_slope", "rise_time", "settling_time", "overshoot",
      "steady_state_error"};
  return names;
}

const std::vector<std::string>& sample_metric_units() {
  // K_F's entries have mixed units (N m/(rad s) against the integrated error, N m/rad against
  // its integrated rate, and so on for higher model orders; eqs. (8)-(9)), so ‖K_F‖_F has no
  // single SI unit: kf_norm_max gets none ("") and its slope is in ‖K_F‖_F per second, not 1/s.
  static const std::vector<std::string> units = {
      "rad s", "rad^2 s", "rad s^2", "rad", "rad", "N m", "N m", "", "N^2 m^2 s", "s", "",
      "‖K_F‖_F/s", "s", "s", "%", "rad"};
  return units;
}

int sample_metric_index(const std::string& name) {
  const auto& n = sample_metric_names();
  const auto it = std::find(n.begin(), n.end(), name);
  return it == n.end() ? -1 : static_cast<int>(it - n.begin());
}

bool step_metrics_apply(const ClosedLoopSpec& loop) {
  const Scenario& sc = loop.scenario;
  for (size_t i = 0; i < sc.reference.joints.size(); ++i) {
    const double y0 = i < sc.initial_theta.size() ? sc.initial_theta[i] : 0.0;
    if (!reference_steps(sc.reference.joints[i], y0, sc.duration).empty()) return true;
  }
  return false;
}

bool sample_metric_applies(int index, const ClosedLoopSpec& loop) {
  const ControllerKind kind = loop.controller.kind;
  if (index >= sample_metric_index("rise_time")) return step_metrics_apply(loop);
  const bool gains = kind != ControllerKind::kPid && kind != ControllerKind::kOff;
  return gains || index < sample_metric_index("kf_norm_max");
}

namespace {

// Worst case over the measured steps of every joint; a step that did not rise or settle counts
// as its window (see sample_metric_names()).
std::vector<double> step_metrics(const std::vector<JointStepResponse>* joints) {
  std::vector<double> v(4, 0.0);
  if (!joints) return v;
  for (const JointStepResponse& j : *joints)
    for (const StepInfo& s : j.steps) {
      if (s.status == StepStatus::kNoStep || s.status == StepStatus::kTooShort) continue;
      const double window = s.step.end_time - s.step.start_time;
      v[0] = std::max(v[0], s.rise_time.value_or(window));
      v[1] = std::max(v[1], s.settling_time.value_or(window));
      v[2] = std::max(v[2], s.overshoot_percent);
      v[3] = std::max(v[3], std::abs(s.steady_state_error));
    }
  return v;
}

}  // namespace

std::vector<double> sample_metrics(const Metrics& m, const std::vector<JointStepResponse>* steps) {
  std::vector<double> v = {sum(m.iae),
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
  for (double x : step_metrics(steps)) v.push_back(x);
  return v;
}

}  // namespace ermcsi
