// The per-joint PID for a robot model: parameter names for m joints, the inertia-scaled default
// gains of pid_for_robot, and a PID tuning objective on the PUMA 560's point-to-point task.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "ermcsi/robot/urdf_robot.h"
#include "ermcsi/sim/scenario.h"
#include "ermcsi/tune/pid_defaults.h"
#include "ermcsi/tune/tuning_problem.h"
#include "ermcsi/tune/tuning_run.h"

using namespace ermcsi;

namespace {

RobotModel puma() {
  auto robot = load_urdf(std::string(ERMCSI_SOURCE_DIR) + "/robots/puma560.urdf", ChainOptions{});
  INFO((robot.ok() ? std::string() : robot.message()));
  REQUIRE(robot.ok());
  return *robot;
}

// A six-joint PID base with distinct gains per joint.
ControllerSpec six_joint_pid() {
  ControllerSpec s = ControllerSpec::paper(ControllerKind::kPid);
  s.kp = {100, 200, 300, 400, 500, 600};
  s.ki = {10, 20, 30, 40, 50, 60};
  s.kd = {1, 2, 3, 4, 5, 6};
  return s;
}

// The PID problem for the PUMA on a short point-to-point window (hold, then half the move).
TuningProblem puma_pid_problem(double duration) {
  TuningProblem p;
  p.robot = puma();
  p.design = DesignOptions::paper(p.robot->dof());
  p.scenarios = {TuningScenario{"point-to-point", duration, {}, Aggregation::kMean, 1.0}};
  set_pid_defaults(&p);
  return p;
}

}  // namespace

TEST_CASE("PID parameter names: kp1..kpm, ki1..kim, kd1..kdm, the paper's six for two joints",
          "[tune]") {
  const std::vector<std::string> paper = {"kp1", "kp2", "ki1", "ki2", "kd1", "kd2"};
  CHECK(parameter_names(ControllerKind::kPid) == paper);
  CHECK(parameter_names(ControllerKind::kPid, 2) == paper);
  const auto six = parameter_names(ControllerKind::kPid, 6);
  REQUIRE(six.size() == 18);
  CHECK(six.front() == "kp1");
  CHECK(six[5] == "kp6");
  CHECK(six[6] == "ki1");
  CHECK(six[11] == "ki6");
  CHECK(six.back() == "kd6");
  const auto twelve = parameter_names(ControllerKind::kPid, 12);
  CHECK(std::find(twelve.begin(), twelve.end(), "kd12") != twelve.end());
  // Other kinds do not depend on the joint count.
  CHECK(parameter_names(ControllerKind::kType1, 6) == parameter_names(ControllerKind::kType1));
}

TEST_CASE("a six-joint PID parses kp6, ki6, kd6 and refuses kp7, naming it", "[tune]") {
  const ControllerSpec base = six_joint_pid();
  auto kp6 = default_parameter(ControllerKind::kPid, "kp6", base);
  REQUIRE(kp6.ok());
  CHECK(kp6->name == "kp6");
  CHECK(kp6->start == 600);
  CHECK(kp6->lower == 1.0);
  CHECK(kp6->upper == 1e5);
  CHECK(kp6->scale == ParameterScale::kLog);
  auto ki6 = default_parameter(ControllerKind::kPid, "ki6", base);
  REQUIRE(ki6.ok());
  CHECK(ki6->start == 60);
  CHECK(ki6->lower == 1.0);
  CHECK(ki6->upper == 1e6);
  auto kd6 = default_parameter(ControllerKind::kPid, "kd6", base);
  REQUIRE(kd6.ok());
  CHECK(kd6->start == 6);
  CHECK(kd6->lower == 0.01);
  CHECK(kd6->upper == 1e4);

  auto kp7 = default_parameter(ControllerKind::kPid, "kp7", base);
  REQUIRE_FALSE(kp7.ok());
  CHECK(kp7.error().code == ErrorCode::kInvalidInput);
  CHECK_THAT(kp7.message(), Catch::Contains("'kp7'") && Catch::Contains("joint 7") &&
                                Catch::Contains("6 joints") && Catch::Contains("kd6"));
  for (const char* bad : {"kp0", "kp06", "kpx", "kp", "kq1", "kp65"}) {
    INFO(bad);
    CHECK_FALSE(default_parameter(ControllerKind::kPid, bad, base).ok());
  }

  ControllerSpec spec = base;
  REQUIRE(apply_parameter(&spec, "kd6", 7.5).ok());
  CHECK(spec.kd[5] == 7.5);
  REQUIRE(apply_parameter(&spec, "ki1", 11.0).ok());
  CHECK(spec.ki[0] == 11.0);
  const Status st = apply_parameter(&spec, "kp7", 1.0);
  REQUIRE_FALSE(st.ok());
  CHECK_THAT(st.message(), Catch::Contains("kp7"));
}

