#include "ermcsi/tune/tuning_run.h"

#include <Eigen/Core>
#include <ceres/version.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlopt.hpp>
#include <thread>
#include <unistd.h>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/interrupt.h"
#include "ermcsi/tune/pid_defaults.h"
#include "ermcsi/tune/thread_pool.h"
#include "ermcsi/verify/paper_filters.h"

namespace ermcsi {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string versions_string() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  return fmt::format("NLopt {}.{}.{}, Ceres {}, Eigen {}.{}.{}, fmt {}", major, minor, bugfix,
                     CERES_VERSION_STRING, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
                     EIGEN_MINOR_VERSION, FMT_VERSION);
}

std::string problem_fingerprint(const TuningProblem& p) {
  std::string f = "ctrl=" + to_string(p.controller) + "|ref=" + to_string(p.reference_controller);
  for (const auto& s : p.scenarios) {
    f += fmt::format("|{}:{}:{}:{}", s.scenario, s.duration ? format_number(*s.duration) : "-",
                     to_string(s.aggregation), format_number(s.weight));
    for (const auto& v : s.variants)
      f += fmt::format(":[{},{},{},{}]", v.name, v.payload ? format_number(*v.payload) : "-",
                       v.torque_scale ? format_number(*v.torque_scale) : "-",
                       v.noise_seed ? std::to_string(*v.noise_seed) : "-");
  }
  const auto& w = p.weights;
  f += fmt::format("|w={},{},{},{},{},{}|dt={}|rtol={}|waive={}", format_number(w.iae),
                   format_number(w.sink), format_number(w.windup), format_number(w.effort),
                   format_number(w.sink_floor), format_number(w.windup_floor),
                   format_number(p.residual_interval), format_number(p.sim.rtol), p.waive_osp);
  f += "|iae=" + to_string(w.iae_form);
  for (double jw : w.joint_weights) f += "," + format_number(jw);
  for (const auto& r : p.requirements)
    f += fmt::format("|req={}:{}", r.describe(), format_number(r.settling_band));
  f += "|steps=" + format_number(p.max_steps_factor);
  if (p.robot) f += fmt::format("|robot={}:{}", p.robot->name(), p.robot->dof());
  const auto& b = p.base.filters;
  f += fmt::format("|base={},{},{},{},{},{},{}", format_number(b.alpha), format_number(b.beta),
                   format_number(b.eps), format_number(b.eps0), format_number(b.gamma),
                   format_number(b.tau), format_number(p.base.d));
  return f;
}

/// Fills the OSP verdicts of the filters of `spec` (Er-MCSI kinds only).
void filter_verdicts(const ControllerSpec& spec, TunedController* tc) {
  if (spec.kind != ControllerKind::kType1 && spec.kind != ControllerKind::kType2) return;
  auto pair = paper_filter_pair(
      spec.kind == ControllerKind::kType1 ? FilterType::kType1 : FilterType::kType2, spec.filters);
  if (!pair) return;
  if (auto v = check_filter(pair->G_P)) tc->gp_verdict = *v;
  if (auto v = check_filter(kf_path(pair->G_F, spec.filters.eps0))) tc->kf_verdict = *v;
}

using Clock = std::chrono::steady_clock;

/// The moment a run with `max_time` seconds started at `origin` must stop starting new work.
std::optional<Clock::time_point> deadline_of(const OptimizerOptions& o) {
  if (!(o.max_time > 0) || !o.time_origin) return std::nullopt;
  return *o.time_origin + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(o.max_time));
}
bool past(const std::optional<Clock::time_point>& d) { return d && Clock::now() >= *d; }

void show(const TuningRunOptions& o, const std::string& channel, const std::string& text) {
  if (o.optimizer.progress && o.optimizer.progress_board)
    o.optimizer.progress_board->set(channel, text, true);
}

// Under a time limit the optimisation stops at this share of it, so that the comparison, the
// profiles and the validation can use the rest.
constexpr double kOptimisationShare = 0.7;

