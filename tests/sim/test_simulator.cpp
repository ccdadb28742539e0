#include <catch2/catch.hpp>

#include <cmath>

#include "ermcsi/sim/simulator.h"

using namespace ermcsi;

namespace {

Scenario short_scenario(const std::string& name, double duration) {
  auto s = builtin_scenario(name);
  REQUIRE(s.ok());
  Scenario sc = *s;
  sc.duration = duration;
  return sc;
}

double max_theta_diff(const SimulationResult& a, const SimulationResult& b) {
  double e = 0.0;
  REQUIRE(a.trajectory.t.size() == b.trajectory.t.size());
  for (size_t k = 0; k < a.trajectory.t.size(); ++k)
    e = std::max(e, (a.trajectory.theta[k] - b.trajectory.theta[k]).cwiseAbs().maxCoeff());
  return e;
}

}  // namespace

TEST_CASE("controller off: reference model follows the closed form and the free arm conserves "
          "energy", "[sim][simulator]") {
  // A PID with zero gains applies no torque: the arm swings under gravity alone (no friction),
  // while the reference model runs on its own.
  Scenario sc = short_scenario("paper-normal", 1.5);
  ControllerSpec pid = ControllerSpec::paper(ControllerKind::kPid);
  pid.kp = pid.ki = pid.kd = {0.0, 0.0};
  SimulatorOptions opt;
  auto r = simulate_paper(sc, pid, opt);
  REQUIRE(r.ok());
  const Trajectory& tr = r->trajectory;
  REQUIRE(tr.t.size() == 1501);
  // ζ = 1: θ̄ step response 1 − (1 + ω t) e^{−ω t}, ω = 4/0.3; joint 1 steps up at 0 and down
  // at 1, joint 2 steps up at 0.5. Tolerance 1e-7 rad: rtol 1e-12 with restarts at the edges.
  const double w = 4.0 / 0.3;
  const auto step = [w](double t) { return t <= 0 ? 0.0 : 1.0 - (1.0 + w * t) * std::exp(-w * t); };
  auto arm = PlanarArm::create(sc.arm);
  const double e0 = arm->potential_energy(Eigen::VectorXd::Zero(2));
  double worst_ref = 0.0, worst_energy = 0.0;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t[k];
    worst_ref = std::max(worst_ref, std::abs(tr.theta_bar[k](0) - (step(t) - step(t - 1.0))));
    worst_ref = std::max(worst_ref, std::abs(tr.theta_bar[k](1) - step(t - 0.5)));
    const double e = arm->kinetic_energy(tr.theta[k], tr.dtheta[k]) +
                     arm->potential_energy(tr.theta[k]);
    worst_energy = std::max(worst_energy, std::abs(e - e0));
  }
  CHECK(worst_ref < 1e-7);
  // The arm falls ~8 J worth of potential energy; total energy stays within 1e-6 J.
  CHECK(worst_energy < 1e-6);
  CHECK(r->metrics.peak_applied_torque[0] == 0.0);
}

TEST_CASE("default tolerances converge: type 2 on paper-normal within 1e-6 rad of a 100x tighter "
          "run", "[sim][simulator]") {
  Scenario sc = short_scenario("paper-normal", 1.2);
  SimulatorOptions opt;
  opt.check_convergence = true;
  auto r = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType2), opt);
  REQUIRE(r.ok());
  INFO(r->FullReport());
  CHECK(r->convergence_error >= 0.0);
  CHECK(r->convergence_error < 1e-6);
  // And it really tracks joint 2 closely (joint 1 saturates at 30 N m in the first swing).
  CHECK(r->metrics.iae[1] < 0.01);
}

TEST_CASE("default tolerances converge under strict limits: type 2, gamma 0.04, paper-strict, "
          "first 2 s", "[sim][simulator]") {
  // Joint 1 saturates after the step down at t = 1; the old defaults (rtol 1e-10, atols
  // 1e-13/1e-11/1e-14) were 2e-5 rad off a 100x tighter run at t = 1.515 s.
  Scenario sc = short_scenario("paper-strict", 2.0);
  ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType2);
  spec.filters.gamma = 0.04;
  SimulatorOptions opt;
  opt.check_convergence = true;
  auto r = simulate_paper(sc, spec, opt);
  REQUIRE(r.ok());
  INFO(r->FullReport());
  CHECK(r->convergence_error >= 0.0);
  CHECK(r->convergence_error < 1e-6);
}

