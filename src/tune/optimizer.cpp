#include "ermcsi/tune/optimizer.h"

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <nlopt.hpp>
#include <unistd.h>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/interrupt.h"
#include "ermcsi/core/limits.h"
#include "ermcsi/core/progress.h"
#include "ermcsi/tune/checkpoint.h"
#include "ermcsi/tune/thread_pool.h"

namespace ermcsi {

namespace {
std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

std::string to_string(EvalStatus status) {
  switch (status) {
    case EvalStatus::kOk: return "ok";
    case EvalStatus::kRejected: return "rejected";
    case EvalStatus::kInfeasible: return "infeasible";
  }
  return "?";
}

Expected<GlobalAlgorithm> parse_global_algorithm(const std::string& text, const std::string& field) {
  const std::string t = upper(text);
  if (t == "GN_DIRECT_L") return GlobalAlgorithm::kDirectL;
  if (t == "GN_CRS2_LM") return GlobalAlgorithm::kCrs2Lm;
  if (t == "GN_ISRES") return GlobalAlgorithm::kIsres;
  if (t == "NONE") return GlobalAlgorithm::kNone;
  return invalid_input(fmt::format(
      "{}: value '{}' is not one of the allowed values GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, none",
      field, text));
}

Expected<LocalAlgorithm> parse_local_algorithm(const std::string& text, const std::string& field) {
  const std::string t = upper(text);
  if (t == "LN_BOBYQA") return LocalAlgorithm::kBobyqa;
  if (t == "LN_SBPLX") return LocalAlgorithm::kSbplx;
  if (t == "LN_COBYLA") return LocalAlgorithm::kCobyla;
  if (t == "NONE") return LocalAlgorithm::kNone;
  return invalid_input(fmt::format(
      "{}: value '{}' is not one of the allowed values LN_BOBYQA, LN_SBPLX, LN_COBYLA, none",
      field, text));
}

Expected<RefineMethod> parse_refine_method(const std::string& text, const std::string& field) {
  if (text == "central") return RefineMethod::kCentral;
  if (text == "ridders") return RefineMethod::kRidders;
  if (text == "none") return RefineMethod::kNone;
  return invalid_input(fmt::format(
      "{}: value '{}' is not one of the allowed values central, ridders, none", field, text));
}

std::string to_string(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::kNone: return "none";
    case GlobalAlgorithm::kDirectL: return "GN_DIRECT_L";
    case GlobalAlgorithm::kCrs2Lm: return "GN_CRS2_LM";
    case GlobalAlgorithm::kIsres: return "GN_ISRES";
  }
  return "?";
}
std::string to_string(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::kNone: return "none";
    case LocalAlgorithm::kBobyqa: return "LN_BOBYQA";
    case LocalAlgorithm::kSbplx: return "LN_SBPLX";
    case LocalAlgorithm::kCobyla: return "LN_COBYLA";
  }
  return "?";
}
std::string to_string(RefineMethod m) {
  switch (m) {
    case RefineMethod::kNone: return "none";
    case RefineMethod::kCentral: return "central";
    case RefineMethod::kRidders: return "ridders";
  }
  return "?";
}

Status OptimizerOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit("max_evals", max_evals, 2,
                                                          limits::kMaxEvaluations,
                                                          "kMaxEvaluations"));
  ERMCSI_RETURN_IF_ERROR(require_in_range("global_fraction", global_fraction, 0.0, 1.0));
  ERMCSI_RETURN_IF_ERROR(require_in_range("local_fraction", local_fraction, 0.0, 1.0));
  if (global_fraction + local_fraction > 1.0 + 1e-12)
    return invalid_input(fmt::format(
        "local_fraction: value {} is outside the allowed range [0, {}] (global + local <= 1)",
        format_number(local_fraction), format_number(1.0 - global_fraction)));
  ERMCSI_RETURN_IF_ERROR(require_in_range("max_time", max_time, 0.0, kInf, false, true));
  ERMCSI_RETURN_IF_ERROR(
      limits::require_int_within_limit("threads", threads, 1, limits::kMaxThreads, "kMaxThreads"));
  ERMCSI_RETURN_IF_ERROR(require_in_range("local_xtol", local_xtol, 0.0, 1.0, true, true));
  ERMCSI_RETURN_IF_ERROR(
      require_in_range("local_initial_step", local_initial_step, 0.0, 1.0, true, false));
  ERMCSI_RETURN_IF_ERROR(require_in_range("refine_step", refine_step, 0.0, 0.5, true, false));
  ERMCSI_RETURN_IF_ERROR(
      require_int_in_range("refine_max_iterations", refine_max_iterations, 1, 1000));
  ERMCSI_RETURN_IF_ERROR(require_in_range("penalty_margin", penalty_margin, 0.0, kInf, false, true));
  ERMCSI_RETURN_IF_ERROR(require_finite("penalty_cost", penalty_cost));
  if (resume && checkpoint_path.empty())
    return invalid_input("--resume: needs a checkpoint file (--checkpoint FILE)");
  return Status::Ok();
}

