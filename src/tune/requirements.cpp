#include "ermcsi/tune/requirements.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "ermcsi/core/checks.h"

namespace ermcsi {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

struct KindName {
  RequirementKind kind;
  const char* name;
  const char* unit;
};
constexpr KindName kKinds[] = {
    {RequirementKind::kSink, "sink", "rad"},
    {RequirementKind::kPeakTorque, "peak_torque", "N m"},
    {RequirementKind::kSaturatedFraction, "saturated_fraction", ""},
    {RequirementKind::kWindup, "windup", "‖K_F‖_F/s"},
    {RequirementKind::kMaxError, "max_error", "rad"},
    {RequirementKind::kOvershoot, "overshoot", "%"},
    {RequirementKind::kSettlingTime, "settling_time", "s"},
};

bool has_joint(RequirementKind k) {
  return k != RequirementKind::kSink && k != RequirementKind::kWindup;
}

std::string with_unit(double v, RequirementKind k) {
  const std::string u = requirement_unit(k);
  return u.empty() ? format_number(v) : format_number(v) + " " + u;
}
}  // namespace

Expected<RequirementKind> parse_requirement_kind(const std::string& text, const std::string& field) {
  std::string allowed;
  for (const auto& k : kKinds) {
    if (text == k.name) return k.kind;
    allowed += (allowed.empty() ? "" : ", ") + std::string(k.name);
  }
  return invalid_input(
      fmt::format("{}: value '{}' is not one of the allowed values {}", field, text, allowed));
}

std::string to_string(RequirementKind kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k.name;
  return "?";
}

std::string requirement_unit(RequirementKind kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k.unit;
  return "";
}

bool requirement_needs_steps(RequirementKind kind) {
  return kind == RequirementKind::kOvershoot || kind == RequirementKind::kSettlingTime;
}

std::string Requirement::describe() const {
  std::string s = to_string(kind);
  if (has_joint(kind) && joint > 0) s += fmt::format("[{}]", joint);
  if (kind == RequirementKind::kSettlingTime)
    s += fmt::format(" ({} % band)", format_number(100.0 * settling_band));
  if (bound) {
    s += " <= " + with_unit(*bound, kind);
  } else {
    s += " <= reference";
    if (floor > 0) s += " (floor " + with_unit(floor, kind) + ")";
    if (slack > 0) s += " + " + with_unit(slack, kind);
  }
  if (!scenario.empty()) s += " on " + scenario;
  return s;
}

Status Requirement::Validate(int dof, const std::vector<std::string>& scenarios,
                             const std::string& field) const {
  if (has_joint(kind)) {
    ERMCSI_RETURN_IF_ERROR(require_int_in_range(field + ".joint", joint, 0, dof));
  } else if (joint != 0 && joint != 1) {
    return invalid_input(fmt::format("{}.joint: value {} is outside the allowed range [0, 1] "
                                     "({} is a single quantity of the run)",
                                     field, joint, to_string(kind)));
  }
  if (bound) ERMCSI_RETURN_IF_ERROR(require_in_range(field + ".bound", *bound, 0.0, kInf, false, true));
  ERMCSI_RETURN_IF_ERROR(require_in_range(field + ".floor", floor, 0.0, kInf, false, true));
  ERMCSI_RETURN_IF_ERROR(require_in_range(field + ".slack", slack, 0.0, kInf, false, true));
  ERMCSI_RETURN_IF_ERROR(
      require_in_range(field + ".settling_band", settling_band, 0.0, 0.5, true, false));
  if (!scenario.empty() &&
      std::find(scenarios.begin(), scenarios.end(), scenario) == scenarios.end()) {
    std::string list;
    for (const auto& s : scenarios) list += (list.empty() ? "" : ", ") + s;
    return invalid_input(fmt::format("{}.scenario: '{}' is not a tuning scenario (allowed: {})",
                                     field, scenario, list));
  }
  return Status::Ok();
}