/// Tunes `problem` on `pool`, then evaluates the paper and tuned points per variant and
/// profiles the tuned point; each phase after the optimisation is skipped past the deadline.
/// `objective_out`, when given, receives the objective (its reference runs serve the validation).
Expected<TunedController> tune_one(const TuningProblem& problem, const TuningRunOptions& run,
                                   OptimizerOptions opt, ThreadPool& pool,
                                   std::shared_ptr<TuningObjective>* objective_out = nullptr) {
  const std::string label = to_string(problem.controller);
  opt.progress_label = label;
  const auto deadline = deadline_of(opt);
  opt.max_time *= kOptimisationShare;
  show(run, label, "reference runs");
  auto objective = TuningObjective::create(problem, pool);
  if (!objective) return objective.error();
  if (objective_out) *objective_out = *objective;
  const TuningObjective& obj = **objective;
  opt.fingerprint = problem_fingerprint(problem);
  auto result = optimize(obj.space(), obj, opt, &pool);
  if (!result) return result.error();
  TunedController tc;
  tc.kind = problem.controller;
  tc.parameters = problem.parameters;
  tc.optimization = std::move(*result);
  tc.paper_spec = obj.spec_for(obj.space().start());
  tc.tuned_spec = obj.spec_for(tc.optimization.best_x);
  tc.paper_stability = check_stability(tc.paper_spec, problem.waive_osp);
  tc.tuned_stability = check_stability(tc.tuned_spec, problem.waive_osp);
  tc.paper_cost = tc.optimization.start_eval.cost;
  tc.tuned_cost = tc.optimization.best_eval.cost;
  filter_verdicts(tc.tuned_spec, &tc);
  if (interrupt_requested()) return tc;
  if (past(deadline)) {
    tc.skipped = {"per-variant comparison", "profiles"};
    return tc;
  }
  show(run, label, "per-variant comparison");
  tc.paper_outcomes = obj.evaluate_spec(tc.paper_spec, pool, &tc.paper_cost);
  tc.tuned_outcomes = obj.evaluate_spec(tc.tuned_spec, pool, &tc.tuned_cost);
  if (run.profile_step <= 0 || !tc.optimization.found_feasible || interrupt_requested()) return tc;
  show(run, label, "profiles");
  ProfileOptions po{run.profile_step, run.profile_tolerance, run.profile_max_steps, deadline};
  bool timed_out = past(deadline);
  if (!timed_out)
    tc.profiles = profile_parameters(obj, tc.optimization.best_unit, tc.tuned_cost, po, pool,
                                     &timed_out);
  if (timed_out) tc.skipped.push_back("profiles (time limit)");
  if (tc.profiles.empty() || interrupt_requested() || past(deadline)) return tc;
  // The recommended values together, checked once.
  for (const auto& p : tc.profiles) tc.recommended_x.push_back(p.recommended);
  std::vector<VariantOutcome> out =
      obj.evaluate_spec(obj.spec_for(tc.recommended_x), pool, &tc.recommended_cost);
  tc.recommended_feasible = std::all_of(out.begin(), out.end(), [](const VariantOutcome& o) {
    return o.ok && o.requirements_met();
  });
  return tc;
}

std::vector<double> row(const std::vector<Eigen::VectorXd>& v, int joint, std::size_t stride) {
  std::vector<double> out;
  for (std::size_t k = 0; k < v.size(); k += stride) out.push_back(v[k](joint));
  return out;
}
}  // namespace

std::vector<TuningScenario> TuningRunOptions::default_validation() {
  // Only runs the default tuning set does not contain: other payloads (the arm's own is 1 kg,
  // the tuning set adds 1.5 kg on paper-normal only) and the noise runs with unseen seeds.
  using V = ScenarioVariant;
  const auto payloads = [](std::vector<double> kg) {
    std::vector<V> v;
    for (double m : kg) v.push_back(V{fmt::format("payload {} kg", format_number(m)), m, std::nullopt, std::nullopt});
    return v;
  };
  TuningScenario normal{"paper-normal", std::nullopt, payloads({0.5, 2.0}), Aggregation::kMean, 1.0};
  TuningScenario strict{"paper-strict", std::nullopt, payloads({0.5, 1.5}), Aggregation::kMean, 1.0};
  TuningScenario slow{"paper-strict-slow", std::nullopt, payloads({1.5}), Aggregation::kMean, 1.0};
  TuningScenario noise{"paper-noise", std::nullopt, {}, Aggregation::kMean, 1.0};
  noise.variants = {V{"noise seed 3", std::nullopt, std::nullopt, 3},
                    V{"noise seed 4", std::nullopt, std::nullopt, 4}};
  return {normal, strict, slow, noise};
}