namespace {

using Clock = std::chrono::steady_clock;

/// The single gate every objective call passes: pre-check, cache, replay, evaluation,
/// checkpoint, counting, trace, best point, budget, time and interrupt.
class Evaluator {
 public:
  Evaluator(const ParameterSpace& space, const Objective& objective,
            const OptimizerOptions& options, OptimizationResult* result,
            std::map<std::vector<double>, Evaluation> replay, CheckpointWriter* writer,
            ThreadPool* pool)
      : space_(space),
        objective_(objective),
        options_(options),
        result_(result),
        replay_(std::move(replay)),
        writer_(writer),
        own_pool_(pool ? nullptr : std::make_unique<ThreadPool>(options.threads)),
        pool_(pool ? pool : own_pool_.get()),
        start_(options.time_origin ? *options.time_origin : Clock::now()),
        progress_(options.progress && !options.progress_board && isatty(STDERR_FILENO) == 1) {}

  /// `keep_residuals`: the stage needs the residual vector of every point it evaluates (the
  /// least-squares refinement); other stages keep it only for a new best point.
  void begin_stage(int stage, long budget, const std::string& label, bool keep_residuals) {
    stage_ = stage;
    stage_budget_ = budget;
    stage_evals_ = 0;
    label_ = label;
    keep_residuals_ = keep_residuals;
  }
  long stage_evals() const { return stage_evals_; }

