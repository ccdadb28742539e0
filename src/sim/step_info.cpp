#include "ermcsi/sim/step_info.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ermcsi/core/checks.h"
#include "ermcsi/sim/simulator.h"

namespace ermcsi {
namespace {

Status validate_samples(const std::vector<double>& t, const std::vector<double>& y) {
  if (t.size() != y.size())
    return invalid_input(
        fmt::format("step_info: t has {} samples but y has {}", t.size(), y.size()));
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(y[k]))
      return invalid_input(fmt::format("step_info: sample {} (t = {}, y = {}) is not finite", k,
                                       format_number(t[k]), format_number(y[k])));
    if (k > 0 && !(t[k] > t[k - 1]))
      return invalid_input(fmt::format("step_info: t is not strictly increasing at sample {} "
                                       "({} after {})",
                                       k, format_number(t[k]), format_number(t[k - 1])));
  }
  return Status::Ok();
}

Status validate_step(const StepSpec& s) {
  ERMCSI_RETURN_IF_ERROR(require_finite("step.start_time", s.start_time));
  ERMCSI_RETURN_IF_ERROR(require_greater("step.end_time", s.end_time, s.start_time));
  ERMCSI_RETURN_IF_ERROR(require_finite("step.initial", s.initial));
  return require_finite("step.final", s.final);
}

// Time where the straight line through (t0, v0), (t1, v1) takes the value `level`.
double crossing(double t0, double v0, double t1, double v1, double level) {
  if (v1 == v0) return t1;
  return t0 + (level - v0) / (v1 - v0) * (t1 - t0);
}

// Index of the first sample at or after `from` where z >= level (z.size() if none).
std::size_t first_index(const std::vector<double>& z, std::size_t from, double level) {
  while (from < z.size() && z[from] < level) ++from;
  return from;
}

// The time z reaches `level` at sample k (first_index), interpolated with the sample before; the
// window's first time when it starts there.
double reach_time(const std::vector<double>& t, const std::vector<double>& z, std::size_t k,
                  double level) {
  return k == 0 ? t[0] : crossing(t[k - 1], z[k - 1], t[k], z[k], level);
}

}  // namespace

Status StepInfoOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(require_in_range("rise_high", rise_high, 0.0, 1.0, true, false));
  ERMCSI_RETURN_IF_ERROR(require_in_range("rise_low", rise_low, 0.0, rise_high, false, true));
  return require_in_range("settling_band", settling_band, 0.0, 1.0, true, true);
}

std::string to_string(StepStatus status) {
  switch (status) {
    case StepStatus::kSettled: return "settled";
    case StepStatus::kNotSettled: return "not settled";
    case StepStatus::kNotRisen: return "not risen";
    case StepStatus::kNoStep: return "no step";
    case StepStatus::kTooShort: return "too short";
  }
  return "unknown";
}

Expected<StepInfo> step_info(const std::vector<double>& t, const std::vector<double>& y,
                             const StepSpec& step, const StepInfoOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  ERMCSI_RETURN_IF_ERROR(validate_step(step));
  ERMCSI_RETURN_IF_ERROR(validate_samples(t, y));
  StepInfo info;
  info.step = step;
  const std::size_t first =
      static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), step.start_time) - t.begin());
  const std::size_t end =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), step.end_time) - t.begin());
  if (end <= first) return info;  // kTooShort, no samples
  info.steady_state_error = step.final - y[end - 1];
  if (end - first < 2) return info;
  const double delta = step.final - step.initial;
  if (delta == 0.0) {
    info.status = StepStatus::kNoStep;
    return info;
  }
  // z = 0 at the initial value, 1 at the final one, for steps up and down alike.
  std::vector<double> tw(t.begin() + static_cast<long>(first), t.begin() + static_cast<long>(end));
  std::vector<double> z(tw.size());
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = (y[first + k] - step.initial) / delta;

  const auto [zmin, zmax] = std::minmax_element(z.begin(), z.end());
  info.overshoot_percent = 100.0 * std::max(0.0, *zmax - 1.0);
  info.undershoot_percent = 100.0 * std::max(0.0, -*zmin);
  const std::size_t ipeak = static_cast<std::size_t>(
      std::max_element(z.begin(), z.end(),
                       [](double a, double b) { return std::abs(a) < std::abs(b); }) -
      z.begin());
  info.peak = y[first + ipeak];
  info.peak_time = tw[ipeak] - step.start_time;

  const std::size_t k_low = first_index(z, 0, options.rise_low);
  const std::size_t k_high = first_index(z, k_low, options.rise_high);
  if (k_high == z.size()) {
    info.status = StepStatus::kNotRisen;
    return info;
  }
  info.rise_time = reach_time(tw, z, k_high, options.rise_high) -
                   reach_time(tw, z, k_low, options.rise_low);

  // Settling: after the last sample outside the band, interpolate the re-entry into it.
  const double band = options.settling_band;
  std::size_t last_out = z.size();
  for (std::size_t k = z.size(); k-- > 0;)
    if (std::abs(z[k] - 1.0) > band) {
      last_out = k;
      break;
    }
  if (last_out == z.size() - 1) {
    info.status = StepStatus::kNotSettled;
    return info;
  }
  double t_settle = tw[0];
  if (last_out < z.size()) {
    const double e0 = z[last_out] - 1.0, e1 = z[last_out + 1] - 1.0;
    t_settle = crossing(tw[last_out], e0, tw[last_out + 1], e1, e0 > 0.0 ? band : -band);
  }
  info.settling_time = t_settle - step.start_time;
  info.status = StepStatus::kSettled;
  return info;
}

