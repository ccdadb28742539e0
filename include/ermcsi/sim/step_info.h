// Step-response characteristics of sampled data, as MATLAB's stepinfo(y, t, yfinal, yinit)
// defines them: rise time 10–90 %, settling time to a 2 % band, overshoot and undershoot in per
// cent of the step, peak and peak time; plus the steady-state error at the end of the window.
// Measured per reference step of a joint (square edges, step instants, quintic moves) and
// summarised per joint, for `ermcsi-tune simulate --json` and for tuning requirements.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/sim/reference.h"

namespace ermcsi {

struct Trajectory;

/// Thresholds, as fractions of the step size |final − initial| (MATLAB's RiseTimeLimits and
/// SettlingTimeThreshold; the defaults are MATLAB's).
struct StepInfoOptions {
  double rise_low = 0.1;        ///< start of the rise, [0, rise_high)
  double rise_high = 0.9;       ///< end of the rise, (rise_low, 1]
  double settling_band = 0.02;  ///< settled when |y − final| <= band · |final − initial|, (0, 1)

  Status Validate() const;
};

/// One step: r jumps (or starts to move) from `initial` to `final` at `start_time` and the
/// response is judged on [start_time, end_time].
struct StepSpec {
  double start_time = 0.0;  ///< s, finite
  double end_time = 0.0;    ///< s, > start_time (the next step's start, or the end of the data)
  double initial = 0.0;     ///< value before the step (MATLAB's yinit), finite
  double final = 1.0;       ///< commanded value after it (MATLAB's yfinal), finite
};

/// What could be measured.
enum class StepStatus {
  kSettled,     ///< every field defined
  kNotSettled,  ///< rose past rise_high but the last sample is outside the settling band
  kNotRisen,    ///< never reached rise_high (rise and settling time undefined)
  kNoStep,      ///< final == initial: nothing to measure (only steady_state_error is defined)
  kTooShort,    ///< fewer than two samples in the window (only steady_state_error if one)
};
std::string to_string(StepStatus status);  ///< "settled", "not settled", "not risen", ...

/// Characteristics of one step. Times are measured from StepSpec::start_time (MATLAB measures
/// from t(1); the same when the data starts at the step). Undefined quantities are nullopt,
/// never NaN. Crossing times are linearly interpolated between samples (as MATLAB does);
/// overshoot, undershoot and the peak are taken on the samples.
struct StepInfo {
  StepSpec step;
  StepStatus status = StepStatus::kTooShort;
  /// Time from the first reach of rise_low to the first reach of rise_high of the way from
  /// initial to final, s.
  std::optional<double> rise_time;
  /// Time after which |y − final| stays within settling_band · |final − initial|, s.
  std::optional<double> settling_time;
  /// 100 · max(0, max z − 1), z = (y − initial)/(final − initial): beyond final, % of the step.
  double overshoot_percent = 0.0;
  /// 100 · max(0, −min z): the wrong way first (non-minimum phase), % of the step.
  double undershoot_percent = 0.0;
  /// y at the sample with the largest |y − initial| (MATLAB's Peak for yinit = 0), rad; and its
  /// time from start_time, s.
  double peak = 0.0;
  double peak_time = 0.0;
  /// final − y at the last sample of the window (e = r − y), rad. 0 without samples.
  double steady_state_error = 0.0;
};

/// The characteristics of the response (t, y) to `step`. t: s, finite, strictly increasing; y:
/// finite, the same length. Samples outside [step.start_time, step.end_time] are ignored.
/// Errors (kInvalidInput): size mismatch, non-finite or non-increasing t, non-finite y or step
/// fields, end_time <= start_time, invalid options.
Expected<StepInfo> step_info(const std::vector<double>& t, const std::vector<double>& y,
                             const StepSpec& step, const StepInfoOptions& options = {});

/// The worst case over a joint's steps (those with status kNoStep / kTooShort are not counted).
struct StepInfoSummary {
  int steps = 0;    ///< steps measured
  int risen = 0;    ///< steps that reached rise_high
  int settled = 0;  ///< steps that settled
  /// Largest rise / settling time; nullopt when a step did not rise / settle, or no steps.
  std::optional<double> max_rise_time, max_settling_time;
  double max_overshoot_percent = 0.0, max_undershoot_percent = 0.0;
  double max_abs_steady_state_error = 0.0;  ///< rad
};
StepInfoSummary summarize_steps(const std::vector<StepInfo>& steps);

/// The steps of one joint's reference over [0, duration], in time order, each window ending at
/// the next step's start (or at `duration`):
///   - at t = 0 when r(0) differs from the initial angle `y0` (from y0 to r(0));
///   - square and step kinds: at every jump in (0, duration), from the value before to after;
///   - quintic: at the start t_k of every move q_k → q_{k+1} with q_k ≠ q_{k+1} (the rise time
///     then includes the move's own duration t_{k+1} − t_k, as a step response to that command);
///   - sine, constant and table references have no further steps.
/// Assumes `reference.Validate()` succeeded; duration > 0.
std::vector<StepSpec> reference_steps(const JointReference& reference, double y0,
                                      double duration);

/// One joint's steps and their summary.
struct JointStepResponse {
  std::vector<StepInfo> steps;
  StepInfoSummary summary;
};

/// θ_i of `trajectory` against the steps of r_i (reference_steps with y0 = θ_i(0)), for every
/// joint. Errors: an empty trajectory, a reference with another number of joints.
Expected<std::vector<JointStepResponse>> trajectory_step_response(
    const Trajectory& trajectory, const ReferenceSignal& reference,
    const StepInfoOptions& options = {});

}  // namespace ermcsi
