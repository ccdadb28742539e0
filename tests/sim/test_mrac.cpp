// The MRAC of eq. (3) against closed forms on a plant that meets its matching condition (one
// link, no gravity, viscous friction: θ̈ = (u − F θ̇)/J is linear with B = 1/J), and on the
// paper's arm.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>

#include "ermcsi/sim/mrac.h"
#include "ermcsi/sim/simulator.h"
#include "sim/closed_loop.h"

using namespace ermcsi;

namespace {

constexpr double kFriction = 0.05;  // F, N m s/rad
constexpr double kW = 4.0 / 0.3;    // ω_n of the t_s = 0.3 s model

// One link of the paper's first link (J = J_1 + m_1 r_1² = 0.06 kg m²), no payload, no gravity,
// a unit step r = 1 from t = 0, θ(0) = θ̄(0) = 0, torque limits far away.
Scenario linear_plant(double duration) {
  auto s = builtin_scenario("paper-normal");
  REQUIRE(s.ok());
  Scenario sc = *s;
  sc.arm.length = {0.3};
  sc.arm.com = {0.1};
  sc.arm.mass = {3.0};
  sc.arm.inertia = {0.03};
  sc.arm.payload = 0.0;
  sc.arm.gravity = 0.0;
  sc.arm.viscous_friction = {kFriction};
  sc.torque_limits = {1e9};
  JointReference step;
  step.kind = SignalKind::kStep;
  step.amplitude = 1.0;
  step.offset = 0.0;
  sc.reference.joints = {step};
  sc.duration = duration;
  return sc;
}

constexpr double kJ = 0.03 + 3.0 * 0.1 * 0.1;
double theta_bar(double t) { return 1.0 - (1.0 + kW * t) * std::exp(-kW * t); }
double dtheta_bar(double t) { return kW * kW * t * std::exp(-kW * t); }
double ddtheta_bar(double t) { return kW * kW * (1.0 - kW * t) * std::exp(-kW * t); }

// The reference model's response to r = A sin(Ωt) from rest, (θ̄, dθ̄/dt): the forced part
// A Im(H e^{iΩt}) with H = ω²/(ω + iΩ)², plus (c1 + c2 t) e^{−ωt} fitted to θ̄(0) = dθ̄/dt(0) = 0.
constexpr double kAmp = 0.5, kOmega = M_PI;
Eigen::Vector2d sine_model(double t) {
  using C = std::complex<double>;
  const C H = kW * kW / ((C(kW, kOmega)) * (C(kW, kOmega)));
  const C z = kAmp * H * std::exp(C(0.0, kOmega * t)), dz = C(0.0, kOmega) * z;
  const C z0 = kAmp * H, dz0 = C(0.0, kOmega) * z0;
  const double c1 = -z0.imag(), c2 = -dz0.imag() + kW * c1;
  const double ex = std::exp(-kW * t);
  return {z.imag() + (c1 + c2 * t) * ex, dz.imag() + (c2 - kW * (c1 + c2 * t)) * ex};
}

}  // namespace

TEST_CASE("MRAC nominal gains are the matching gains of the a-priori model", "[sim][mrac]") {
  // K = M0 [ω², 2ζω] − [0, F], K_r = M0 ω² for one joint (section II, eq. (3)); s scales both.
  auto spec = paper_closed_loop(linear_plant(1.0), ControllerSpec::paper(ControllerKind::kMrac));
  REQUIRE(spec.ok());
  MracParameters p;
  p.model_scale = 0.5;
  auto g = mrac_nominal_gains(spec->robot, spec->design.model, p, {0.0});
  REQUIRE(g.ok());
  CHECK(g->M0(0, 0) == Approx(0.5 * kJ).epsilon(1e-14));
  CHECK(g->K(0, 0) == Approx(0.5 * kJ * kW * kW).epsilon(1e-12));
  CHECK(g->K(0, 1) == Approx(0.5 * (kJ * 2.0 * kW - kFriction)).epsilon(1e-12));
  CHECK(g->K_r(0, 0) == Approx(0.5 * kJ * kW * kW).epsilon(1e-12));
  // A model whose θ row is not dθ/dt = θ̇ cannot be matched by any K.
  ReferenceModel bad = spec->design.model;
  bad.Abar(0, 0) = -1.0;
  auto refused = mrac_nominal_gains(spec->robot, bad, p, {0.0});
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.message().find("design: A_bar(1, 1)") == 0);
}

