// `ermcsi-tune run`: tune controller parameters over simulated trajectories (issue 5). Thin:
// flags → TuningConfig (embedded default or --config TOML, then flags on top) → run_tuning →
// JSON / text / Markdown report. Everything is validated before the first simulation.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli_common.h"
#include "ermcsi/config/design_file.h"
#include "ermcsi/config/tuning_config.h"
#include "ermcsi/robot/urdf_robot.h"
#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"
#include "ermcsi/core/file_io.h"
#include "ermcsi/core/interrupt.h"
#include "ermcsi/core/parse.h"
#include "ermcsi/report/tuning_report.h"
#include "ermcsi/tune/pid_defaults.h"
#include "ermcsi/tune/thread_pool.h"
#include "tune_commands.h"

namespace {

using namespace ermcsi;
constexpr const char* kTool = "ermcsi-tune";

struct RunFlags {
  std::string config, controller, scenarios, params, algorithm, local, refine, checkpoint, report;
  std::string robot, design, cost, joint_weights;
  std::vector<std::string> requirements;
  long max_evals = 0;
  double max_time = 0;
  unsigned long seed = 1;
  int threads = 0;
  bool resume = false, json = false, waive_osp = false, no_pid = false, no_report = false;
  bool no_validation = false;
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// The paper arm's PID gains, i.e. a PID base nobody set.
bool is_paper_pid(const ControllerSpec& spec) {
  const ControllerSpec paper = ControllerSpec::paper(ControllerKind::kPid);
  return spec.kp == paper.kp && spec.ki == paper.ki && spec.kd == paper.kd;
}

// --robot: tune for a URDF arm on its built-in tasks (the paper's scenarios need its arm);
// --design: with a fixed design file instead of one synthesized per candidate d.
Status apply_robot_flags(const RunFlags& f, const CLI::App& sub, TuningConfig* c) {
  if (sub.count("--design") && !sub.count("--robot"))
    return invalid_input("--design: needs --robot FILE.urdf (the paper's problem designs per d)");
  if (!sub.count("--robot")) return Status::Ok();
  auto robot = load_urdf(f.robot, ChainOptions{});
  if (!robot) return robot.error();
  TuningProblem& p = c->problem;
  p.robot = *robot;
  p.design = DesignOptions::paper(robot->dof());
  p.scenarios = {TuningScenario{"point-to-point", std::nullopt, {}, Aggregation::kMean, 1.0}};
  c->run.validation = {TuningScenario{"point-to-point", std::nullopt, {}, Aggregation::kMean, 1.0},
                       TuningScenario{"point-to-point-noise", std::nullopt, {},
                                      Aggregation::kMean, 1.0}};
  c->run.step_scenarios = {"point-to-point"};
  c->run.pid_baseline = true;
  if (sub.count("--design")) {
    auto d = load_design_file(f.design);
    if (!d) return d.error();
    p.fixed_design = std::move(*d);
    p.parameters.erase(std::remove_if(p.parameters.begin(), p.parameters.end(),
                                      [](const ParameterSpec& s) { return s.name == "d"; }),
                       p.parameters.end());
  }
  // A PID from --config whose gains are the paper arm's defaults or do not fit the robot: the
  // robot's defaults (pid_for_robot, all 3m gains free). A base given per joint is kept.
  if (p.controller == ControllerKind::kPid &&
      (static_cast<int>(p.base.kp.size()) != robot->dof() || is_paper_pid(p.base)))
    set_pid_defaults(&p);
  return Status::Ok();
}

/// --cost, --joint-weights, --require (which replaces the requirement set; "none" empties it).
Status apply_cost_flags(const RunFlags& f, const CLI::App& sub, TuningConfig* c) {
  CostWeights& w = c->problem.weights;
  if (sub.count("--cost")) {
    auto form = parse_iae_form(f.cost, "--cost");
    if (!form) return form.error();
    w.iae_form = *form;
  }
  if (sub.count("--joint-weights")) {
    auto v = parse_coefficient_list(f.joint_weights, "--joint-weights");
    if (!v) return v.error();
    w.joint_weights = *v;
    if (w.iae_form != IaeForm::kSum)
      return invalid_input("--joint-weights: applies to --cost sum only");
  }
  if (sub.count("--require")) {
    c->problem.requirements.clear();
    for (const auto& text : f.requirements) {
      if (text == "none") {
        if (f.requirements.size() > 1)
          return invalid_input("--require: 'none' cannot be combined with other requirements");
        continue;
      }
      auto r = parse_requirement(text, "--require");
      if (!r) return r.error();
      c->problem.requirements.push_back(*r);
    }
  }
  if (f.no_validation) {
    c->run.validation.clear();
    c->run.step_scenarios.clear();
  }
  return Status::Ok();
}

/// Applies the flags on top of the configuration. Errors name the flag.
Status apply_flags(const RunFlags& f, const CLI::App& sub, TuningConfig* c) {
  if (sub.count("--controller")) {
    auto k = parse_controller_kind(f.controller, "--controller");
    if (!k) return k.error();
    if (*k == ControllerKind::kGeneralized)
      return invalid_input("--controller: value 'generalized' is not tunable here (allowed: type1, "
                           "type2, ermcsi, mcs, pid)");
    if (*k != c->problem.controller) c->problem = default_problem_for(*k, c->problem);
  }
  if (f.waive_osp) c->problem.waive_osp = true;
  if (sub.count("--params")) {
    std::vector<ParameterSpec> params;
    for (const auto& name : split_list(f.params)) {
      if (name.empty()) return invalid_input("--params: empty parameter name in '" + f.params + "'");
      const ParameterSpec* existing = nullptr;
      for (const auto& p : c->problem.parameters)
        if (p.name == name) existing = &p;
      if (existing) {
        params.push_back(*existing);
      } else {
        auto spec = default_parameter(c->problem.controller, name, c->problem.base);
        if (!spec) return spec.error();
        params.push_back(*spec);
      }
    }
    c->problem.parameters = params;
  }
  if (sub.count("--scenarios")) {
    std::vector<TuningScenario> scen;
    for (const auto& name : split_list(f.scenarios)) {
      if (name.empty())
        return invalid_input("--scenarios: the scenario set is empty (or has an empty name)");
      auto builtin = c->problem.robot
                         ? builtin_robot_scenario(name, *c->problem.robot, "--scenarios")
                         : builtin_scenario(name, "--scenarios");
      if (!builtin) return builtin.error();
      const TuningScenario* existing = nullptr;
      for (const auto& s : c->problem.scenarios)
        if (s.scenario == name) existing = &s;
      scen.push_back(existing ? *existing
                              : TuningScenario{name, std::nullopt, {}, Aggregation::kMean, 1.0});
    }
    c->problem.scenarios = scen;
  }
  ERMCSI_RETURN_IF_ERROR(apply_cost_flags(f, sub, c));
  OptimizerOptions& o = c->run.optimizer;
  if (sub.count("--algorithm")) {
    auto a = parse_global_algorithm(f.algorithm, "--algorithm");
    if (!a) return a.error();
    o.global = *a;
  }
  if (sub.count("--local")) {
    auto a = parse_local_algorithm(f.local, "--local");
    if (!a) return a.error();
    o.local = *a;
  }
  if (sub.count("--refine")) {
    auto a = parse_refine_method(f.refine, "--refine");
    if (!a) return a.error();
    o.refine = *a;
  }
  if (sub.count("--max-evals")) {
    ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit(
        "--max-evals", f.max_evals, 2, limits::kMaxEvaluations, "kMaxEvaluations"));
    o.max_evals = f.max_evals;
  }
  if (sub.count("--max-time")) {
    ERMCSI_RETURN_IF_ERROR(require_in_range("--max-time", f.max_time, 0.0, 1e9));
    o.max_time = f.max_time;
  }
  if (sub.count("--seed")) o.seed = f.seed;
  if (sub.count("--threads")) {
    ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit("--threads", f.threads, 1,
                                                            limits::kMaxThreads, "kMaxThreads"));
    o.threads = f.threads;
  }
  if (sub.count("--checkpoint")) o.checkpoint_path = f.checkpoint;
  if (f.resume) {
    if (o.checkpoint_path.empty())
      return invalid_input("--resume: needs --checkpoint FILE (the file of the interrupted run)");
    if (!std::filesystem::exists(o.checkpoint_path))
      return invalid_input("--resume: checkpoint '" + o.checkpoint_path + "' does not exist");
    o.resume = true;
  }
  if (f.no_pid) c->run.pid_baseline = false;
  o.progress = isatty(STDERR_FILENO) == 1 && !f.json;
  return Status::Ok();
}