Status TuningRunOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(optimizer.Validate());
  ERMCSI_RETURN_IF_ERROR(require_in_range("profile_step", profile_step, 0.0, 0.5));
  ERMCSI_RETURN_IF_ERROR(
      require_in_range("profile_tolerance", profile_tolerance, 0.0, 1.0, true, false));
  ERMCSI_RETURN_IF_ERROR(
      require_int_in_range("profile_max_steps", profile_max_steps, 1, 100));
  // Paper or robot scenario names; run_tuning checks them against the problem's robot.
  const auto robot_names = builtin_robot_scenario_names();
  const auto known = [&](const std::string& name, const std::string& field) -> Status {
    if (std::find(robot_names.begin(), robot_names.end(), name) != robot_names.end())
      return Status::Ok();
    return builtin_scenario(name, field).status();
  };
  for (const auto& v : validation) ERMCSI_RETURN_IF_ERROR(known(v.scenario, "validation scenario"));
  for (const auto& s : step_scenarios) ERMCSI_RETURN_IF_ERROR(known(s, "step scenario"));
  return Status::Ok();
}

namespace {
// The validation and step scenarios exist for the problem's robot (or the paper's arm).
Status check_run_scenarios(const TuningProblem& problem, const TuningRunOptions& options) {
  const auto check = [&](const std::string& name, const std::string& field) -> Status {
    return (problem.robot ? builtin_robot_scenario(name, *problem.robot, field)
                          : builtin_scenario(name, field))
        .status();
  };
  for (const auto& v : options.validation)
    ERMCSI_RETURN_IF_ERROR(check(v.scenario, "validation scenario"));
  for (const auto& s : options.step_scenarios) ERMCSI_RETURN_IF_ERROR(check(s, "step scenario"));
  return Status::Ok();
}
}  // namespace

Status precheck_problem(const TuningProblem& problem) {
  ERMCSI_RETURN_IF_ERROR(problem.Validate());
  ControllerSpec spec = problem.base;
  for (const auto& p : problem.parameters)
    ERMCSI_RETURN_IF_ERROR(apply_parameter(&spec, p.name, p.start));
  const StabilityVerdict v = check_stability(spec, false);
  if (v.ok || problem.waive_osp) {
    if (problem.waive_osp && !v.ok && !check_stability(spec, true).ok)
      return numerical_failure("the start point violates a condition that cannot be waived: " +
                               check_stability(spec, true).reason);
    return Status::Ok();
  }
  if (v.gp_structurally_impossible)
    return numerical_failure(fmt::format(
        "controller {}: {}. The Proposition of section III-D cannot be met, so no candidate "
        "would pass; rerun with --waive-osp to tune with this condition waived (flagged in "
        "every output), or choose type1",
        to_string(problem.controller), v.reason));
  return numerical_failure("the start point violates the stability conditions: " + v.reason +
                           " (choose another start inside the bounds)");
}