TEST_CASE("default tolerances converge under strict limits: type 1, paper-strict-slow, 3.6 s",
          "[sim][simulator]") {
  // Joint 1 enters saturation and falls open loop until the joint-2 edge at 3.5 s; a timing
  // error at the saturation switch grows linearly there. The old defaults were 2.2e-6 rad off.
  Scenario sc = short_scenario("paper-strict-slow", 3.6);
  ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType1);
  spec.filters.gamma = 0.04;
  SimulatorOptions opt;
  opt.check_convergence = true;
  auto r = simulate_paper(sc, spec, opt);
  REQUIRE(r.ok());
  INFO(r->FullReport());
  CHECK(r->convergence_error >= 0.0);
  CHECK(r->convergence_error < 1e-6);
}

TEST_CASE("default tolerances converge on the strict-limit paper scenarios over 20 s",
          "[sim][simulator][long]") {
  // Issue 4: θ within 1e-6 rad of a 100x tighter run on the noise-free paper scenarios. The
  // worst measured at the defaults is 4.5e-7 rad (paper-strict, type 2, t = 1.51 s).
  for (const char* name : {"paper-strict", "paper-strict-slow"})
    for (ControllerKind kind : {ControllerKind::kType1, ControllerKind::kType2}) {
      ControllerSpec spec = ControllerSpec::paper(kind);
      spec.filters.gamma = 0.04;
      SimulatorOptions opt;
      opt.check_convergence = true;
      opt.record_trajectory = false;
      auto r = simulate_paper(*builtin_scenario(name), spec, opt);
      INFO(name << " " << to_string(kind));
      REQUIRE(r.ok());
      INFO(r->FullReport());
      CHECK(r->convergence_error < 1e-6);
    }
}

TEST_CASE("linear solvers and Jacobians agree", "[sim][simulator]") {
  Scenario sc = short_scenario("paper-normal", 0.6);
  SimulatorOptions opt;
  const ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType1);
  auto schur = simulate_paper(sc, spec, opt);
  opt.linear_solver = LinearSolverKind::kEigenDense;
  auto dense = simulate_paper(sc, spec, opt);
  opt.linear_solver = LinearSolverKind::kSundialsDense;
  auto stock = simulate_paper(sc, spec, opt);
  opt.jacobian = JacobianMode::kFiniteDifference;
  auto fd = simulate_paper(sc, spec, opt);
  for (const auto* r : {&schur, &dense, &stock, &fd}) {
    INFO((r->ok() ? std::string("ok") : r->message()));
    REQUIRE(r->ok());
  }
  // Different linear algebra changes rounding and hence step sequences; all must agree to the
  // accuracy of the default tolerances (1e-6 rad).
  CHECK(max_theta_diff(*schur, *dense) < 1e-6);
  CHECK(max_theta_diff(*schur, *stock) < 1e-6);
  CHECK(max_theta_diff(*schur, *fd) < 1e-6);
}