int run_tune(const RunFlags& f, const CLI::App& sub, const std::string& command) {
  TuningConfig config = default_tuning_config();
  if (!f.config.empty()) {
    auto c = load_tuning_config(f.config);
    if (!c) return cli::report_error(kTool, c.error());
    config = *c;
  }
  if (auto st = apply_robot_flags(f, sub, &config); !st.ok())
    return cli::report_error(kTool, st.error());
  if (auto st = apply_flags(f, sub, &config); !st.ok()) return cli::report_error(kTool, st.error());
  if (auto st = config.problem.Validate(); !st.ok()) return cli::report_error(kTool, st.error());
  if (auto st = config.run.Validate(); !st.ok()) return cli::report_error(kTool, st.error());
  // The paper's default problem reports into reports/paper/; anything else beside it.
  std::string report = f.report;
  const bool customised = !f.config.empty() || sub.count("--scenarios") || sub.count("--params") ||
                          config.problem.controller != ControllerKind::kType1 ||
                          config.problem.robot;
  if (report.empty() && !f.no_report)
    report = !customised ? "reports/paper/tuning.md"
             : config.problem.robot
                 ? fmt::format("reports/tuning-{}-{}.md", config.problem.robot->name(),
                               to_string(config.problem.controller))
                 : fmt::format("reports/tuning-{}.md", to_string(config.problem.controller));
  if (!report.empty())
    if (auto st = check_writable(report); !st.ok()) return cli::report_error(kTool, st.error());
  if (!config.run.optimizer.checkpoint_path.empty())
    if (auto st = check_writable(config.run.optimizer.checkpoint_path); !st.ok())
      return cli::report_error(kTool, st.error());
  // Say up front when the OSP condition cannot hold (type 2's G_P): stop unless waived.
  if (auto st = precheck_problem(config.problem); !st.ok())
    return cli::report_error(kTool, st.error());
  if (config.problem.waive_osp)
    std::fprintf(stderr, "%s: warning: OSP condition waived (--waive-osp); results are flagged\n",
                 kTool);

  install_interrupt_handler();
  auto result = run_tuning(config.problem, config.run);
  if (!result) return cli::report_error(kTool, result.error());
  result->command = command;
  // No candidate met the requirements: say how close the closest came, write no report.
  if (const std::string why = infeasibility_report(*result); !why.empty()) {
    std::fprintf(stderr, "%s: error: %s\n", kTool, why.c_str());
    return cli::kExitVerificationFailed;
  }
  if (!report.empty())
    if (auto st = write_report_bundle(render_tuning_report(*result, report)); !st.ok())
      return cli::report_error(kTool, st.error());
  std::cout << (f.json ? render_tuning_json(*result) : render_tuning_text(*result));
  if (!report.empty() && !f.json) std::cout << "report: " << report << "\n";
  if (result->partial) {
    std::fprintf(stderr, "%s: interrupted: partial result written%s\n", kTool,
                 config.run.optimizer.checkpoint_path.empty()
                     ? ""
                     : "; continue with the same flags plus --resume");
    return cli::kExitInterrupted;
  }
  return cli::kExitOk;
}

}  // namespace

