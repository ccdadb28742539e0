#include <catch2/catch.hpp>

#include <cmath>

#include "ermcsi/sim/simulator.h"

using namespace ermcsi;

namespace {
Scenario cut(const std::string& name, double duration) {
  auto s = builtin_scenario(name);
  REQUIRE(s.ok());
  s->duration = duration;
  return *s;
}
bool finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

TEST_CASE("built-in scenarios are the paper's", "[sim][scenario]") {
  auto n = builtin_scenario("paper-normal");
  CHECK(n->torque_limits == std::vector<double>{30.0, 11.0});
  CHECK(n->settling_time == 0.3);
  CHECK(n->duration == 20.0);
  CHECK_FALSE(n->noise.enabled());
  CHECK(builtin_scenario("paper-strict")->torque_limits == std::vector<double>{20.0, 7.3});
  CHECK(builtin_scenario("paper-strict-slow")->settling_time == 0.35);
  auto noise = builtin_scenario("paper-noise");
  CHECK(noise->noise.velocity);
  CHECK(noise->noise.hold == 0.01);
  CHECK(noise->noise.velocity_sigma == Approx(2.0 / 3.0));
  CHECK(noise->noise.velocity_clip == 2.0);
  CHECK(builtin_scenario("paper-windup")->duration == 60.0);
  CHECK(builtin_scenario("paper-windup")->noise.velocity);
  CHECK(builtin_scenario("nope").message().find("paper-normal") != std::string::npos);
}

TEST_CASE("every controller runs on every scenario (short windows)", "[sim][scenario]") {
  for (const std::string& name : builtin_scenario_names())
    for (ControllerKind kind : {ControllerKind::kType1, ControllerKind::kType2,
                                ControllerKind::kErMcsi, ControllerKind::kMcs,
                                ControllerKind::kMrac, ControllerKind::kPid}) {
      INFO(name << " / " << to_string(kind));
      SimulatorOptions opt;
      opt.record_trajectory = false;
      auto r = simulate_paper(cut(name, 0.3), ControllerSpec::paper(kind), opt);
      REQUIRE(r.ok());
      const Metrics& m = r->metrics;
      CHECK(finite(m.iae));
      CHECK(finite(m.peak_commanded_torque));
      CHECK(m.peak_applied_torque[0] <= r->metrics.peak_commanded_torque[0] + 1e-12);
      // Applied torque never exceeds the limit; every controller pushes joint 1 up against gravity.
      const double limit = name.find("strict") != std::string::npos ? 20.0 : 30.0;
      CHECK(m.peak_applied_torque[0] <= limit);
      CHECK(m.peak_applied_torque[0] > 5.0);
      CHECK(m.saturated_fraction[0] >= 0.0);
      CHECK(m.saturated_fraction[0] <= 1.0);
      CHECK(m.has_gains == (kind != ControllerKind::kPid));
    }
}

TEST_CASE("noise runs are deterministic per seed", "[sim][noise]") {
  SimulatorOptions opt;
  opt.record_trajectory = false;
  opt.residual_interval = 0.01;
  Scenario sc = cut("paper-noise", 0.4);
  const ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType1);
  auto a = simulate_paper(sc, spec, opt), b = simulate_paper(sc, spec, opt);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->residuals == b->residuals);  // bit-identical
  CHECK(a->metrics.iae == b->metrics.iae);
  sc.noise.seed = 2;
  auto c = simulate_paper(sc, spec, opt);
  REQUIRE(c.ok());
  CHECK(c->residuals != a->residuals);
  CHECK(a->solver.restarts >= 39);  // a restart at every 10 ms noise hold
}

TEST_CASE("residual samples are θ̄ − θ on the requested grid", "[sim][simulator]") {
  SimulatorOptions opt;
  opt.residual_interval = 0.05;
  auto r = simulate_paper(cut("paper-normal", 0.5), ControllerSpec::paper(ControllerKind::kType2), opt);
  REQUIRE(r.ok());
  REQUIRE(r->residuals.size() == 2 * 10);
  // Grid t = 0.05 k, k = 1..10; the 1 ms trajectory holds the same instants (index 50 k).
  for (int k = 1; k <= 10; ++k)
    for (int j = 0; j < 2; ++j) {
      const auto& tr = r->trajectory;
      const double e = tr.theta_bar[50 * k](j) - tr.theta[50 * k](j);
      CHECK(r->residuals[j * 10 + k - 1] == Approx(e).margin(1e-12));
    }
}

TEST_CASE("sampled-data mode: 10 kHz PID is close to the continuous PID and bad rates are refused",
          "[sim][simulator]") {
  Scenario sc = cut("paper-normal", 0.5);
  const ControllerSpec pid = ControllerSpec::paper(ControllerKind::kPid);
  SimulatorOptions opt;
  auto cont = simulate_paper(sc, pid, opt);
  opt.sample_rate = 10000;
  auto samp = simulate_paper(sc, pid, opt);
  REQUIRE(cont.ok());
  REQUIRE(samp.ok());
  // A 0.1 ms hold delays a ~40 rad/s loop by ~0.05 ms: the θ difference is O(1e-3) rad at most.
  double e = 0;
  for (size_t k = 0; k < cont->trajectory.t.size(); ++k)
    e = std::max(e, (cont->trajectory.theta[k] - samp->trajectory.theta[k]).cwiseAbs().maxCoeff());
  CHECK(e < 5e-3);
  CHECK(e > 0.0);
  CHECK(samp->solver.restarts >= 4999);
  opt.sample_rate = 3;
  CHECK(simulate_paper(sc, pid, opt).message().find("sample_rate") == 0);
}

