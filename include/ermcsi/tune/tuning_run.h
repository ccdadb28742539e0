// `ermcsi-tune run` as a library call: tune the problem's controller (optimize() over a
// TuningObjective), optionally tune the PID baseline with the same scenarios, budget and cost,
// then evaluate paper / tuned / tuned-PID parameters on the tuning set and on held-out
// validation scenarios, record step responses and the OSP verdicts of the tuned filters.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ermcsi/tune/optimizer.h"
#include "ermcsi/tune/parameter_profile.h"
#include "ermcsi/tune/tuning_problem.h"
#include "ermcsi/verify/passivity.h"

namespace ermcsi {

struct TuningRunOptions {
  OptimizerOptions optimizer;
  /// Also tune a per-joint PID (3m gains) with the same scenarios, budget, cost and
  /// requirements (the paper's "best tuned PID"). Ignored when the problem's controller is
  /// PID. With 2 threads or more it is tuned at the same time as the main controller, both
  /// sharing the threads (same results as one after the other).
  bool pid_baseline = true;
  /// Held-out scenarios (full length, unseen seeds and payloads) every result is shown on.
  std::vector<TuningScenario> validation = default_validation();
  /// Scenarios whose step responses are plotted (full length).
  std::vector<std::string> step_scenarios = {"paper-normal", "paper-strict"};
  /// Profiles: step of the line search along each free parameter from the tuned point, in
  /// unit-box coordinates (0.1 = 10 % of a parameter's log or linear range), [0, 0.5]; 0 = no
  /// profiles.
  double profile_step = 0.1;
  /// Profiles: the range of a parameter is where J stays within this fraction of the tuned J
  /// with every requirement met, (0, 1].
  double profile_tolerance = 0.005;
  /// Profiles: at most this many steps in each direction, [1, 100].
  int profile_max_steps = 10;

  static std::vector<TuningScenario> default_validation();
  Status Validate() const;
};

/// One tuned controller and its evidence.
struct TunedController {
  ControllerKind kind = ControllerKind::kType1;
  std::vector<ParameterSpec> parameters;
  ControllerSpec paper_spec, tuned_spec;
  OptimizationResult optimization;
  double paper_cost = 0, tuned_cost = 0;  ///< J on the tuning set
  std::vector<VariantOutcome> paper_outcomes, tuned_outcomes;  ///< per tuning task
  StabilityVerdict paper_stability, tuned_stability;
  std::optional<FilterVerdict> gp_verdict, kf_verdict;  ///< of the tuned filters
  std::vector<ParameterProfile> profiles;  ///< one per free parameter (empty when skipped)
  /// Every recommended value together (ParameterProfile::recommended), evaluated once: J and
  /// whether it is feasible; the recommendation falls back to the tuned point when it is not
  /// within the profile tolerance of the tuned J.
  std::vector<double> recommended_x;
  double recommended_cost = 0;
  bool recommended_feasible = false;
  /// Phases after the optimisation skipped for the time limit (e.g. "profiles").
  std::vector<std::string> skipped;
};

/// One trajectory of a step-response plot.
struct StepTrace {
  std::string label;  ///< "paper type1", "tuned type1", "tuned pid"
  std::vector<double> t;
  std::vector<std::vector<double>> theta;  ///< per joint
  std::vector<std::vector<double>> theta_bar, r;
};
struct StepResponse {
  std::string scenario;
  std::vector<StepTrace> traces;
};

/// The validation table: per held-out variant, paper / tuned / tuned-PID metrics and costs.
struct ValidationRow {
  std::string scenario, variant;
  std::vector<VariantOutcome> outcomes;  ///< [paper, tuned, (tuned pid)]
};

struct TuningRunResult {
  TuningProblem problem;
  TuningRunOptions options;
  TunedController main;
  std::optional<TunedController> pid;
  std::vector<std::string> validation_labels;  ///< column labels of ValidationRow::outcomes
  std::vector<ValidationRow> validation;
  std::vector<StepResponse> steps;
  std::vector<std::string> warnings;
  bool partial = false;
  std::string partial_reason;
  double wall_seconds = 0;
  std::string command;          ///< regeneration command (set by the CLI)
  std::string versions;         ///< library versions (set by run_tuning)

  std::string BriefReport() const;
};

/// The main controller found no candidate meeting every requirement: the message names the
/// closest candidate and the requirements it violates with their margins; empty otherwise.
std::string infeasibility_report(const TuningRunResult& result);

/// Up-front check of the problem's start point: an error (kNumericalFailure, exit 1) when the
/// controller can never meet the OSP condition and waive_osp is off, naming the condition.
Status precheck_problem(const TuningProblem& problem);

/// Runs everything. Errors: invalid input (before any simulation), failure of the reference
/// simulations, unusable checkpoint. Ctrl-C → result with partial = true.
Expected<TuningRunResult> run_tuning(const TuningProblem& problem, const TuningRunOptions& options);

}  // namespace ermcsi