namespace {

using Specs = std::vector<std::pair<std::string, ControllerSpec>>;

/// Held-out validation: every spec and the reference controller on every validation variant.
/// All simulations form one batch, longest first (the noise runs cost ten times the others).
Status run_validation(const TuningProblem& problem, const TuningRunOptions& options,
                      const TuningObjective& obj, const Specs& specs, ThreadPool& pool,
                      TuningRunResult* out) {
  const ControllerSpec ref = ControllerSpec::paper(problem.reference_controller);
  const auto deadline = deadline_of(options.optimizer);
  struct Job {
    std::size_t row;
    int col;  ///< −1 = reference
    Scenario scenario;
  };
  std::vector<Job> jobs;
  for (const auto& ts : options.validation) {
    std::vector<const ScenarioVariant*> vars;
    for (const auto& v : ts.variants) vars.push_back(&v);
    if (vars.empty()) vars.push_back(nullptr);
    for (const ScenarioVariant* v : vars) {
      auto sc = build_variant_scenario(ts, v, problem.robot ? &*problem.robot : nullptr);
      if (!sc) return sc.error();
      ValidationRow r;
      r.scenario = ts.label();
      r.variant = v ? v->name : "nominal";
      r.outcomes.resize(specs.size());
      out->validation.push_back(r);
      for (int c = -1; c < static_cast<int>(specs.size()); ++c)
        jobs.push_back({out->validation.size() - 1, c, *sc});
    }
  }
  std::vector<int> order(jobs.size());
  for (std::size_t j = 0; j < jobs.size(); ++j) order[j] = static_cast<int>(j);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return jobs[static_cast<std::size_t>(a)].scenario.noise.enabled() &&
           !jobs[static_cast<std::size_t>(b)].scenario.noise.enabled();
  });
  std::vector<Expected<SimulationResult>> runs(jobs.size(), Error{});
  // The step limit of a candidate is relative to the reference's steps on the same variant,
  // so the reference runs go first.
  auto run_jobs = [&](bool references) {
    pool.run(static_cast<int>(jobs.size()), [&](int j) {
      const Job& job = jobs[static_cast<std::size_t>(j)];
      if ((job.col < 0) != references) return;
      if (past(deadline) || interrupt_requested()) {
        runs[static_cast<std::size_t>(j)] = Error{ErrorCode::kTimeLimit, "skipped: time limit"};
        return;
      }
      long ref_steps = 0;
      for (std::size_t k = 0; k < jobs.size(); ++k)
        if (jobs[k].row == job.row && jobs[k].col < 0 && runs[k]) ref_steps = runs[k]->solver.steps;
      SimulatorOptions jo = obj.sim_options(references ? 0 : ref_steps);
      runs[static_cast<std::size_t>(j)] = obj.simulate_on(
          job.scenario, job.col < 0 ? ref : specs[static_cast<std::size_t>(job.col)].second, jo);
    }, order);
  };
  run_jobs(true);
  run_jobs(false);
  std::vector<const Metrics*> reference(out->validation.size(), nullptr);
  for (std::size_t j = 0; j < jobs.size(); ++j)
    if (jobs[j].col < 0 && runs[j]) reference[jobs[j].row] = &runs[j]->metrics;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (jobs[j].col < 0) continue;
    ValidationRow& r = out->validation[jobs[j].row];
    VariantOutcome& o = r.outcomes[static_cast<std::size_t>(jobs[j].col)];
    o.scenario = r.scenario;
    o.variant = r.variant;
    if (!runs[j]) {
      o.failure = runs[j].message();
      o.cost = kInf;
      continue;
    }
    o.ok = true;
    o.metrics = runs[j]->metrics;
    const Metrics* rm = reference[jobs[j].row];
    o.cost = rm ? obj.variant_cost(o.metrics, *rm) : kInf;
  }
  return Status::Ok();
}