TEST_CASE("integral metrics equal an independent quadrature of the closed-form error",
          "[sim][simulator][metrics]") {
  // Gravity off and zero PID gains: the arm stays at θ = 0 (no torque), so e = θ̄ − θ = θ̄ is the
  // closed-form reference response and IAE, ISE, ITAE have an exact value, computed here by
  // 8-point Gauss–Legendre on 0.5 ms panels that never straddle a reference edge (error ~1e-15).
  Scenario sc = short_scenario("paper-normal", 2.0);
  sc.arm.gravity = 0.0;
  ControllerSpec pid = ControllerSpec::paper(ControllerKind::kPid);
  pid.kp = pid.ki = pid.kd = {0.0, 0.0};
  auto r = simulate_paper(sc, pid, SimulatorOptions());
  REQUIRE(r.ok());
  const double w = 4.0 / 0.3;
  const auto step = [w](double t) { return t <= 0 ? 0.0 : 1.0 - (1.0 + w * t) * std::exp(-w * t); };
  const auto e1 = [&](double t) { return step(t) - step(t - 1.0) + step(t - 2.0); };
  const auto e2 = [&](double t) { return step(t - 0.5) - step(t - 1.5); };
  static const double x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                              -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                              0.7966664774136267,  0.9602898564975363};
  static const double wt[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                               0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};
  double iae[2] = {0, 0}, ise[2] = {0, 0}, itae[2] = {0, 0};
  const double panel = 5e-4;
  for (int p = 0; p < 4000; ++p)
    for (int k = 0; k < 8; ++k) {
      const double t = (p + 0.5 + 0.5 * x[k]) * panel, q = 0.5 * panel * wt[k];
      const double e[2] = {e1(t), e2(t)};
      for (int i = 0; i < 2; ++i) {
        iae[i] += q * std::abs(e[i]);
        ise[i] += q * e[i] * e[i];
        itae[i] += q * t * std::abs(e[i]);
      }
    }
  for (int i = 0; i < 2; ++i) {
    INFO("joint " << i + 1 << ": IAE " << r->metrics.iae[i] << " vs " << iae[i]);
    // θ̄ itself is within 1e-7 rad (the closed-form test above), so over 2 s the integrals
    // agree to 2e-7 absolute; the quadrature rule adds far less.
    CHECK(std::abs(r->metrics.iae[static_cast<size_t>(i)] - iae[i]) < 2e-7);
    CHECK(std::abs(r->metrics.ise[static_cast<size_t>(i)] - ise[i]) < 2e-7);
    CHECK(std::abs(r->metrics.itae[static_cast<size_t>(i)] - itae[i]) < 4e-7);
    CHECK(r->metrics.control_effort[static_cast<size_t>(i)] == 0.0);
  }
  CHECK(std::abs(r->trajectory.theta.back()(0)) == 0.0);
}

TEST_CASE("sensitivity check: the noisy type-2 loop amplifies a 1e-10 rad perturbation, type 1 "
          "does not", "[sim][simulator]") {
  // The finding behind the paper-noise type-2 convergence error (issue 4): its θ differs by
  // ~1e-2 rad between tolerance levels because the loop itself amplifies rounding-sized
  // perturbations, which a perturbed initial angle at fixed tolerances reproduces.
  Scenario sc = short_scenario("paper-noise", 3.0);
  SimulatorOptions opt;
  opt.check_sensitivity = true;
  opt.record_trajectory = false;
  auto t1 = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType1), opt);
  auto t2 = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType2), opt);
  REQUIRE(t1.ok());
  REQUIRE(t2.ok());
  INFO("type 1 " << t1->sensitivity_error << " rad, type 2 " << t2->sensitivity_error << " rad");
  // Type 1 carries the perturbation at its own size (measured 1.0e-10 rad over 20 s); type 2
  // grows it by more than 1e5 within 3 s (measured 1.3e-2 rad).
  CHECK(t1->sensitivity_error < 1e-8);
  CHECK(t2->sensitivity_error > 1e-5);
  CHECK(t1->convergence_error < 0.0);  // not asked for
  // With the convergence check both runs of the comparison are the tighter ones, so type 1's
  // sensitivity is the perturbation itself (no numerical floor) while type 2's stays large,
  // of the order of its convergence error.
  opt.check_convergence = true;
  auto c1 = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType1), opt);
  auto c2 = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType2), opt);
  REQUIRE(c1.ok());
  REQUIRE(c2.ok());
  INFO("type 1 " << c1->sensitivity_error << ", type 2 " << c2->sensitivity_error
                 << " (convergence " << c2->convergence_error << ")");
  CHECK(c1->sensitivity_error < 1e-9);
  CHECK(c2->sensitivity_error > 1e-5);
  CHECK(c2->sensitivity_error > 0.1 * c2->convergence_error);
}

TEST_CASE("sensitivity perturbation is validated", "[sim][simulator]") {
  SimulatorOptions opt;
  for (double bad : {0.0, -1e-10, 2e-3, std::nan("")}) {
    opt.sensitivity_perturbation = bad;
    const Status st = opt.Validate();
    CHECK(!st.ok());
    CHECK(st.message().find("sensitivity_perturbation") != std::string::npos);
  }
}

namespace {

SimulatorOptions tighter_without_events(double factor) {
  SimulatorOptions o;
  o.saturation_events = false;
  o.rtol /= factor;
  o.atol_angle /= factor;
  o.atol_velocity /= factor;
  o.atol_error_state /= factor;
  o.atol_gain /= factor;
  return o;
}

}  // namespace