  /// Why the current stage must stop now, or empty.
  std::string stop_reason() const {
    if (interrupt_requested()) return "interrupted";
    if (!stop_error_.empty()) return stop_error_;
    if (stage_evals_ >= stage_budget_) return "evaluation budget";
    if (options_.max_time > 0 && elapsed() >= options_.max_time) return "time limit";
    return {};
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  double remaining_time() const {
    return options_.max_time > 0 ? std::max(1e-3, options_.max_time - elapsed()) : 0.0;
  }

  /// Evaluates the unit-box point `u_in` (clamped to the box). Counts one call.
  Evaluation evaluate(const std::vector<double>& u_in) {
    std::vector<double> u = u_in;
    for (double& v : u) v = std::clamp(v, 0.0, 1.0);
    const std::vector<double> x = space_.from_unit(u);
    bool cached = false;
    Evaluation eval = lookup(u, x, &cached);
    ++result_->evaluations;
    ++stage_evals_;
    if (eval.status == EvalStatus::kRejected) ++result_->rejected;
    if (eval.status == EvalStatus::kInfeasible) ++result_->infeasible;
    record(eval, u, x);
    TraceEntry t;
    t.index = result_->evaluations - 1;
    t.stage = stage_;
    t.status = eval.status;
    t.cost = eval.status == EvalStatus::kOk ? eval.cost : kInf;
    t.best = result_->found_feasible ? result_->best_eval.cost : kInf;
    t.cached = cached;
    result_->trace.push_back(t);
    show_progress();
    return eval;
  }

  /// What NLopt sees: the cost, or a penalty above every feasible cost seen so far. A
  /// candidate that only violates requirements by v gets the fraction v/(1 + v) of the full
  /// penalty of a rejected or failed one, so the search can tell "nearly feasible" from "far".
  double nlopt_value(const Evaluation& e) const {
    if (e.status == EvalStatus::kOk) return e.cost;
    const double share = e.violation > 0 ? e.violation / (1.0 + e.violation) : 1.0;
    if (!std::isfinite(worst_)) return options_.penalty_cost * (0.5 + 0.5 * share);
    return worst_ + options_.penalty_margin * std::max(1.0, std::abs(worst_)) * share;
  }

  void finish_progress() { progress_.finish(); }

 private:
  /// The evaluation of `u`: refused by the pre-check, from the cache or the resumed
  /// checkpoint, or computed (and checkpointed).
  Evaluation lookup(const std::vector<double>& u, const std::vector<double>& x, bool* cached) {
    Evaluation eval;
    const std::string why = objective_.precheck(x);
    if (!why.empty()) {
      eval.status = EvalStatus::kRejected;
      eval.reason = why;
      return eval;
    }
    // A point stored without its residuals is computed again where they are needed.
    const auto usable = [&](const Evaluation& e) {
      return !keep_residuals_ || e.status != EvalStatus::kOk || !e.residuals.empty();
    };
    if (auto it = cache_.find(u); it != cache_.end() && usable(it->second)) {
      *cached = true;
      ++result_->cache_hits;
      return it->second;
    }
    if (auto rit = replay_.find(u); rit != replay_.end() && usable(rit->second)) {
      cache_[u] = rit->second;
      *cached = true;
      ++result_->replayed;
      return rit->second;
    }
    eval = compute(x);
    ++result_->computed;
    // Residual vectors are large (one per 10 ms, joint and task, ~360 KB as JSON for the paper's
    // full-length set): kept only where a later call can use them, i.e. for a new best point
    // (the refinement starts from it, also after --resume) and the refinement's own points.
    const bool improves = eval.status == EvalStatus::kOk &&
                          (!result_->found_feasible || eval.cost < result_->best_eval.cost);
    Evaluation stored = eval;
    if (!keep_residuals_ && !improves) stored.residuals.clear();
    cache_[u] = stored;
    if (writer_ && writer_->is_open()) {
      const Status st = writer_->append({result_->stages[stage_].name, u, x, stored});
      if (!st.ok()) stop_error_ = "checkpoint write failed: " + st.message();
    }
    return eval;
  }

  /// Updates the best feasible point and the closest infeasible one.
  void record(const Evaluation& eval, const std::vector<double>& u, const std::vector<double>& x) {
    if (eval.status == EvalStatus::kOk) {
      worst_ = std::max(worst_, eval.cost);
      if (!result_->found_feasible || eval.cost < result_->best_eval.cost) {
        result_->found_feasible = true;
        result_->best_eval = eval;
        result_->best_unit = u;
        result_->best_x = x;
      }
    } else if (eval.violation > 0 &&
               (!result_->closest_x || eval.violation < result_->closest_eval.violation)) {
      result_->closest_x = x;
      result_->closest_eval = eval;
      result_->closest_eval.residuals.clear();
    }
  }

  void show_progress() {
    if (!progress_.enabled() && !(options_.progress && options_.progress_board)) return;
    const std::string best = result_->found_feasible
                                 ? fmt::format("best {:.6g}", result_->best_eval.cost)
                                 : std::string("no feasible point yet");
    if (progress_.enabled()) {
      progress_.update(options_.progress_label + " " + label_, result_->evaluations, options_.max_evals, best);
      return;
    }
    options_.progress_board->set(options_.progress_label,
                                 fmt::format("{} {}/{} {}", label_, result_->evaluations,
                                             options_.max_evals, best));
  }

  Evaluation compute(const std::vector<double>& x) {
    const int n = objective_.num_tasks();
    std::vector<TaskOutcome> outcomes(static_cast<std::size_t>(std::max(0, n)));
    pool_->run(n, [&](int i) {
      try {
        outcomes[static_cast<std::size_t>(i)] = objective_.evaluate_task(x, i);
      } catch (const std::exception& e) {
        outcomes[static_cast<std::size_t>(i)] = TaskOutcome{false, e.what(), {}, {}, 0.0, {}};
      } catch (...) {
        outcomes[static_cast<std::size_t>(i)] = TaskOutcome{false, "unknown exception", {}, {}, 0.0, {}};
      }
    }, objective_.task_order());
    Evaluation eval;
    for (int i = 0; i < n; ++i) {
      if (!outcomes[static_cast<std::size_t>(i)].ok) {
        eval.status = EvalStatus::kInfeasible;
        eval.reason = fmt::format("task {}: {}", i, outcomes[static_cast<std::size_t>(i)].failure);
        return eval;
      }
    }
    try {
      eval = objective_.combine(x, outcomes);
    } catch (const std::exception& e) {
      eval = Evaluation{EvalStatus::kInfeasible, kInf, {}, e.what(), 0.0};
    }
    if (eval.status == EvalStatus::kOk && !std::isfinite(eval.cost)) {
      eval.status = EvalStatus::kInfeasible;
      eval.reason = "non-finite cost";
    }
    if (eval.status != EvalStatus::kOk) eval.cost = kInf;
    return eval;
  }

  const ParameterSpace& space_;
  const Objective& objective_;
  const OptimizerOptions& options_;
  OptimizationResult* result_;
  std::map<std::vector<double>, Evaluation> cache_, replay_;
  CheckpointWriter* writer_;
  std::unique_ptr<ThreadPool> own_pool_;
  ThreadPool* pool_;
  Clock::time_point start_;
  int stage_ = 0;
  long stage_budget_ = 0, stage_evals_ = 0;
  std::string label_;
  double worst_ = -kInf;
  std::string stop_error_;
  bool keep_residuals_ = false;
  ProgressLine progress_;
};

nlopt::algorithm nlopt_algorithm_of(GlobalAlgorithm a) {
  switch (a) {
    case GlobalAlgorithm::kCrs2Lm: return nlopt::GN_CRS2_LM;
    case GlobalAlgorithm::kIsres: return nlopt::GN_ISRES;
    default: return nlopt::GN_DIRECT_L;
  }
}
nlopt::algorithm nlopt_algorithm_of(LocalAlgorithm a) {
  switch (a) {
    case LocalAlgorithm::kSbplx: return nlopt::LN_SBPLX;
    case LocalAlgorithm::kCobyla: return nlopt::LN_COBYLA;
    default: return nlopt::LN_BOBYQA;
  }
}

std::string nlopt_result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget";
    case nlopt::MAXTIME_REACHED: return "time limit";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff limited";
    case nlopt::FORCED_STOP: return "forced stop";
    default: return fmt::format("nlopt result {}", static_cast<int>(r));
  }
}

