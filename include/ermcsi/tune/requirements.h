// Requirements of a tuning problem: bounds on simulated metrics that every candidate must meet on
// every tuning variant, in the spirit of Simulink Design Optimization's requirement blocks. A
// candidate that violates one is infeasible (never merely penalised): the optimiser keeps only
// feasible points as its best (optimizer.h), and the report lists each requirement as met or
// violated with its margin.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/sim/metrics.h"

namespace ermcsi {

enum class RequirementKind {
  kSink,               ///< largest θ_1 sink while r_1 = 0 (Figs. 6–8), rad; joint 1 only
  kPeakTorque,         ///< max |sat(u_i)|, N m
  kSaturatedFraction,  ///< time with |u_i| >= u_Li over the run length, [0, 1]
  kWindup,             ///< growth max(0, slope) of ‖K_F‖_F over the last third (Fig. 9), 1/s
  kMaxError,           ///< max |θ̄_i − θ_i|, rad: the envelope of the model-following error
  kOvershoot,          ///< largest overshoot of θ_i over its reference steps, % of the step
  kSettlingTime,       ///< largest time for θ_i to stay within the band of its reference steps, s
};

/// "sink" | "peak_torque" | "saturated_fraction" | "windup" | "max_error" | "overshoot" |
/// "settling_time"; the error names `field` and the allowed words.
Expected<RequirementKind> parse_requirement_kind(const std::string& text, const std::string& field);
std::string to_string(RequirementKind kind);
/// The metric's unit for messages ("rad", "N m", "", "%", "s", "‖K_F‖_F/s").
std::string requirement_unit(RequirementKind kind);
/// Whether the kind is read off a reference step (needs the step-response characteristics).
bool requirement_needs_steps(RequirementKind kind);

/// value <= bound on every variant (of `scenario`, or of every scenario when it is empty).
struct Requirement {
  RequirementKind kind = RequirementKind::kSink;
  /// 1-based joint, [1, dof]; 0 = every joint (each joint is then checked on its own). kSink and
  /// kWindup have no joint (0 or 1 only).
  int joint = 0;
  /// Absolute bound in the metric's unit, [0, inf). Unset: "no worse than the reference
  /// controller at its paper parameters on the same variant" (TuningProblem::
  /// reference_controller, the paper's type 1 by default), i.e. bound = max(reference value,
  /// floor) + slack.
  std::optional<double> bound;
  double floor = 0.0;  ///< unit of the metric, [0, inf); relative bounds only
  double slack = 0.0;  ///< unit of the metric, [0, inf); relative bounds only
  /// Band of kSettlingTime as a fraction of the step, (0, 0.5] (2 % as MATLAB's stepinfo).
  double settling_band = 0.02;
  std::string scenario;  ///< restricts the requirement to one tuning scenario; empty = all

  /// "sink <= reference (floor 0.005 rad)", "peak_torque[2] <= 20 N m".
  std::string describe() const;
  /// `dof` is the robot's joint count; `scenarios` the tuning scenario names; `field` prefixes
  /// messages ("requirements[2]").
  Status Validate(int dof, const std::vector<std::string>& scenarios, const std::string& field) const;
};

/// Step-response characteristics of one joint, summarised over its reference steps (worst).
struct StepEnvelope {
  double overshoot_percent = 0.0;  ///< largest overshoot, % of the step
  double settling_time = 0.0;      ///< largest settling time to the band, s
};

/// One requirement checked on one variant and joint.
struct RequirementCheck {
  std::string requirement;  ///< Requirement::describe()
  int joint = 0;            ///< 1-based; 0 for joint-less kinds
  double value = 0.0, bound = 0.0;
  /// bound − value, in the metric's unit: > 0 met with that much to spare, < 0 violated.
  double margin = 0.0;
  bool met() const { return margin >= 0.0; }
};

/// The value of `kind` for `joint` (0-based) in `m` (`steps` for the step kinds, may be null).
double requirement_value(RequirementKind kind, int joint, const Metrics& m,
                         const std::vector<StepEnvelope>* steps);

/// Checks `req` on one variant: `m` of the candidate, `ref` of the reference controller.
std::vector<RequirementCheck> check_requirement(const Requirement& req, const Metrics& m,
                                                const Metrics& ref,
                                                const std::vector<StepEnvelope>* steps,
                                                const std::vector<StepEnvelope>* ref_steps);

/// Sum over violated checks of −margin / max(|bound|, scale floor): 0 when all are met. It
/// orders infeasible candidates by how far they are from feasibility.
double total_violation(const std::vector<RequirementCheck>& checks);

/// Parses "KIND", "KIND[J]", "KIND<=BOUND", "KIND[J]<=BOUND" or "KIND<=reference" (spaces
/// ignored), e.g. "peak_torque[2]<=20", "sink<=reference": a bound in the metric's unit, or
/// no worse than the reference (the default without "<="). Errors name `field`.
Expected<Requirement> parse_requirement(const std::string& text, const std::string& field);

/// The default requirement set: the θ_1 sink no worse than the paper's parameters on every
/// variant, with a floor of 5 mrad (0.3°) where they do not sink at all.
std::vector<Requirement> default_requirements();

}  // namespace ermcsi
