// The generic three-stage optimiser of `ermcsi-tune run`: an NLopt global search over the unit
// box, an NLopt local search from its best point, then a Ceres bounded nonlinear least-squares
// refinement of the residual vector. Every objective call goes through one evaluator that
// applies the constraint pre-check, the cache, the checkpoint and the budget, and records the
// trace, so the stages are compared on one footing and a resumed run replays exactly.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/progress.h"
#include "ermcsi/core/status.h"
#include "ermcsi/tune/objective.h"
#include "ermcsi/tune/parameter_space.h"
#include "ermcsi/tune/thread_pool.h"

namespace ermcsi {

enum class GlobalAlgorithm { kNone, kDirectL, kCrs2Lm, kIsres };
enum class LocalAlgorithm { kNone, kBobyqa, kSbplx, kCobyla };
enum class RefineMethod { kNone, kCentral, kRidders };

/// "GN_DIRECT_L" | "GN_CRS2_LM" | "GN_ISRES" | "none" (case-insensitive).
Expected<GlobalAlgorithm> parse_global_algorithm(const std::string& text, const std::string& field);
/// "LN_BOBYQA" | "LN_SBPLX" | "LN_COBYLA" | "none".
Expected<LocalAlgorithm> parse_local_algorithm(const std::string& text, const std::string& field);
/// "central" | "ridders" | "none".
Expected<RefineMethod> parse_refine_method(const std::string& text, const std::string& field);
std::string to_string(GlobalAlgorithm a);
std::string to_string(LocalAlgorithm a);
std::string to_string(RefineMethod m);

/// Settings of optimize(). Budgets count objective calls (cache hits included, so a resumed
/// run counts exactly like an uninterrupted one); the start point costs one call.
struct OptimizerOptions {
  GlobalAlgorithm global = GlobalAlgorithm::kDirectL;
  LocalAlgorithm local = LocalAlgorithm::kBobyqa;
  RefineMethod refine = RefineMethod::kCentral;
  /// Total objective calls over all stages, [2, 10^7].
  long max_evals = 300;
  /// Share of max_evals for the global stage, [0, 1]; a disabled stage passes its share on.
  double global_fraction = 0.6;
  /// Share of max_evals for the local stage, [0, 1]; global + local <= 1; the refinement gets
  /// the rest.
  double local_fraction = 0.3;
  /// Wall-time limit for the whole run in s, [0, inf); 0 = none. Stops the current stage like
  /// a budget (the result is complete, not partial, but not reproducible by evaluation count).
  double max_time = 0.0;
  /// The moment max_time counts from; unset = when optimize() starts. A caller that runs
  /// several phases under one limit (run_tuning) sets it once for all of them.
  std::optional<std::chrono::steady_clock::time_point> time_origin;
  /// Seed of NLopt's generator (nlopt::srand before every stage; CRS2 and ISRES use it).
  unsigned long seed = 1;
  /// Threads evaluating the tasks of one candidate, [1, 256]. Same result for any value.
  int threads = 1;
  /// Local stage: stop when a step changes the unit-box point by less than this (relative),
  /// (0, 1). Global stages stop only by budget or time, never by a tolerance.
  double local_xtol = 1e-4;
  /// Local stage: initial step in the unit box, (0, 1].
  double local_initial_step = 0.05;
  /// Refinement: relative finite-difference step in the unit box (Ceres NumericDiffOptions::
  /// relative_step_size, or the Ridders initial step), (0, 0.5]. Not tiny: the simulated
  /// closed loop chatters, so very small steps differentiate noise.
  double refine_step = 1e-2;
  /// Refinement: Levenberg–Marquardt iterations, [1, 1000].
  int refine_max_iterations = 20;
  /// The cost handed to NLopt for a rejected or infeasible candidate: the worst feasible cost
  /// seen so far plus this many times max(1, |worst|), [0, inf); before any feasible point,
  /// `penalty_cost`.
  double penalty_margin = 1.0;
  double penalty_cost = 1e6;  ///< see penalty_margin, finite
  /// JSON-lines checkpoint of every evaluation; empty = none.
  std::string checkpoint_path;
  /// Replay `checkpoint_path` before evaluating anything new (needs checkpoint_path).
  bool resume = false;
  /// Describes the problem and settings; a checkpoint is only resumed under the same
  /// fingerprint (optimize() adds the parameter space, algorithms and seed).
  std::string fingerprint;
  /// Progress line on stderr (when it is a terminal).
  bool progress = false;
  /// With `progress`: draw on this shared line under `progress_label` instead of an own line
  /// (not owned; must outlive optimize()).
  ProgressBoard* progress_board = nullptr;
  std::string progress_label = "tune";