TEST_CASE("divergence and time limits end the run with a typed outcome and its time",
          "[sim][simulator]") {
  SimulatorOptions opt;
  opt.max_wall_seconds = 1e-3;
  auto r = simulate_paper(cut("paper-noise", 5.0), ControllerSpec::paper(ControllerKind::kType2), opt);
  REQUIRE(r.ok());
  CHECK(r->termination == Termination::kWallTimeLimit);
  CHECK(r->final_time < 5.0);
  CHECK(r->outcome().code() == ErrorCode::kTimeLimit);
  CHECK(r->termination_detail.find("too slow") == 0);
  CHECK(r->termination_detail.find("t = ") != std::string::npos);
  // Runaway: with the controller off the arm falls; a 0.5 rad runaway bound stops it with the
  // time at which it was crossed (free fall from horizontal: ~0.3 s) and the metrics so far.
  SimulatorOptions s;
  s.divergence_angle = 0.5;
  auto d = simulate_paper(cut("paper-normal", 2.0), ControllerSpec::paper(ControllerKind::kOff), s);
  REQUIRE(d.ok());
  CHECK(d->termination == Termination::kDiverged);
  CHECK(d->outcome().code() == ErrorCode::kNumericalFailure);
  CHECK(d->termination_detail.find("diverged at t = ") != std::string::npos);
  CHECK(d->final_time > 0.1);
  CHECK(d->final_time < 1.0);
  CHECK(d->metrics.max_abs_error[0] > 0.5);  // partial metrics up to the divergence
  CHECK(d->metrics.peak_applied_torque[0] == 0.0);
}

TEST_CASE("bad input is refused before any work, naming the field", "[sim][simulator]") {
  Scenario sc = cut("paper-normal", 1.0);
  const ControllerSpec spec;
  SimulatorOptions opt;
  sc.torque_limits[0] = -1;
  CHECK(simulate_paper(sc, spec, opt).message().find("torque_limits[1]") == 0);
  sc = cut("paper-normal", 0.0);
  CHECK(simulate_paper(sc, spec, opt).message().find("duration") == 0);
  sc = cut("paper-normal", 1.0);
  opt.rtol = std::nan("");
  CHECK(simulate_paper(sc, spec, opt).message().find("rtol") == 0);
}

TEST_CASE("corners of the tuner's box (alpha 1e3..1e9, beta 1e5..1e11, d 0.55..2) integrate",
          "[sim][simulator]") {
  // SciPy's LSODA fails at beta >= 1e10 (step 7e-11); CVODE BDF with the analytic Jacobian must
  // finish every corner, here over the first 0.5 s (the hardest, initial chattering window).
  for (double a : {1e3, 1e9})
    for (double b : {1e5, 1e11})
      for (double d : {0.55, 2.0}) {
        ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType2);
        spec.filters.alpha = a;
        spec.filters.beta = b;
        spec.d = d;
        SimulatorOptions opt;
        opt.record_trajectory = false;
        auto r = simulate_paper(cut("paper-normal", 0.5), spec, opt);
        INFO("alpha " << a << " beta " << b << " d " << d << ": "
                      << (r.ok() ? r->BriefReport() : r.message()));
        REQUIRE(r.ok());
        CHECK(r->solver.steps < 200000);
        CHECK(finite(r->metrics.iae));
      }
}

TEST_CASE("a three-link arm (recursive Newton-Euler) is simulated and tracks its references",
          "[sim][simulator]") {
  Scenario sc = *builtin_scenario("paper-normal");
  sc.duration = 2.0;
  sc.torque_limits = {40.0, 15.0, 5.0};
  sc.arm.length = {0.3, 0.2, 0.1};
  sc.arm.com = {0.1, 0.1, 0.05};
  sc.arm.mass = {3.0, 2.0, 0.5};
  sc.arm.inertia = {0.03, 0.02, 0.002};
  JointReference third = sc.reference.joints[1];
  third.delay = 1.0;
  third.amplitude = third.offset = 0.3;
  sc.reference.joints.push_back(third);
  SimulatorOptions opt;
  opt.check_convergence = true;
  auto r = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType1), opt);
  REQUIRE(r.ok());
  INFO(r->FullReport());
  REQUIRE(r->metrics.iae.size() == 3);
  CHECK(r->convergence_error < 1e-6);
  // Type 1 follows every joint's model closely once adapted (measured IAE 0.076, 0.019, 2.6e-6
  // rad s; joint 1 saturates on its first swing).
  for (double iae : r->metrics.iae) CHECK(iae < 0.2);
}