TEST_CASE("saturation events: paper-strict type 2 (gamma 0.04) with events agrees with a 100x "
          "tighter run without them", "[sim][simulator][events]") {
  // The first 2 s hold the joint-1 saturation after the step down at t = 1 s, where the error
  // of a run that steps across the kink is born (1e-6 rad: the simulator's accuracy target).
  Scenario sc = short_scenario("paper-strict", 2.0);
  ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType2);
  spec.filters.gamma = 0.04;
  SimulatorOptions on;
  on.saturation_events = true;
  auto a = simulate_paper(sc, spec, on);
  auto ref = simulate_paper(sc, spec, tighter_without_events(100.0));
  REQUIRE(a.ok());
  REQUIRE(ref.ok());
  INFO(a->FullReport() << ref->FullReport());
  REQUIRE(a->completed());
  CHECK(a->solver.saturation_events > 0);
  CHECK(ref->solver.saturation_events == 0);
  CHECK(max_theta_diff(*a, *ref) < 1e-6);
}

TEST_CASE("saturation events are located where |u| crosses the limit in a tight run without "
          "events", "[sim][simulator][events]") {
  // Each of the first switches after the step down at t = 1 s is bracketed independently: a
  // run without events at 100x tighter tolerances, stopped at t_s − δ and at t_s + δ, must have
  // |u_cmd| on either side of u_L there (inside before an entry, beyond it after; the reverse
  // for an exit), so the located time is within δ = 1e-8 s of the crossing. u_cmd moves by up
  // to ~4e9 N m/s here (the β = 1e9 gain on x_PE), so u itself is no measure of the timing.
  Scenario sc = short_scenario("paper-strict", 1.6);
  ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType2);
  spec.filters.gamma = 0.04;
  SimulatorOptions on;
  on.saturation_events = true;
  on.record_trajectory = false;
  auto a = simulate_paper(sc, spec, on);
  REQUIRE(a.ok());
  REQUIRE(a->completed());
  INFO(a->FullReport());
  const auto& sw = a->saturation_switches;
  REQUIRE(sw.size() >= 2);
  const std::vector<double> limits = {20.0, 7.3};
  const double delta = 1e-8;
  const auto u_at = [&](double t, int joint) {
    Scenario cut = sc;
    cut.duration = t;
    SimulatorOptions ref = tighter_without_events(100.0);
    ref.output_interval = t;  // the grid is {0, t}
    auto r = simulate_paper(cut, spec, ref);
    REQUIRE(r.ok());
    REQUIRE(r->completed());
    REQUIRE(r->trajectory.t.size() == 2);
    return r->trajectory.u_cmd.back()(joint);
  };
  int checked = 0;
  for (const SaturationSwitch& s : sw) {
    if (s.t < 1.0 || checked >= 3) continue;
    ++checked;
    const double lim = limits[static_cast<size_t>(s.joint)];
    const double before = u_at(s.t - delta, s.joint), after = u_at(s.t + delta, s.joint);
    INFO("switch at t = " << s.t << " s, joint " << s.joint + 1 << " to branch " << s.branch
                          << ": u_cmd(t - 1e-8) = " << before << ", u_cmd(t + 1e-8) = " << after);
    if (s.branch == 0) {
      CHECK(std::abs(before) > lim);
      CHECK(std::abs(after) < lim);
    } else {
      CHECK(s.branch * before < lim);
      CHECK(s.branch * after > lim);
    }
  }
  CHECK(checked == 3);
}

TEST_CASE("the Newton coefficient reaches CVODE: 0.01 and CVODE's 0.1 both converge, with "
          "different step sequences", "[sim][simulator]") {
  // Over the first 4 s of paper-strict (two saturated reference edges) type 1, both values
  // stay within the simulator's 1e-6 rad target of a run 100x tighter; their step counts
  // differ, so the option is not ignored (simulator.h gives the whole-run measurement).
  Scenario sc = short_scenario("paper-strict", 4.0);
  const ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType1);
  SimulatorOptions tight = tighter_without_events(100.0);
  SimulatorOptions cvode_default;
  cvode_default.newton_convergence_coefficient = 0.1;
  auto a = simulate_paper(sc, spec, SimulatorOptions{});
  auto b = simulate_paper(sc, spec, cvode_default);
  auto ref = simulate_paper(sc, spec, tight);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(ref.ok());
  INFO(a->FullReport() << b->FullReport());
  CHECK(a->solver.steps != b->solver.steps);
  CHECK(max_theta_diff(*a, *ref) < 1e-6);
  CHECK(max_theta_diff(*b, *ref) < 1e-6);
}