TEST_CASE("the paper's two-joint PID bounds and starts are unchanged", "[tune]") {
  const ControllerSpec paper = ControllerSpec::paper(ControllerKind::kPid);
  auto kp1 = default_parameter(ControllerKind::kPid, "kp1", paper);
  REQUIRE(kp1.ok());
  CHECK(kp1->lower == 1.0);
  CHECK(kp1->upper == 1e5);
  CHECK(kp1->start == 600.0);
  auto kd2 = default_parameter(ControllerKind::kPid, "kd2", paper);
  REQUIRE(kd2.ok());
  CHECK(kd2->lower == 0.01);
  CHECK(kd2->upper == 1e4);
  CHECK(kd2->start == 5.0);
  CHECK_FALSE(default_parameter(ControllerKind::kPid, "kp3", paper).ok());
}

TEST_CASE(
    "pid_for_robot on the PUMA 560: positive gains proportional to M_ii at the start "
    "posture",
    "[tune]") {
  const RobotModel robot = puma();
  const int m = robot.dof();
  REQUIRE(m == 6);
  auto hold = builtin_robot_scenario("hold", robot);
  REQUIRE(hold.ok());
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(hold->initial_theta.data(), m);
  const Eigen::MatrixXd M = robot.mass_matrix(q);
  const double wn = kPaperNaturalFrequency;
  const ControllerSpec spec = pid_for_robot(robot, wn);
  CHECK(spec.kind == ControllerKind::kPid);
  CHECK(spec.Validate(m).ok());
  REQUIRE(spec.kp.size() == 6);
  for (int i = 0; i < m; ++i) {
    const std::size_t I = static_cast<std::size_t>(i);
    INFO("joint " << i + 1 << ": M_ii = " << M(i, i));
    CHECK(spec.kp[I] > 0);
    CHECK(spec.ki[I] > 0);
    CHECK(spec.kd[I] > 0);
    CHECK(spec.kp[I] == Approx(M(i, i) * wn * wn).epsilon(1e-12));
    CHECK(spec.kd[I] == Approx(2.0 * M(i, i) * wn).epsilon(1e-12));
    CHECK(spec.ki[I] == Approx(spec.kp[I] * wn / 10.0).epsilon(1e-12));
    // Each gain over M_ii is the same for every joint.
    CHECK(spec.kp[I] / M(i, i) == Approx(spec.kp[0] / M(0, 0)).epsilon(1e-12));
    // The default box holds the start, a decade either side, even for the light wrist.
    for (const char* g : {"kp", "ki", "kd"}) {
      auto p = default_parameter(ControllerKind::kPid, g + std::to_string(i + 1), spec);
      REQUIRE(p.ok());
      CHECK(p->lower <= p->start / 10.0);
      CHECK(p->upper >= p->start * 10.0);
      CHECK(p->Validate().ok());
    }
  }
  // The base joint carries the arm, the last wrist joint only its flange.
  CHECK(spec.kp[0] > 100.0 * spec.kp[5]);
  // kp and ki scale with ω_n², ω_n³; kd with ω_n; ζ only enters kd.
  const ControllerSpec fast = pid_for_robot(robot, 2.0 * wn, 0.5);
  CHECK(fast.kp[1] == Approx(4.0 * spec.kp[1]).epsilon(1e-12));
  CHECK(fast.ki[1] == Approx(8.0 * spec.ki[1]).epsilon(1e-12));
  CHECK(fast.kd[1] == Approx(spec.kd[1]).epsilon(1e-12));
}