struct NloptContext {
  Evaluator* evaluator;
  nlopt::opt* opt;
  std::string forced;  ///< why we forced a stop
};

double nlopt_objective(unsigned n, const double* u, double* grad, void* data) {
  auto* ctx = static_cast<NloptContext*>(data);
  if (grad)  // only derivative-free algorithms are offered; keep NLopt's contract anyway
    std::fill(grad, grad + n, 0.0);
  const std::string stop = ctx->evaluator->stop_reason();
  if (!stop.empty()) {
    ctx->forced = stop;
    ctx->opt->force_stop();
    return 0.0;  // ignored: NLopt stops before using it
  }
  const Evaluation e = ctx->evaluator->evaluate(std::vector<double>(u, u + n));
  return ctx->evaluator->nlopt_value(e);
}

/// Runs one NLopt stage from `x0`; returns the stop reason. NLopt exceptions stop here.
std::string run_nlopt(Evaluator& ev, nlopt::algorithm alg, int n, std::vector<double> x0,
                      long budget, const OptimizerOptions& options, bool local) {
  try {
    nlopt::opt opt(alg, static_cast<unsigned>(n));
    opt.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(n), 0.0));
    opt.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(n), 1.0));
    NloptContext ctx{&ev, &opt, {}};
    opt.set_min_objective(nlopt_objective, &ctx);
    opt.set_maxeval(static_cast<int>(std::min<long>(budget, 2'000'000'000L)));
    if (options.max_time > 0) opt.set_maxtime(ev.remaining_time());
    if (local) {
      opt.set_xtol_rel(options.local_xtol);
      opt.set_initial_step(options.local_initial_step);
    }
    nlopt::srand(options.seed);
    for (double& v : x0) v = std::clamp(v, 0.0, 1.0);
    double f = 0.0;
    try {
      const nlopt::result r = opt.optimize(x0, f);
      if (!ctx.forced.empty()) return ctx.forced;
      return nlopt_result_text(r);
    } catch (const nlopt::forced_stop&) {
      return ctx.forced.empty() ? "forced stop" : ctx.forced;
    } catch (const nlopt::roundoff_limited&) {
      return "roundoff limited";
    }
  } catch (const std::exception& e) {
    return std::string("nlopt error: ") + e.what();
  }
}

/// Residual functor for Ceres: evaluates through the evaluator, fails (step rejected) on a
/// rejected or infeasible point, a size change, or when the stage must stop.
struct ResidualFunctor {
  Evaluator* evaluator;
  int n;
  std::size_t m;
  bool operator()(double const* const* parameters, double* residuals) const {
    if (!evaluator->stop_reason().empty()) return false;
    const Evaluation e = evaluator->evaluate(std::vector<double>(parameters[0], parameters[0] + n));
    if (e.status != EvalStatus::kOk || e.residuals.size() != m) return false;
    for (std::size_t i = 0; i < m; ++i) {
      if (!std::isfinite(e.residuals[i])) return false;
      residuals[i] = e.residuals[i];
    }
    return true;
  }
};

class StopCallback : public ceres::IterationCallback {
 public:
  explicit StopCallback(Evaluator* ev) : ev_(ev) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    const std::string why = ev_->stop_reason();
    if (why.empty()) return ceres::SOLVER_CONTINUE;
    reason = why;
    return why == "interrupted" ? ceres::SOLVER_ABORT : ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  std::string reason;

 private:
  Evaluator* ev_;
};

double half_ssq(const std::vector<double>& r) {
  double s = 0;
  for (double v : r) s += v * v;
  return 0.5 * s;
}

/// Ceres bounded Levenberg–Marquardt on the residuals, numeric derivatives in the unit box.
std::string run_refine(Evaluator& ev, OptimizationResult& result, const OptimizerOptions& options,
                       int n, StageSummary& stage) {
  if (!result.found_feasible) return "skipped: no feasible point";
  const std::size_t m = result.best_eval.residuals.size();
  if (m == 0) return "skipped: the objective gives no residuals";
  stage.ssq_before = half_ssq(result.best_eval.residuals);
  // Ceres logs a failed step evaluation (our budget stop) at ERROR level through glog; the
  // stage summary reports the termination instead, so only FATAL messages stay on stderr.
  FLAGS_minloglevel = std::max(FLAGS_minloglevel, google::GLOG_FATAL);
  std::vector<double> u = result.best_unit;
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = options.refine_step;
  nd.ridders_relative_initial_step_size = options.refine_step;
  auto* functor = new ResidualFunctor{&ev, n, m};
  ceres::DynamicCostFunction* cost = nullptr;
  if (options.refine == RefineMethod::kRidders)
    cost = new ceres::DynamicNumericDiffCostFunction<ResidualFunctor, ceres::RIDDERS>(
        functor, ceres::TAKE_OWNERSHIP, nd);
  else
    cost = new ceres::DynamicNumericDiffCostFunction<ResidualFunctor, ceres::CENTRAL>(
        functor, ceres::TAKE_OWNERSHIP, nd);
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(static_cast<int>(m));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, u.data());
  for (int i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(u.data(), i, 0.0);
    problem.SetParameterUpperBound(u.data(), i, 1.0);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.refine_max_iterations;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;  // parallelism is inside one evaluation
  StopCallback callback(&ev);
  so.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  // The point Ceres returns counts like any other (usually a cache hit). When Ceres gave up
  // (final_cost < 0), ½‖r‖² is reported at the best point instead.
  stage.ssq_after = summary.final_cost >= 0 ? summary.final_cost : half_ssq(result.best_eval.residuals);
  const std::string stopped = ev.stop_reason();
  if (stopped.empty()) ev.evaluate(u);
  if (!callback.reason.empty()) return callback.reason;
  // A residual evaluation refused because the budget ran out ends Ceres with FAILURE; say why.
  if (!stopped.empty()) return stopped;
  std::string msg = summary.message;
  for (char& c : msg)
    if (c == '\n') c = ' ';
  return fmt::format("{}: {}", ceres::TerminationTypeToString(summary.termination_type), msg);
}

std::string full_fingerprint(const ParameterSpace& space, const OptimizerOptions& o) {
  std::string f = o.fingerprint;
  for (const auto& s : space.specs())
    f += fmt::format("|{}:{}:{}:{}:{}", s.name, format_number(s.lower), format_number(s.upper),
                     format_number(s.start), to_string(s.scale));
  f += fmt::format("|{}|{}|{}|seed={}|xtol={}|step={}|rstep={}|pen={},{}", to_string(o.global),
                   to_string(o.local), to_string(o.refine), o.seed, format_number(o.local_xtol),
                   format_number(o.local_initial_step), format_number(o.refine_step),
                   format_number(o.penalty_margin), format_number(o.penalty_cost));
  return f;
}

/// Splits the budget after the start point: a disabled stage passes its share on to the next
/// enabled stage (or back to the previous one when it is the last); the last enabled stage takes
/// what rounding left.
std::vector<long> split_budget(long remaining, const OptimizerOptions& o) {
  const bool enabled[3] = {o.global != GlobalAlgorithm::kNone, o.local != LocalAlgorithm::kNone,
                           o.refine != RefineMethod::kNone};
  double share[3] = {o.global_fraction, o.local_fraction,
                     std::max(0.0, 1.0 - o.global_fraction - o.local_fraction)};
  for (int i = 0; i < 3; ++i) {
    if (enabled[i]) continue;
    int to = -1;
    for (int j = i + 1; j < 3 && to < 0; ++j)
      if (enabled[j]) to = j;
    for (int j = i - 1; j >= 0 && to < 0; --j)
      if (enabled[j]) to = j;
    if (to >= 0) share[to] += share[i];
    share[i] = 0;
  }
  std::vector<long> budget(3, 0);
  int last = -1;
  long used = 0;
  for (int i = 0; i < 3; ++i) {
    if (!enabled[i]) continue;
    budget[static_cast<std::size_t>(i)] = static_cast<long>(std::floor(remaining * share[i]));
    used += budget[static_cast<std::size_t>(i)];
    last = i;
  }
  if (last >= 0) budget[static_cast<std::size_t>(last)] += remaining - used;
  return budget;
}

}  // namespace