double requirement_value(RequirementKind kind, int joint, const Metrics& m,
                         const std::vector<StepEnvelope>* steps) {
  const std::size_t j = static_cast<std::size_t>(joint);
  const auto at = [&](const std::vector<double>& v) { return j < v.size() ? v[j] : 0.0; };
  switch (kind) {
    case RequirementKind::kSink: return m.max_sink_theta1;
    case RequirementKind::kPeakTorque: return at(m.peak_applied_torque);
    case RequirementKind::kSaturatedFraction: return at(m.saturated_fraction);
    case RequirementKind::kWindup: return std::max(0.0, m.kf_norm_slope_last_third);  // growth
    case RequirementKind::kMaxError: return at(m.max_abs_error);
    case RequirementKind::kOvershoot:
      return steps && j < steps->size() ? (*steps)[j].overshoot_percent : 0.0;
    case RequirementKind::kSettlingTime:
      return steps && j < steps->size() ? (*steps)[j].settling_time : 0.0;
  }
  return 0.0;
}

std::vector<RequirementCheck> check_requirement(const Requirement& req, const Metrics& m,
                                                const Metrics& ref,
                                                const std::vector<StepEnvelope>* steps,
                                                const std::vector<StepEnvelope>* ref_steps) {
  std::vector<int> joints;
  if (!has_joint(req.kind)) joints = {0};
  else if (req.joint > 0) joints = {req.joint - 1};
  else
    for (int j = 0; j < static_cast<int>(m.iae.size()); ++j) joints.push_back(j);
  std::vector<RequirementCheck> out;
  for (const int j : joints) {
    RequirementCheck c;
    c.requirement = req.describe();
    c.joint = has_joint(req.kind) ? j + 1 : 0;
    c.value = requirement_value(req.kind, j, m, steps);
    c.bound = req.bound ? *req.bound
                        : std::max(requirement_value(req.kind, j, ref, ref_steps), req.floor) +
                              req.slack;
    c.margin = c.bound - c.value;
    out.push_back(c);
  }
  return out;
}

double total_violation(const std::vector<RequirementCheck>& checks) {
  double v = 0.0;
  for (const auto& c : checks)
    if (!c.met()) v += -c.margin / std::max(std::abs(c.bound), 1e-3);
  return v;
}

Expected<Requirement> parse_requirement(const std::string& text, const std::string& field) {
  std::string t;
  for (char c : text)
    if (c != ' ') t += c;
  const std::string usage = "KIND[J]<=BOUND, e.g. peak_torque[2]<=20 or sink<=reference";
  Requirement r;
  std::string head = t, rhs;
  if (const auto le = t.find("<="); le != std::string::npos) {
    head = t.substr(0, le);
    rhs = t.substr(le + 2);
    if (rhs.empty()) return invalid_input(fmt::format("{}: '{}' has no bound after '<=' ({})", field, text, usage));
  }
  std::string kind = head;
  if (const auto br = head.find('['); br != std::string::npos) {
    kind = head.substr(0, br);
    const std::string j = head.substr(br + 1);
    if (j.size() < 2 || j.back() != ']' ||
        !std::all_of(j.begin(), j.end() - 1, [](char c) { return c >= '0' && c <= '9'; }) ||
        j.size() > 4)
      return invalid_input(fmt::format("{}: '{}' has a malformed joint ({})", field, text, usage));
    r.joint = std::stoi(j.substr(0, j.size() - 1));
  }
  auto k = parse_requirement_kind(kind, field);
  if (!k) return k.error();
  r.kind = *k;
  if (!rhs.empty() && rhs != "reference") {
    char* end = nullptr;
    const double v = std::strtod(rhs.c_str(), &end);
    if (end == rhs.c_str() || *end != '\0' || !std::isfinite(v) || v < 0)
      return invalid_input(fmt::format(
          "{}: bound '{}' of '{}' is not a number in [0, inf) or 'reference'", field, rhs, text));
    r.bound = v;
  }
  if (r.kind == RequirementKind::kSink && !r.bound) r.floor = 0.005;
  return r;
}

std::vector<Requirement> default_requirements() {
  Requirement sink;
  sink.kind = RequirementKind::kSink;
  sink.floor = 0.005;
  return {sink};
}

}  // namespace ermcsi