TEST_CASE("a PID for a robot is a valid tuning problem with all 3m gains free", "[tune]") {
  TuningProblem p = puma_pid_problem(2.0);
  CHECK(p.controller == ControllerKind::kPid);
  CHECK(reference_natural_frequency(p) == Approx(4.0 / 0.3).epsilon(1e-12));
  const Status st = p.Validate();
  INFO(st.message());
  CHECK(st.ok());
  REQUIRE(p.parameters.size() == 18);
  CHECK(p.parameters[5].name == "kp6");
  CHECK(p.parameters[5].start == p.base.kp[5]);
  CHECK(precheck_problem(p).ok());
  // A 2-joint base does not fit the six-joint robot; kp7 does not name one of its joints.
  TuningProblem wrong = p;
  wrong.base = ControllerSpec::paper(ControllerKind::kPid);
  CHECK_FALSE(wrong.Validate().ok());
  wrong = p;
  wrong.parameters.push_back({"kp7", 1.0, 10.0, 2.0, ParameterScale::kLog});
  const Status st7 = wrong.Validate();
  REQUIRE_FALSE(st7.ok());
  CHECK_THAT(st7.message(), Catch::Contains("kp7"));
  // Without a robot the defaults are the paper's PID.
  TuningProblem paper = TuningProblem::paper_default(ControllerKind::kType1);
  set_pid_defaults(&paper);
  CHECK(paper.base.kp == ControllerSpec::paper(ControllerKind::kPid).kp);
  CHECK(paper.parameters.size() == 6);
}

TEST_CASE("PID tuning objective on the PUMA 560 point-to-point task gives a finite cost",
          "[tune]") {
  const TuningProblem p = puma_pid_problem(2.0);
  auto obj = TuningObjective::create(p, 2);
  INFO((obj.ok() ? std::string() : obj.message()));
  REQUIRE(obj.ok());
  const TuningObjective& o = **obj;
  REQUIRE(o.space().size() == 18);
  const std::vector<double> x0 = o.space().start();
  CHECK(o.precheck(x0).empty());
  double cost = 0;
  const auto outcomes = o.evaluate_spec(o.spec_for(x0), 2, &cost);
  REQUIRE(outcomes.size() == 1);
  INFO(outcomes[0].failure);
  CHECK(outcomes[0].ok);
  CHECK(std::isfinite(cost));
  CHECK(cost > 0);
  // The short optimiser run through the same objective.
  OptimizerOptions opt;
  opt.max_evals = 4;
  opt.local = LocalAlgorithm::kNone;
  opt.refine = RefineMethod::kNone;
  opt.threads = 2;
  auto r = optimize(o.space(), o, opt);
  INFO((r.ok() ? std::string() : r.message()));
  REQUIRE(r.ok());
  CHECK(r->found_feasible);
  CHECK(std::isfinite(r->best_eval.cost));
  CHECK(r->best_eval.cost <= cost);
}

TEST_CASE("run_tuning for a robot tunes the PID baseline too, with all 3m gains free", "[tune]") {
  TuningProblem p;
  p.robot = puma();
  p.design = DesignOptions::paper(p.robot->dof());
  p.scenarios = {TuningScenario{"point-to-point", 1.0, {}, Aggregation::kMean, 1.0}};
  p.parameters = {*default_parameter(ControllerKind::kType1, "d", p.base)};
  TuningRunOptions ro;
  ro.validation.clear();
  ro.step_scenarios.clear();
  ro.profile_step = 0.0;
  ro.optimizer.max_evals = 2;
  ro.optimizer.global = GlobalAlgorithm::kNone;
  ro.optimizer.local = LocalAlgorithm::kNone;
  ro.optimizer.refine = RefineMethod::kNone;
  ro.optimizer.threads = 2;
  auto r = run_tuning(p, ro);
  INFO((r.ok() ? std::string() : r.message()));
  REQUIRE(r.ok());
  REQUIRE(r->pid.has_value());
  CHECK(r->pid->kind == ControllerKind::kPid);
  CHECK(r->pid->parameters.size() == 18);
  CHECK(r->pid->paper_spec.kp == pid_for_robot(*p.robot, kPaperNaturalFrequency).kp);
  CHECK(std::isfinite(r->pid->paper_cost));
  for (const auto& w : r->warnings) CHECK_THAT(w, !Catch::Contains("PID baseline"));
  // Validation and step scenarios are checked against the robot before anything runs.
  ro.step_scenarios = {"paper-normal"};
  auto bad = run_tuning(p, ro);
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.message(), Catch::Contains("paper-normal") && Catch::Contains("puma560"));
}