TEST_CASE("MRAC with the exact plant model follows the reference model exactly",
          "[sim][mrac]") {
  // Perfect matching and e(0) = 0: e stays 0, the δ gains stay 0, θ = θ̄ = 1 − (1 + ωt) e^{−ωt}
  // and u = J θ̄̈ + F θ̄̇. Tolerance 1e-7 rad (the default rtol with a restart at t = 0, as in the
  // reference-model closed-form test), 1e-5 N m on u (|u| <= J ω² = 10.7 N m).
  SimulatorOptions opt;
  auto r = simulate_paper(linear_plant(2.0), ControllerSpec::paper(ControllerKind::kMrac), opt);
  REQUIRE(r.ok());
  REQUIRE(r->completed());
  const Trajectory& tr = r->trajectory;
  double worst_theta = 0.0, worst_u = 0.0;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t[k];
    worst_theta = std::max(worst_theta, std::abs(tr.theta[k](0) - theta_bar(t)));
    worst_u = std::max(worst_u,
                       std::abs(tr.u[k](0) - (kJ * ddtheta_bar(t) + kFriction * dtheta_bar(t))));
  }
  CHECK(worst_theta < 1e-7);
  CHECK(worst_u < 1e-5);
  CHECK(r->metrics.iae[0] < 1e-7);
}

TEST_CASE("MRAC with a wrong model: V(e, K~) falls by exactly the integral of its derivative "
          "and the adaptation removes the tracking error", "[sim][mrac]") {
  // With the a-priori model at half the plant (s = 0.5) the ideal corrections are δK* = K0 − K*
  // = (s − 1) K* and δK_r* = K_r* − K_r0 = (1 − s) K_r*. For φ = δK_I − δK*, ψ = δK_r,I − δK_r*
  // (the integral parts of the δ laws) and b = 1/J,
  //   V = eᵀ P e + (b/α)(|φ|² + ψ²),   dV/dt = −eᵀ Q e − 2 b β y_E² (|x|² + r²) <= 0,
  // with y_E = C_E e, C_E = B_Eᵀ P (eqs. (13)–(15)). A sine reference keeps the loop excited,
  // so the fixed gains alone leave a lasting error that the adaptation must remove. Checks: V
  // never rises (beyond 1e-9 V(0), the solver's error), V(T) − V(0) equals −∫ dV/dt by the
  // trapezoid rule on the 1 ms grid (relative error O(h²) ~ 1e-5 of the drop; 1e-3 allowed),
  // and the last second's error is below a tenth of the error of the same loop with the
  // adaptation off (α = β = 1e-9).
  ControllerSpec c = ControllerSpec::paper(ControllerKind::kMrac);
  c.mrac.model_scale = 0.5;
  c.mrac.alpha = 2000.0;
  c.mrac.beta = 20.0;
  Scenario sc = linear_plant(20.0);
  sc.reference.joints[0].kind = SignalKind::kSine;
  sc.reference.joints[0].amplitude = kAmp;
  sc.reference.joints[0].period = 2.0 * M_PI / kOmega;
  auto spec = paper_closed_loop(sc, c);
  REQUIRE(spec.ok());
  auto r = simulate(*spec, SimulatorOptions{});
  REQUIRE(r.ok());
  REQUIRE(r->completed());
  const Eigen::MatrixXd& P = spec->design.P;
  const Eigen::MatrixXd& Q = spec->design.Q;
  const Eigen::MatrixXd& CE = spec->design.C_E;
  const double alpha = c.mrac.alpha, beta = c.mrac.beta, b = 1.0 / kJ;
  const Eigen::RowVector2d k_star(kJ * kW * kW, kJ * 2.0 * kW - kFriction);
  const double kr_star = kJ * kW * kW, s = c.mrac.model_scale;
  const Trajectory& tr = r->trajectory;
  REQUIRE(tr.kp_cols == 2);
  std::vector<double> V, dV;
  double model_error = 0.0;  // the closed form against the simulated reference model
  for (size_t k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t[k];
    const Eigen::Vector2d x(tr.theta[k](0), tr.dtheta[k](0));
    const Eigen::Vector2d e = sine_model(t) - x;
    model_error = std::max(model_error, std::abs(sine_model(t)(0) - tr.theta_bar[k](0)));
    const double y = (CE * e)(0), rr = tr.r[k](0);
    // kp = δK − K0 with δK = δK_I + β y xᵀ, so φ = kp + K0 − β y xᵀ − (s − 1)K* = kp − β y xᵀ + K*.
    const Eigen::RowVector2d kp(tr.kp[k](0), tr.kp[k](1));
    const Eigen::RowVector2d phi = kp - beta * y * x.transpose() + k_star;
    const double psi = tr.kf_dynamic[k](0) - (1.0 - s) * kr_star;
    V.push_back((e.transpose() * P * e)(0) + b / alpha * (phi.squaredNorm() + psi * psi));
    dV.push_back(-(e.transpose() * Q * e)(0) - 2.0 * b * beta * y * y * (x.squaredNorm() + rr * rr));
  }
  double rise = 0.0, integral = 0.0;
  for (size_t k = 1; k < V.size(); ++k) {
    rise = std::max(rise, V[k] - V[k - 1]);
    integral += 0.5 * (tr.t[k] - tr.t[k - 1]) * (dV[k] + dV[k - 1]);
  }
  INFO("V(0) = " << V.front() << ", V(T) = " << V.back() << ", integral " << integral
                 << ", largest rise " << rise);
  CHECK(model_error < 1e-7);
  CHECK(V.front() > 0.0);
  CHECK(rise <= 1e-9 * V.front());
  CHECK(V.back() - V.front() == Approx(integral).epsilon(1e-3));
  // Not much lower: one sine excites two of the three directions of (K, K_r) (θ, θ̇ and r are
  // combinations of sin and cos), so the gains do not converge to K*, K_r* and the parameter part
  // of V stays; the tracking error still dies out (below).
  CHECK(V.back() < V.front());

  ControllerSpec off = c;
  off.mrac.alpha = off.mrac.beta = 1e-9;
  auto fixed = simulate_paper(sc, off, SimulatorOptions{});
  REQUIRE(fixed.ok());
  const auto late_error = [](const Trajectory& t) {
    double e = 0.0;
    for (size_t k = 0; k < t.t.size(); ++k)
      if (t.t[k] >= 19.0) e = std::max(e, std::abs(sine_model(t.t[k])(0) - t.theta[k](0)));
    return e;
  };
  INFO("max |e| on [19, 20] s: adaptive " << late_error(tr) << " rad, fixed gains only "
                                          << late_error(fixed->trajectory) << " rad");
  CHECK(late_error(fixed->trajectory) > 1e-3);
  CHECK(late_error(tr) < 0.1 * late_error(fixed->trajectory));
}

