// What the optimisers minimise, independent of robots: a candidate (physical parameter vector)
// is first pre-checked (stability conditions: a violating candidate is rejected before any
// simulation), then split into independent tasks (scenarios and variants) that may run on
// several threads, then combined in task order into a cost and a residual vector (for the
// least-squares refinement). Combining in a fixed order is what makes N threads give the same
// bits as one.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace ermcsi {

enum class EvalStatus {
  kOk,          ///< evaluated; cost and residuals are finite
  kRejected,    ///< violated a constraint of the pre-check; never evaluated
  kInfeasible,  ///< evaluated, but a task failed (e.g. the simulation diverged)
};
std::string to_string(EvalStatus status);

/// The result of one task (one scenario variant) of one candidate.
struct TaskOutcome {
  bool ok = true;               ///< false: the task failed; the candidate is infeasible
  std::string failure;          ///< why, when !ok
  std::vector<double> values;   ///< numbers the objective combines (e.g. metrics)
  std::vector<double> residuals;  ///< this task's part of the residual vector
  /// How far the task is from meeting the requirements (0 = met; see total_violation in
  /// requirements.h) and the first violated one, for the candidate's reason.
  double violation = 0.0;
  std::string violated;
};

/// The evaluation of one candidate.
struct Evaluation {
  EvalStatus status = EvalStatus::kOk;
  double cost = std::numeric_limits<double>::infinity();  ///< finite iff status == kOk
  std::vector<double> residuals;  ///< for the refinement; may be empty
  std::string reason;             ///< why rejected / infeasible
  /// > 0: evaluated, but it violates requirements by this much (status kInfeasible); the
  /// optimiser ranks such candidates by it and reports the closest when none is feasible.
  /// 0 otherwise (met, or failed before the requirements could be checked).
  double violation = 0.0;
};

/// A tuning objective. evaluate_task must be safe to call concurrently for different tasks of
/// the same candidate (it is const and must not share mutable state).
class Objective {
 public:
  virtual ~Objective() = default;

  /// Empty string if `x` may be evaluated, otherwise the violated condition (the candidate is
  /// then rejected and counted, never evaluated). Called on the optimiser's thread.
  virtual std::string precheck(const std::vector<double>& x) const {
    (void)x;
    return {};
  }
  /// Number of independent tasks per candidate, >= 1.
  virtual int num_tasks() const = 0;
  /// The order in which the tasks should start (a permutation of 0 … num_tasks() − 1, most
  /// expensive first); empty = index order. Only the schedule depends on it, never a result.
  virtual const std::vector<int>& task_order() const {
    static const std::vector<int> none;
    return none;
  }
  /// Runs task `task` (0-based) for candidate `x`. Exceptions are caught by the caller and turn
  /// the candidate infeasible.
  virtual TaskOutcome evaluate_task(const std::vector<double>& x, int task) const = 0;
  /// Combines the outcomes (in task order; all ok) into cost and residuals.
  virtual Evaluation combine(const std::vector<double>& x,
                             const std::vector<TaskOutcome>& tasks) const = 0;
};

}  // namespace ermcsi