StepInfoSummary summarize_steps(const std::vector<StepInfo>& steps) {
  StepInfoSummary s;
  bool all_risen = true, all_settled = true;
  double rise = 0.0, settle = 0.0;
  for (const StepInfo& i : steps) {
    if (i.status == StepStatus::kNoStep || i.status == StepStatus::kTooShort) continue;
    ++s.steps;
    s.max_overshoot_percent = std::max(s.max_overshoot_percent, i.overshoot_percent);
    s.max_undershoot_percent = std::max(s.max_undershoot_percent, i.undershoot_percent);
    s.max_abs_steady_state_error =
        std::max(s.max_abs_steady_state_error, std::abs(i.steady_state_error));
    if (i.rise_time) {
      ++s.risen;
      rise = std::max(rise, *i.rise_time);
    } else {
      all_risen = false;
    }
    if (i.settling_time) {
      ++s.settled;
      settle = std::max(settle, *i.settling_time);
    } else {
      all_settled = false;
    }
  }
  if (s.steps > 0 && all_risen) s.max_rise_time = rise;
  if (s.steps > 0 && all_settled) s.max_settling_time = settle;
  return s;
}

std::vector<StepSpec> reference_steps(const JointReference& reference, double y0,
                                      double duration) {
  // (start, initial, final) of every step; windows are filled in at the end.
  std::vector<StepSpec> steps;
  const auto add = [&steps](double at, double from, double to) {
    if (from != to) steps.push_back(StepSpec{at, at, from, to});
  };
  // An initial mismatch below 1e-9 rad is rounding, not a command.
  const double r0 = reference.value(0.0);
  if (std::abs(r0 - y0) > 1e-9) add(0.0, y0, r0);
  if (reference.kind == SignalKind::kSquare || reference.kind == SignalKind::kStep) {
    ReferenceSignal single;
    single.joints = {reference};
    double previous = 0.0;
    for (double at : single.breakpoints(0.0, duration)) {
      // Piecewise constant: the value halfway to the previous jump is the one just before.
      add(at, reference.value(0.5 * (previous + at)), reference.value(at));
      previous = at;
    }
  } else if (reference.kind == SignalKind::kQuintic) {
    const std::vector<double>& tk = reference.waypoint_times;
    const std::vector<double>& qk = reference.waypoint_values;
    for (std::size_t k = 0; k + 1 < tk.size(); ++k)
      if (tk[k] < duration) add(tk[k], qk[k], qk[k + 1]);
  }
  for (std::size_t k = 0; k < steps.size(); ++k)
    steps[k].end_time = k + 1 < steps.size() ? steps[k + 1].start_time : duration;
  // A step at t = 0 followed by a jump at t = 0 (not possible: breakpoints are in (0, duration))
  // or coinciding waypoints would leave an empty window; drop such steps.
  steps.erase(std::remove_if(steps.begin(), steps.end(),
                             [](const StepSpec& s) { return !(s.end_time > s.start_time); }),
              steps.end());
  return steps;
}

Expected<std::vector<JointStepResponse>> trajectory_step_response(
    const Trajectory& trajectory, const ReferenceSignal& reference,
    const StepInfoOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  if (trajectory.t.empty() || trajectory.theta.size() != trajectory.t.size())
    return invalid_input("step response: the trajectory is empty (record_trajectory off?)");
  const int m = static_cast<int>(trajectory.theta.front().size());
  if (static_cast<int>(reference.joints.size()) != m)
    return invalid_input(fmt::format("step response: the reference has {} joints, the "
                                     "trajectory {}",
                                     reference.joints.size(), m));
  std::vector<JointStepResponse> out(static_cast<std::size_t>(m));
  std::vector<double> y(trajectory.t.size());
  for (int i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < y.size(); ++k) y[k] = trajectory.theta[k](i);
    JointStepResponse& joint = out[static_cast<std::size_t>(i)];
    const auto& ref = reference.joints[static_cast<std::size_t>(i)];
    for (const StepSpec& s : reference_steps(ref, y.front(), trajectory.t.back())) {
      auto info = step_info(trajectory.t, y, s, options);
      if (!info) return info.error();
      joint.steps.push_back(std::move(*info));
    }
    joint.summary = summarize_steps(joint.steps);
  }
  return out;
}

}  // namespace ermcsi