namespace ermcsi::cli {

std::function<int()> add_run_command(CLI::App& app, const std::string& command) {
  auto flags = std::make_shared<RunFlags>();
  CLI::App* sub = app.add_subcommand(
      "run", "Tune controller parameters over simulated trajectories (NLopt global + local, "
             "Ceres refinement) within the stability conditions");
  sub->add_option("--config", flags->config, "TOML problem definition ([tune] table)");
  sub->add_option("--robot", flags->robot,
                  "URDF file of the arm: tune on its point-to-point task (shared alpha, beta)");
  sub->add_option("--design", flags->design,
                  "--robot: a design JSON of 'ermcsi-design synthesize --json' (d is then fixed)");
  sub->add_option("--controller", flags->controller, "type1 | type2 | ermcsi | mcs | pid");
  sub->add_option("--scenarios", flags->scenarios, "comma-separated built-in scenario names");
  sub->add_option("--params", flags->params,
                  "comma-separated free parameters (alpha,beta,eps,eps0,gamma,tau,d; pid: "
                  "kpN,kiN,kdN for joint N = 1..m, e.g. kp1,kp2,ki1,ki2,kd1,kd2)");
  sub->add_option("--algorithm", flags->algorithm, "global: GN_DIRECT_L | GN_CRS2_LM | GN_ISRES | none");
  sub->add_option("--local", flags->local, "local: LN_BOBYQA | LN_SBPLX | LN_COBYLA | none");
  sub->add_option("--refine", flags->refine, "Ceres refinement: central | ridders | none");
  sub->add_option("--max-evals", flags->max_evals, "objective calls over all stages (default 100)");
  sub->add_option("--max-time", flags->max_time,
                  "wall-time limit in s for the whole run: optimisation, profiles, validation (0 = "
                  "none)");
  sub->add_option("--seed", flags->seed, "seed of NLopt's generator (default 1)")->check(unsigned_integer());
  sub->add_option("--threads", flags->threads, "threads per candidate (default: all cores)");
  sub->add_option("--checkpoint", flags->checkpoint, "JSON-lines file of every evaluation");
  sub->add_flag("--resume", flags->resume, "replay --checkpoint and continue");
  sub->add_flag("--json", flags->json, "print the result as JSON");
  sub->add_option("--report", flags->report,
                  "Markdown report path (default reports/paper/tuning.md for the default problem)");
  sub->add_flag("--no-report", flags->no_report, "write no report");
  sub->add_flag("--waive-osp", flags->waive_osp,
                "tune although G_P can never be OSP (type 2); flagged in every output");
  sub->add_flag("--no-pid-baseline", flags->no_pid, "skip tuning the PID baseline");
  sub->add_flag("--no-validation", flags->no_validation,
                "skip the held-out validation runs and the step responses");
  sub->add_option("--cost", flags->cost,
                  "IAE term of the cost: sum (default: sum of the joints' IAE over the reference's "
                  "sum) | mean_joint_ratio (mean of per-joint IAE ratios)");
  sub->add_option("--joint-weights", flags->joint_weights,
                  "--cost sum: per-joint weights w1,...,wm, each [0, 1e6] (default all 1)");
  sub->add_option("--require", flags->requirements,
                  "requirement every candidate must meet on every variant, repeatable, replaces "
                  "the default (sink<=reference): KIND[J]<=BOUND with KIND sink | peak_torque | "
                  "saturated_fraction | windup | max_error | overshoot | settling_time, e.g. "
                  "peak_torque[2]<=20; 'none' for no requirement")
      ->take_all();
  return [flags, sub, command]() { return run_tune(*flags, *sub, command); };
}

}  // namespace ermcsi::cli