/// Full-length step responses of every spec on a 5 ms grid (the paper's parameters first:
/// their step counts cap the others, as for the tasks).
void run_step_responses(const TuningProblem& problem, const TuningRunOptions& options,
                        const TuningObjective& obj, const Specs& specs, ThreadPool& pool,
                        TuningRunResult* out) {
  const auto deadline = deadline_of(options.optimizer);
  SimulatorOptions to = obj.sim_options(0);
  to.record_trajectory = true;
  to.residual_interval = 0.0;
  std::vector<std::pair<std::size_t, std::size_t>> step_jobs;
  out->steps.resize(options.step_scenarios.size());
  for (std::size_t s = 0; s < options.step_scenarios.size(); ++s) {
    out->steps[s].scenario = options.step_scenarios[s];
    out->steps[s].traces.resize(specs.size());
    for (std::size_t c = 0; c < specs.size(); ++c) step_jobs.push_back({s, c});
  }
  std::vector<Expected<SimulationResult>> step_runs(step_jobs.size(), Error{});
  auto run_steps = [&](bool paper) {
    pool.run(static_cast<int>(step_jobs.size()), [&](int j) {
      const auto [s, c] = step_jobs[static_cast<std::size_t>(j)];
      if ((c == 0) != paper) return;
      if (past(deadline) || interrupt_requested()) {
        step_runs[static_cast<std::size_t>(j)] = Error{ErrorCode::kTimeLimit, "skipped: time limit"};
        return;
      }
      const RobotModel* robot = problem.robot ? &*problem.robot : nullptr;
      auto sc = robot ? builtin_robot_scenario(options.step_scenarios[s], *robot)
                      : builtin_scenario(options.step_scenarios[s]);
      if (!sc) return;
      SimulatorOptions jo = to;
      if (!paper)
        for (std::size_t k = 0; k < step_jobs.size(); ++k)
          if (step_jobs[k].first == s && step_jobs[k].second == 0 && step_runs[k])
            jo.max_steps = obj.sim_options(step_runs[k]->solver.steps).max_steps;
      step_runs[static_cast<std::size_t>(j)] = obj.simulate_on(*sc, specs[c].second, jo);
    });
  };
  run_steps(true);
  run_steps(false);
  for (std::size_t j = 0; j < step_jobs.size(); ++j) {
    const auto [s, c] = step_jobs[j];
    StepTrace& tr = out->steps[s].traces[c];
    tr.label = specs[c].first;
    if (!step_runs[j]) {
      out->warnings.push_back(fmt::format("step response {} on {}: {}", tr.label,
                                          out->steps[s].scenario, step_runs[j].message()));
      continue;
    }
    const Trajectory& traj = step_runs[j]->trajectory;
    const std::size_t stride = 5;
    for (std::size_t k = 0; k < traj.t.size(); k += stride) tr.t.push_back(traj.t[k]);
    const int m = traj.theta.empty() ? 0 : static_cast<int>(traj.theta.front().size());
    for (int i = 0; i < m; ++i) {
      tr.theta.push_back(row(traj.theta, i, stride));
      tr.theta_bar.push_back(row(traj.theta_bar, i, stride));
      tr.r.push_back(row(traj.r, i, stride));
    }
  }
}

/// Tunes the main controller and (optionally) the PID baseline, at the same time when the
/// pool has threads to share.
Status tune_controllers(const TuningProblem& problem, const TuningRunOptions& options,
                        ThreadPool& pool, TuningRunResult* out,
                        std::shared_ptr<TuningObjective>* main_objective) {
  const bool want_pid = options.pid_baseline && problem.controller != ControllerKind::kPid;
  TuningProblem pid = problem;
  OptimizerOptions po = options.optimizer;
  if (want_pid) {
    set_pid_defaults(&pid);  // all 3m gains free from the paper's or pid_for_robot's gains
    if (!po.checkpoint_path.empty()) po.checkpoint_path += ".pid";
  }
  Expected<TunedController> main = Error{}, tuned_pid = Error{};
  const auto run_pid = [&] {
    tuned_pid = tune_one(pid, options, po, pool);
    show(options, "pid", "done");
  };
  if (want_pid && pool.threads() > 1) {
    std::thread t(run_pid);
    main = tune_one(problem, options, options.optimizer, pool, main_objective);
    show(options, to_string(problem.controller), "done");
    t.join();
  } else {
    main = tune_one(problem, options, options.optimizer, pool, main_objective);
    if (want_pid && main && !interrupt_requested()) run_pid();
  }
  if (!main) return main.error();
  out->main = std::move(*main);
  for (const auto& w : out->main.optimization.warnings) out->warnings.push_back(w);
  if (want_pid && tuned_pid) out->pid = std::move(*tuned_pid);
  // A PID baseline that could not start (not run after Ctrl-C) is an error like the main one.
  if (want_pid && !tuned_pid && !interrupt_requested()) return tuned_pid.error();
  return Status::Ok();
}

}  // namespace