Expected<OptimizationResult> optimize(const ParameterSpace& space, const Objective& objective,
                                      const OptimizerOptions& options, ThreadPool* pool) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  if (objective.num_tasks() < 1)
    return invalid_input("scenarios: the objective has no tasks (empty scenario set)");
  const auto t0 = Clock::now();
  OptimizationResult result;
  result.seed = options.seed;
  result.threads = options.threads;
  for (const auto& s : space.specs()) result.names.push_back(s.name);
  result.start_x = space.start();

  const std::string fingerprint = full_fingerprint(space, options);
  std::map<std::vector<double>, Evaluation> replay;
  CheckpointWriter writer;
  if (!options.checkpoint_path.empty()) {
    if (options.resume) {
      auto records = read_checkpoint(options.checkpoint_path, fingerprint, &result.warnings);
      if (!records) return records.error();
      for (auto& r : *records) replay.emplace(r.unit, std::move(r.eval));
      ERMCSI_RETURN_IF_ERROR(writer.open(options.checkpoint_path, fingerprint, true));
    } else {
      ERMCSI_RETURN_IF_ERROR(writer.open(options.checkpoint_path, fingerprint, false));
    }
  }

  Evaluator ev(space, objective, options, &result, std::move(replay), &writer, pool);
  const int n = space.size();
  const std::vector<long> budgets = split_budget(options.max_evals - 1, options);

  auto run_stage = [&](const std::string& name, const std::string& algorithm, long budget,
                       const std::function<std::string(StageSummary&)>& body) {
    StageSummary st;
    st.name = name;
    st.algorithm = algorithm;
    st.budget = budget;
    st.cost_before = result.found_feasible ? result.best_eval.cost : kInf;
    st.x_before = result.found_feasible ? result.best_x : result.start_x;
    result.stages.push_back(st);
    const int index = static_cast<int>(result.stages.size()) - 1;
    ev.begin_stage(index, budget, name, name == "refine");
    const auto s0 = Clock::now();
    const std::string pre = ev.stop_reason();
    std::string reason =
        pre.empty() ? body(result.stages[static_cast<std::size_t>(index)]) : pre;
    StageSummary& done = result.stages[static_cast<std::size_t>(index)];
    done.stop_reason = reason;
    done.evaluations = ev.stage_evals();
    done.cost_after = result.found_feasible ? result.best_eval.cost : kInf;
    done.x_after = result.found_feasible ? result.best_x : result.start_x;
    done.wall_seconds = std::chrono::duration<double>(Clock::now() - s0).count();
  };

  run_stage("start", "start point", 1, [&](StageSummary&) {
    result.start_eval = ev.evaluate(space.start_unit());
    return std::string("evaluated");
  });
  if (options.global != GlobalAlgorithm::kNone)
    run_stage("global", to_string(options.global), budgets[0], [&](StageSummary&) {
      const std::vector<double> x0 = result.found_feasible ? result.best_unit : space.start_unit();
      return run_nlopt(ev, nlopt_algorithm_of(options.global), n, x0, budgets[0], options, false);
    });
  if (options.local != LocalAlgorithm::kNone)
    run_stage("local", to_string(options.local), budgets[1], [&](StageSummary&) {
      const std::vector<double> x0 = result.found_feasible ? result.best_unit : space.start_unit();
      return run_nlopt(ev, nlopt_algorithm_of(options.local), n, x0, budgets[1], options, true);
    });
  if (options.refine != RefineMethod::kNone)
    run_stage("refine", "ceres LM (" + to_string(options.refine) + " differences)", budgets[2],
              [&](StageSummary& st) { return run_refine(ev, result, options, n, st); });
  ev.finish_progress();

  if (interrupt_requested()) {
    result.partial = true;
    result.partial_reason = "interrupted (Ctrl-C)";
  } else if (const std::string why = ev.stop_reason();
             why.rfind("checkpoint write failed", 0) == 0) {
    result.partial = true;
    result.partial_reason = why;
  }
  if (!result.found_feasible) {
    result.best_x = result.start_x;
    result.best_unit = space.start_unit();
    result.best_eval = result.start_eval;
  }
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

