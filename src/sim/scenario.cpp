#include "ermcsi/sim/scenario.h"

#include <fmt/format.h>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"

namespace ermcsi {

Status Scenario::Validate() const {
  ERMCSI_RETURN_IF_ERROR(arm.Validate());
  const int m = dof();
  if (static_cast<int>(torque_limits.size()) != m)
    return invalid_input(fmt::format("torque_limits: has {} values, expected {} (one per joint)",
                                     torque_limits.size(), m));
  for (size_t i = 0; i < torque_limits.size(); ++i)
    ERMCSI_RETURN_IF_ERROR(
        require_greater(fmt::format("torque_limits[{}]", i + 1), torque_limits[i], 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("settling_time", settling_time, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("zeta", zeta, 0.0));
  if (std::isfinite(duration) && duration > limits::kMaxDuration)
    return invalid_input(fmt::format("duration: value {} s is outside the allowed range (0, {}]{}",
                                     format_number(duration), format_number(limits::kMaxDuration),
                                     limits::raise_hint("kMaxDuration")));
  ERMCSI_RETURN_IF_ERROR(require_in_range("duration", duration, 0.0, limits::kMaxDuration, true));
  ERMCSI_RETURN_IF_ERROR(reference.Validate(m));
  ERMCSI_RETURN_IF_ERROR(noise.Validate());
  const auto check_initial = [m](const char* name, const std::vector<double>& v) -> Status {
    if (v.empty()) return Status::Ok();
    if (static_cast<int>(v.size()) != m)
      return invalid_input(fmt::format("{}: has {} values, expected {} (one per joint)", name,
                                       v.size(), m));
    for (size_t i = 0; i < v.size(); ++i)
      ERMCSI_RETURN_IF_ERROR(require_in_range(fmt::format("{}[{}]", name, i + 1), v[i], -1e3, 1e3));
    return Status::Ok();
  };
  ERMCSI_RETURN_IF_ERROR(check_initial("initial_theta", initial_theta));
  ERMCSI_RETURN_IF_ERROR(check_initial("initial_dtheta", initial_dtheta));
  return Status::Ok();
}

std::vector<std::string> builtin_scenario_names() {
  return {"paper-normal", "paper-strict", "paper-strict-slow", "paper-noise", "paper-windup"};
}

Expected<Scenario> builtin_scenario(const std::string& name, const std::string& field) {
  Scenario s;
  s.name = name;
  if (name == "paper-normal") return s;
  if (name == "paper-strict" || name == "paper-strict-slow") {
    s.torque_limits = {20.0, 7.3};
    if (name == "paper-strict-slow") s.settling_time = 0.35;
    return s;
  }
  if (name == "paper-noise" || name == "paper-windup") {
    s.noise.velocity = true;  // hold 10 ms, σ = 2/3 rad/s, clip ±2 rad/s (the defaults)
    if (name == "paper-windup") s.duration = 60.0;
    return s;
  }
  std::string names;
  for (const std::string& n : builtin_scenario_names()) names += (names.empty() ? "" : ", ") + n;
  return invalid_input(fmt::format("{}: unknown scenario '{}' (allowed: {})", field, name, names));
}

}  // namespace ermcsi