TEST_CASE("MRAC on the paper's arm runs Fig. 5's scenario to the end", "[sim][mrac]") {
  // The arm is nonlinear (gravity, coupling, M(θ2)), so eq. (3) meets the matching condition
  // only approximately; the run must complete, stay bounded and track the square wave.
  SimulatorOptions opt;
  opt.record_trajectory = false;
  auto sc = builtin_scenario("paper-normal");
  REQUIRE(sc.ok());
  sc->duration = 4.0;
  auto r = simulate_paper(*sc, ControllerSpec::paper(ControllerKind::kMrac), opt);
  REQUIRE(r.ok());
  INFO(r->FullReport());
  REQUIRE(r->completed());
  CHECK(r->controller == "mrac");
  CHECK(r->metrics.has_gains);
  // The text summary names eq. (3)'s gains, K − δK on x and K_r + δK_r on r, not K_P, K_F.
  const std::string text = r->FullReport();
  CHECK(text.find("|K - deltaK| final") != std::string::npos);
  CHECK(text.find("|K_r + deltaK_r| final") != std::string::npos);
  CHECK(text.find("integrator part of deltaK_r final") != std::string::npos);
  CHECK(text.find("K_P") == std::string::npos);
  CHECK(text.find("K_F") == std::string::npos);
  for (int i = 0; i < 2; ++i) {
    CHECK(std::isfinite(r->metrics.iae[static_cast<size_t>(i)]));
    CHECK(r->metrics.max_abs_error[static_cast<size_t>(i)] < 1.0);
  }
}

TEST_CASE("MRAC parameters are validated naming the field", "[sim][mrac]") {
  ControllerSpec c = ControllerSpec::paper(ControllerKind::kMrac);
  CHECK(c.Validate(2).ok());
  c.mrac.alpha = 0.0;
  CHECK(c.Validate(2).message().find("mrac.alpha") == 0);
  c = ControllerSpec::paper(ControllerKind::kMrac);
  c.mrac.beta = std::nan("");
  CHECK(c.Validate(2).message().find("mrac.beta") == 0);
  c = ControllerSpec::paper(ControllerKind::kMrac);
  c.mrac.model_scale = -1.0;
  CHECK(c.Validate(2).message().find("mrac.model_scale") == 0);
  c = ControllerSpec::paper(ControllerKind::kMrac);
  c.mrac.posture = {0.1};
  CHECK(c.Validate(2).message().find("mrac.posture") == 0);
  c.mrac.posture = {0.1, INFINITY};
  CHECK(c.Validate(2).message().find("mrac.posture[2]") == 0);
  c = ControllerSpec::paper(ControllerKind::kMrac);
  c.d = 0.4;
  CHECK(c.Validate(2).message().find("d:") == 0);
  // make_controller cannot build it without the plant model, and says so.
  auto plain = make_controller(ControllerSpec::paper(ControllerKind::kMrac),
                               Eigen::MatrixXd::Zero(2, 4), {30.0, 11.0});
  REQUIRE_FALSE(plain.ok());
  CHECK(plain.message().find("make_mrac_controller") != std::string::npos);
  CHECK(parse_controller_kind("mrac", "--controller").value() == ControllerKind::kMrac);
}
