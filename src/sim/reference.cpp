#include "ermcsi/sim/reference.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ermcsi/core/checks.h"

namespace ermcsi {

Expected<SignalKind> parse_signal_kind(const std::string& text, const std::string& field) {
  if (text == "square") return SignalKind::kSquare;
  if (text == "step") return SignalKind::kStep;
  if (text == "sine") return SignalKind::kSine;
  if (text == "constant") return SignalKind::kConstant;
  return invalid_input(fmt::format(
      "{}: unknown signal '{}' (allowed: square, step, sine, constant)", field, text));
}

std::string to_string(SignalKind kind) {
  switch (kind) {
    case SignalKind::kSquare: return "square";
    case SignalKind::kStep: return "step";
    case SignalKind::kSine: return "sine";
    case SignalKind::kConstant: return "constant";
  }
  return "?";
}

Status JointReference::Validate(const std::string& field) const {
  ERMCSI_RETURN_IF_ERROR(require_in_range(field + ".amplitude", amplitude, -1e6, 1e6));
  ERMCSI_RETURN_IF_ERROR(require_in_range(field + ".offset", offset, -1e6, 1e6));
  ERMCSI_RETURN_IF_ERROR(require_greater(field + ".period", period, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_in_range(field + ".delay", delay, 0.0, 1e9));
  ERMCSI_RETURN_IF_ERROR(require_in_range(field + ".duty", duty, 0.0, 1.0, true, true));
  return Status::Ok();
}

ReferenceSignal ReferenceSignal::paper() {
  ReferenceSignal r;
  JointReference j;  // 2 s period, 0.5 rad amplitude about 0.5 rad: r1 = 1 on [0, 1), 0 on [1, 2)
  r.joints = {j, j};
  r.joints[1].delay = 0.5;  // π/2 phase lag
  return r;
}

Status ReferenceSignal::Validate(int dof) const {
  if (static_cast<int>(joints.size()) != dof)
    return invalid_input(fmt::format("reference: has {} joints, expected {} (one per joint)",
                                     joints.size(), dof));
  for (size_t i = 0; i < joints.size(); ++i)
    ERMCSI_RETURN_IF_ERROR(joints[i].Validate(fmt::format("reference[{}]", i + 1)));
  return Status::Ok();
}

double ReferenceSignal::value(int joint, double t) const {
  const JointReference& j = joints[static_cast<size_t>(joint)];
  const double tp = t - j.delay;
  switch (j.kind) {
    case SignalKind::kConstant: return j.offset;
    case SignalKind::kStep: return tp < 0.0 ? j.offset : j.offset + j.amplitude;
    case SignalKind::kSine:
      return tp < 0.0 ? j.offset : j.offset + j.amplitude * std::sin(2.0 * M_PI * tp / j.period);
    case SignalKind::kSquare: {
      if (tp < 0.0) return j.offset - j.amplitude;
      // Count whole periods with floor so that breakpoints computed as k·period agree exactly.
      const double k = std::floor(tp / j.period);
      const double phase = tp - k * j.period;
      return phase < j.duty * j.period ? j.offset + j.amplitude : j.offset - j.amplitude;
    }
  }
  return 0.0;
}

void ReferenceSignal::evaluate(double t, double* r) const {
  for (size_t i = 0; i < joints.size(); ++i) r[i] = value(static_cast<int>(i), t);
}

std::vector<double> ReferenceSignal::breakpoints(double t0, double t1) const {
  std::vector<double> out;
  for (const JointReference& j : joints) {
    if (j.kind == SignalKind::kConstant) continue;
    if (j.kind == SignalKind::kStep || j.kind == SignalKind::kSine) {
      if (j.kind == SignalKind::kStep && j.delay > t0 && j.delay < t1) out.push_back(j.delay);
      continue;
    }
    // Square: rising edge at delay + k·period (and at delay itself when the signal starts low),
    // falling edge at delay + (k + duty)·period.
    const double kmax = std::ceil((t1 - j.delay) / j.period) + 1.0;
    for (double k = 0.0; k <= kmax; k += 1.0) {
      const double rise = j.delay + k * j.period;
      const double fall = j.delay + (k + j.duty) * j.period;
      if (rise > t0 && rise < t1) out.push_back(rise);
      if (fall > t0 && fall < t1) out.push_back(fall);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace ermcsi