  Status Validate() const;
};

/// One call of the objective, in call order.
struct TraceEntry {
  long index = 0;     ///< 0-based call number
  int stage = 0;      ///< index into OptimizationResult::stages
  EvalStatus status = EvalStatus::kOk;
  double cost = 0.0;  ///< +inf unless ok
  double best = 0.0;  ///< best feasible cost so far (+inf before the first)
  bool cached = false;
};

/// What one stage did.
struct StageSummary {
  std::string name;       ///< "start", "global", "local", "refine"
  std::string algorithm;  ///< e.g. "GN_DIRECT_L", "ceres LM (central differences)"
  long budget = 0;
  long evaluations = 0;
  double cost_before = 0, cost_after = 0;  ///< best feasible cost entering / leaving (+inf: none)
  std::vector<double> x_before, x_after;   ///< best point entering / leaving (physical)
  std::string stop_reason;
  double wall_seconds = 0;
  /// Refinement only: ½‖r‖² at its start point and at the point Ceres returned.
  double ssq_before = 0, ssq_after = 0;
  bool improved() const { return cost_after < cost_before; }
};

struct OptimizationResult {
  std::vector<std::string> names;  ///< parameter names
  std::vector<double> start_x;     ///< physical
  Evaluation start_eval;
  std::vector<double> best_x, best_unit;
  Evaluation best_eval;            ///< status kOk unless no feasible point was found
  bool found_feasible = false;
  /// The evaluated candidate closest to meeting the requirements (smallest violation > 0),
  /// when one violated them: what to show when no feasible point was found.
  std::optional<std::vector<double>> closest_x;
  Evaluation closest_eval;
  /// Stopped by Ctrl-C (or an error while checkpointing): the answer so far.
  bool partial = false;
  std::string partial_reason;
  long evaluations = 0;  ///< objective calls
  long rejected = 0;     ///< calls rejected by the pre-check
  long infeasible = 0;   ///< calls that evaluated infeasible
  long cache_hits = 0;   ///< calls answered by an earlier call of this run
  long replayed = 0;     ///< calls answered from the resumed checkpoint
  long computed = 0;     ///< calls actually evaluated
  std::vector<StageSummary> stages;
  std::vector<TraceEntry> trace;
  std::vector<std::string> warnings;
  unsigned long seed = 0;
  int threads = 1;
  double wall_seconds = 0;

  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Runs start → global → local → refine. The tasks of each candidate run on `pool` (shared with
/// other callers), or on a pool of options.threads threads when null. Errors: invalid options
/// (kInvalidInput), an unusable checkpoint (kInvalidInput / kIoError). Ctrl-C
/// (interrupt_requested()) is not an error: the result comes back with partial = true.
///
/// Requirements are hidden constraints: only a simulation tells whether a candidate meets them,
/// and they are not smooth in the parameters (the sink jumps when a saturation episode appears).
/// They are therefore handled by an extreme barrier rather than NLopt's constrained algorithms
/// (which need the constraint values of every candidate, smooth, at every call): an infeasible
/// candidate is never the best point, and NLopt sees a value above every feasible cost seen,
/// growing with the violation, so DIRECT-L and BOBYQA are led back toward feasibility.
Expected<OptimizationResult> optimize(const ParameterSpace& space, const Objective& objective,
                                      const OptimizerOptions& options, ThreadPool* pool = nullptr);

}  // namespace ermcsi
