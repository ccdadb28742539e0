// `ermcsi-tune robot-report`: the shipped robots' report — type 1 at the paper's parameters
// against a per-joint PID tuned with the same tuner, on the robot's point-to-point task under
// its URDF effort limits, each run with its convergence and sensitivity checks.
#include <fmt/format.h>

#include <iostream>

#include "cli_common.h"
#include "ermcsi/core/file_io.h"
#include "ermcsi/report/robot_report.h"
#include "ermcsi/robot/urdf_robot.h"
#include "ermcsi/tune/pid_defaults.h"
#include "ermcsi/tune/tuning_run.h"
#include "tune_commands.h"

namespace {

using namespace ermcsi;
constexpr const char* kTool = "ermcsi-tune";

struct ReportFlags {
  std::string robot, report, scenario = "point-to-point";
  long pid_evals = 40;
  int threads = 2;
};

// The per-joint PID tuned on the robot's task (the baseline a reviewer compares type 1 with).
Expected<TunedController> tune_pid(const RobotModel& robot, const ReportFlags& f) {
  TuningProblem p;
  p.robot = robot;
  p.design = DesignOptions::paper(robot.dof());
  p.scenarios = {TuningScenario{f.scenario, std::nullopt, {}, Aggregation::kMean, 1.0}};
  set_pid_defaults(&p);
  TuningRunOptions o;
  o.optimizer.max_evals = f.pid_evals;
  o.optimizer.threads = f.threads;
  o.pid_baseline = false;
  o.validation.clear();
  o.step_scenarios.clear();
  o.profile_step = 0.0;
  auto r = run_tuning(p, o);
  if (!r) return r.error();
  if (!r->main.optimization.found_feasible)
    return numerical_failure("PID tuning found no candidate that simulated successfully");
  return r->main;
}

Expected<RobotRun> run_one(const RobotModel& robot, const DesignResult& design,
                           const Scenario& task, const SimulatorOptions& o, RobotRun run) {
  auto r = simulate(ClosedLoopSpec{robot, design, run.spec, task}, o);
  if (!r) return r.error();
  ERMCSI_RETURN_IF_ERROR(r->outcome());
  run.result = std::move(*r);
  return run;
}

int robot_report(const ReportFlags& f, const std::string& command) {
  if (f.report.empty()) return cli::report_error(kTool, invalid_input("--report: is required"));
  if (const Status w = check_writable(f.report); !w.ok()) return cli::report_error(kTool, w.error());
  auto robot = load_urdf(f.robot, ChainOptions{});
  if (!robot) return cli::report_error(kTool, robot.error());
  auto task = builtin_robot_scenario(f.scenario, *robot, "--scenario");
  if (!task) return cli::report_error(kTool, task.error());
  auto design = synthesize(DesignOptions::paper(robot->dof()));
  if (!design) return cli::report_error(kTool, design.error());
  auto pid = tune_pid(*robot, f);
  if (!pid) return cli::report_error(kTool, pid.error());
  SimulatorOptions o;
  o.check_convergence = o.check_sensitivity = true;
  std::vector<RobotRun> runs;
  RobotRun t1{"type 1", "α, β, ε, ε0, d at the paper's values (section IV-E); C_E of the paper design "
              "(t_s = 0.3 s, ζ = 1, Q of section IV-C) for every joint",
              ControllerSpec::paper(ControllerKind::kType1), {}};
  RobotRun tp{"tuned PID",
              fmt::format("per-joint PID, {} gains tuned by `ermcsi-tune run` (NLopt + Ceres, "
                          "{} evaluations) on this task from M_ii-scaled defaults",
                          3 * robot->dof(), pid->optimization.evaluations),
              pid->tuned_spec, {}};
  for (RobotRun* r : {&t1, &tp}) {
    auto done = run_one(*robot, *design, *task, o, *r);
    if (!done) return cli::report_error(kTool, done.error());
    runs.push_back(std::move(*done));
  }
  const Status st = write_report_bundle(
      robot_report_files(*robot, f.robot, *task, o, runs, f.report, command));
  if (!st.ok()) return cli::report_error(kTool, st.error());
  for (const RobotRun& r : runs) std::cout << r.result.BriefReport() << "\n";
  std::cout << "wrote " << f.report << "\n";
  return cli::kExitOk;
}

}  // namespace

namespace ermcsi::cli {

std::function<int()> add_robot_report_command(CLI::App& app, const std::string& command) {
  auto f = std::make_shared<ReportFlags>();
  CLI::App* sub = app.add_subcommand(
      "robot-report", "Report type 1 against a tuned per-joint PID on a robot's point-to-point "
                      "task (reports/robots/<robot>/simulation.md)");
  sub->add_option("--robot", f->robot, "URDF file of the arm")->required();
  sub->add_option("--report", f->report, "Markdown report path")->required();
  sub->add_option("--scenario", f->scenario,
                  "point-to-point (default) | point-to-point-noise | hold");
  sub->add_option("--pid-evals", f->pid_evals,
                  "objective evaluations for tuning the PID, [2, 1e7] (default 40)");
  sub->add_option("--threads", f->threads, "threads for the PID tuning (default 2)");
  return [f, command]() { return robot_report(*f, command); };
}

}  // namespace ermcsi::cli