Expected<TuningRunResult> run_tuning(const TuningProblem& problem, const TuningRunOptions& options) {
  const auto t0 = Clock::now();
  ERMCSI_RETURN_IF_ERROR(problem.Validate());
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  ERMCSI_RETURN_IF_ERROR(check_run_scenarios(problem, options));
  ERMCSI_RETURN_IF_ERROR(precheck_problem(problem));
  TuningRunOptions run = options;
  if (!run.optimizer.time_origin) run.optimizer.time_origin = t0;
  std::unique_ptr<ProgressBoard> board;
  if (run.optimizer.progress && !run.optimizer.progress_board) {
    board = std::make_unique<ProgressBoard>(isatty(STDERR_FILENO) == 1);
    run.optimizer.progress_board = board.get();
  }
  TuningRunResult out;
  out.problem = problem;
  out.options = options;
  out.versions = versions_string();
  if (problem.waive_osp)
    out.warnings.push_back(
        "OSP condition WAIVED (--waive-osp): the stability Proposition of section III-D does not "
        "cover these results");
  ThreadPool pool(run.optimizer.threads);
  std::shared_ptr<TuningObjective> objective;
  ERMCSI_RETURN_IF_ERROR(tune_controllers(problem, run, pool, &out, &objective));
  out.partial = out.main.optimization.partial || (out.pid && out.pid->optimization.partial) ||
                interrupt_requested();
  if (out.partial)
    out.partial_reason = out.main.optimization.partial ? out.main.optimization.partial_reason
                                                       : "interrupted (Ctrl-C)";
  // Held-out validation and step responses (skipped after Ctrl-C: the report says partial).
  if (!interrupt_requested() && (!run.validation.empty() || !run.step_scenarios.empty())) {
    show(run, "validation", "held-out runs");
    Specs specs = {{"paper " + to_string(problem.controller), out.main.paper_spec},
                   {"tuned " + to_string(problem.controller), out.main.tuned_spec}};
    if (out.pid) specs.push_back({"tuned pid", out.pid->tuned_spec});
    for (const auto& s : specs) out.validation_labels.push_back(s.first);
    ERMCSI_RETURN_IF_ERROR(run_validation(problem, run, *objective, specs, pool, &out));
    show(run, "validation", "step responses");
    run_step_responses(problem, run, *objective, specs, pool, &out);
  }
  if (board) board->finish();
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

std::string infeasibility_report(const TuningRunResult& result) {
  const OptimizationResult& o = result.main.optimization;
  if (o.found_feasible || o.partial) return {};
  std::string s = fmt::format(
      "no candidate of {} meets every requirement ({} evaluated)", to_string(result.problem.controller),
      o.computed + o.replayed);
  if (o.closest_x) {
    s += "; the closest,";
    for (std::size_t i = 0; i < o.names.size() && i < o.closest_x->size(); ++i)
      s += fmt::format(" {}={}", o.names[i], format_number((*o.closest_x)[i]));
    s += fmt::format(", violates by {:.3g} (sum of relative excesses): {}", o.closest_eval.violation,
                     o.closest_eval.reason);
  } else {
    s += "; none could even be simulated to the end: " + o.start_eval.reason;
  }
  return s;
}

std::string TuningRunResult::BriefReport() const {
  std::string s = fmt::format("{}: {}", to_string(problem.controller),
                              main.optimization.BriefReport());
  s += fmt::format("\n  J paper {:.6g} -> tuned {:.6g}", main.paper_cost, main.tuned_cost);
  if (pid)
    s += fmt::format("\npid: {}\n  J default pid {:.6g} -> tuned pid {:.6g}",
                     pid->optimization.BriefReport(), pid->paper_cost, pid->tuned_cost);
  for (const auto& w : warnings) s += "\nwarning: " + w;
  return s;
}

}  // namespace ermcsi