std::string OptimizationResult::BriefReport() const {
  std::string s;
  if (partial) s += "PARTIAL (" + partial_reason + "): ";
  if (found_feasible)
    s += fmt::format("best cost {:.6g}", best_eval.cost);
  else
    s += "no feasible point found";
  s += " at";
  for (std::size_t i = 0; i < names.size() && i < best_x.size(); ++i)
    s += fmt::format(" {}={:.6g}", names[i], best_x[i]);
  s += fmt::format("; start cost {}", start_eval.status == EvalStatus::kOk
                                          ? fmt::format("{:.6g}", start_eval.cost)
                                          : to_string(start_eval.status));
  s += fmt::format("; {} evaluations ({} computed, {} cached, {} replayed, {} rejected, {} "
                   "infeasible) in {:.1f} s",
                   evaluations, computed, cache_hits, replayed, rejected, infeasible, wall_seconds);
  return s;
}

std::string OptimizationResult::FullReport() const {
  std::string s = BriefReport() + "\n";
  for (const auto& st : stages) {
    s += fmt::format("  {:<7} {:<34} {:>5}/{:<5} evals  best {:.6g} -> {:.6g}{}  ({}; {:.1f} s)\n",
                     st.name, st.algorithm, st.evaluations, st.budget, st.cost_before,
                     st.cost_after, st.improved() ? " improved" : "", st.stop_reason,
                     st.wall_seconds);
  }
  for (const auto& w : warnings) s += "  warning: " + w + "\n";
  return s;
}

}  // namespace ermcsi
