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
};

/// The evaluation of one candidate.
struct Evaluation {
  EvalStatus status = EvalStatus::kOk;
  double cost = std::numeric_limits<double>::infinity();  ///< finite iff status == kOk
  std::vector<double> residuals;  ///< for the refinement; may be empty
  std::string reason;             ///< why rejected / infeasible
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
  /// Runs task `task` (0-based) for candidate `x`. Exceptions are caught by the caller and turn
  /// the candidate infeasible.
  virtual TaskOutcome evaluate_task(const std::vector<double>& x, int task) const = 0;
  /// Combines the outcomes (in task order; all ok) into cost and residuals.
  virtual Evaluation combine(const std::vector<double>& x,
                             const std::vector<TaskOutcome>& tasks) const = 0;
};

}  // namespace ermcsi
