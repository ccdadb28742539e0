// step_info against closed forms: the underdamped second-order step response (overshoot
// exp(−ζπ/√(1−ζ²)) at π/ω_d, rise and settling times found by bisection on the closed form), the
// first-order response (τ ln 9, τ ln 50), MATLAB's documented stepinfo example; steps down and
// offset in time; every undefined case; reference_steps of the paper's square wave and a quintic.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <functional>
#include <vector>

#include "ermcsi/sim/simulator.h"
#include "ermcsi/sim/step_info.h"

using namespace ermcsi;

namespace {

// Root of f on [a, b] where f(a), f(b) have opposite signs, to ~1e-15 s.
double bisect(const std::function<double(double)>& f, double a, double b) {
  const bool fa_positive = f(a) > 0.0;
  for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
    const double c = 0.5 * (a + b);
    ((f(c) > 0.0) == fa_positive ? a : b) = c;
  }
  return 0.5 * (a + b);
}

struct Samples {
  std::vector<double> t, y;
};

Samples sample(const std::function<double(double)>& y, double t0, double t1, double h) {
  Samples s;
  const long n = std::lround((t1 - t0) / h);
  for (long k = 0; k <= n; ++k) {
    s.t.push_back(t0 + static_cast<double>(k) * h);
    s.y.push_back(y(s.t.back()));
  }
  return s;
}

// Unit step response of ω²/(s² + 2ζωs + ω²), 0 < ζ < 1.
struct SecondOrder {
  double zeta, wn;
  double wd() const { return wn * std::sqrt(1.0 - zeta * zeta); }
  double operator()(double t) const {
    if (t <= 0.0) return 0.0;
    const double c = zeta / std::sqrt(1.0 - zeta * zeta);
    return 1.0 - std::exp(-zeta * wn * t) * (std::cos(wd() * t) + c * std::sin(wd() * t));
  }
  double peak_time() const { return M_PI / wd(); }
  double overshoot() const { return std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta)); }
  // y rises monotonically on (0, π/ω_d) (y' ∝ e^{−ζωt} sin ω_d t), so the level is crossed once.
  double reach(double level) const {
    return bisect([&](double t) { return (*this)(t)-level; }, 0.0, peak_time());
  }
  // |y − 1| peaks at t_k = kπ/ω_d with value e^{−ζω t_k}; after the last peak above the band it
  // falls through the band once before the next zero of y − 1 and stays below.
  double settling(double band) const {
    int k = 0;
    while (std::exp(-zeta * wn * (k + 1) * M_PI / wd()) > band) ++k;
    const double tk = k * M_PI / wd();
    return bisect([&](double t) { return std::abs((*this)(t)-1.0) - band; }, tk,
                  tk + M_PI / wd());
  }
};

}  // namespace

TEST_CASE("step_info: underdamped second order matches the closed forms", "[step_info]") {
  // ζ = 0.3, ω = 10 rad/s: 37.2 % overshoot; the |y − 1| peaks are e^{−0.988 k}, the last one
  // above 2 % (k = 3, 0.052) far from the band, so the settling crossing is steep.
  const SecondOrder g{0.3, 10.0};
  const double h = 1e-4;
  const Samples s = sample(g, 0.0, 4.0, h);
  auto info = step_info(s.t, s.y, StepSpec{0.0, 4.0, 0.0, 1.0});
  REQUIRE(info);
  CHECK(info->status == StepStatus::kSettled);
  // Linear interpolation of a crossing errs by <= h² max|y''| / (8 |y'|) ≈ 1e-8 · 100 / (8 · 2)
  // < 1e-7 s here; allow 1e-6 s.
  REQUIRE(info->rise_time);
  CHECK(*info->rise_time == Approx(g.reach(0.9) - g.reach(0.1)).margin(1e-6));
  REQUIRE(info->settling_time);
  CHECK(*info->settling_time == Approx(g.settling(0.02)).margin(1e-6));
  // The sampled peak is within h/2 of π/ω_d, so below the true one by <= ω² (h/2)² / 2 ≈ 1.3e-7.
  CHECK(info->overshoot_percent == Approx(100.0 * g.overshoot()).margin(1e-4));
  CHECK(info->peak == Approx(1.0 + g.overshoot()).margin(1e-6));
  CHECK(info->peak_time == Approx(g.peak_time()).margin(h / 2 + 1e-12));
  CHECK(info->undershoot_percent == 0.0);
  // e^{−ζω·4} ≈ 6e-6 of error left at the end.
  CHECK(std::abs(info->steady_state_error) < 1e-5);
}

TEST_CASE("step_info: a step down, offset in time, gives the same characteristics",
          "[step_info]") {
  const SecondOrder g{0.5, 4.0};
  // r jumps from 0.7 to -0.3 at t = 2: y = 0.7 − g(t − 2).
  const Samples s = sample([&](double t) { return 0.7 - g(t - 2.0); }, 0.0, 8.0, 1e-3);
  auto down = step_info(s.t, s.y, StepSpec{2.0, 8.0, 0.7, -0.3});
  const Samples u = sample(g, 0.0, 6.0, 1e-3);
  auto up = step_info(u.t, u.y, StepSpec{0.0, 6.0, 0.0, 1.0});
  REQUIRE(down);
  REQUIRE(up);
  REQUIRE(down->rise_time);
  REQUIRE(down->settling_time);
  // Same samples up to rounding of 0.7 − (·): the times agree to interpolation rounding.
  CHECK(*down->rise_time == Approx(*up->rise_time).margin(1e-9));
  CHECK(*down->settling_time == Approx(*up->settling_time).margin(1e-9));
  CHECK(down->overshoot_percent == Approx(up->overshoot_percent).margin(1e-9));
  CHECK(down->peak_time == Approx(up->peak_time).margin(1e-9));
  CHECK(down->peak == Approx(0.7 - up->peak).margin(1e-12));
  CHECK(*down->rise_time == Approx(g.reach(0.9) - g.reach(0.1)).margin(1e-5));
}

TEST_CASE("step_info: first order, τ ln 9 rise, τ ln 50 settling, no overshoot", "[step_info]") {
  const double tau = 0.25;
  const Samples s = sample([&](double t) { return 2.0 * (1.0 - std::exp(-t / tau)); }, 0.0, 3.0,
                           1e-4);
  auto info = step_info(s.t, s.y, StepSpec{0.0, 3.0, 0.0, 2.0});
  REQUIRE(info);
  REQUIRE(info->rise_time);
  REQUIRE(info->settling_time);
  // |y''| / |y'| = 1/τ: interpolation error <= h²/(8τ) ≈ 5e-9 s.
  CHECK(*info->rise_time == Approx(tau * std::log(9.0)).margin(1e-7));
  CHECK(*info->settling_time == Approx(tau * std::log(50.0)).margin(1e-7));
  CHECK(info->overshoot_percent == 0.0);
  CHECK(info->peak_time == Approx(3.0));  // monotone: the peak is the last sample
  CHECK(info->steady_state_error == Approx(2.0 * std::exp(-3.0 / tau)).epsilon(1e-9));
  // Tighter thresholds (5–95 %, 0.5 %): τ ln 19, τ ln 200.
  auto tight = step_info(s.t, s.y, StepSpec{0.0, 3.0, 0.0, 2.0}, StepInfoOptions{0.05, 0.95, 0.005});
  REQUIRE(tight);
  CHECK(*tight->rise_time == Approx(tau * std::log(19.0)).margin(1e-7));
  CHECK(*tight->settling_time == Approx(tau * std::log(200.0)).margin(1e-7));
}

TEST_CASE("step_info: MATLAB's stepinfo example tf([8 18 32],[1 6 14 24])", "[step_info]") {
  // MATLAB's documentation ("Numeric Values of Time-Domain System Characteristics") prints
  // RiseTime 0.2087, SettlingTime 3.4972, Overshoot 26.5302, Peak 1.6871, PeakTime 0.5987.
  // y(t) = H(0) + Σ N(p)/(p D'(p)) e^{pt} over the poles p (partial fractions of H(s)/s).
  const std::vector<std::complex<double>> poles = [] {
    // s³ + 6s² + 14s + 24 = (s + 4)(s² + 2s + 6).
    return std::vector<std::complex<double>>{{-4.0, 0.0}, {-1.0, std::sqrt(5.0)},
                                             {-1.0, -std::sqrt(5.0)}};
  }();
  const auto N = [](std::complex<double> s) { return 8.0 * s * s + 18.0 * s + 32.0; };
  const auto dD = [](std::complex<double> s) { return 3.0 * s * s + 12.0 * s + 14.0; };
  const auto y = [&](double t) {
    std::complex<double> v = 32.0 / 24.0;
    for (const auto& p : poles) v += N(p) / (p * dD(p)) * std::exp(p * t);
    return v.real();
  };
  REQUIRE(std::abs(y(0.0)) < 1e-12);  // the partial fractions are right
  const Samples s = sample(y, 0.0, 10.0, 1e-4);
  auto info = step_info(s.t, s.y, StepSpec{0.0, 10.0, 0.0, 32.0 / 24.0});
  REQUIRE(info);
  REQUIRE(info->rise_time);
  REQUIRE(info->settling_time);
  // MATLAB prints 4 decimals (±5e-5) of crossings interpolated on its own grid; allow 2e-4.
  CHECK(*info->rise_time == Approx(0.2087).margin(2e-4));
  CHECK(*info->settling_time == Approx(3.4972).margin(2e-4));
  // MATLAB's peak is a sample of its coarser grid (its PeakTime 0.5987 is 0.009 s off the true
  // one), so its overshoot is below the true one by y''·(0.009 s)²/2 ≈ 2e-4; check ours against
  // the true peak instead, found by bisection on y'(t) = Σ N(p)/D'(p) e^{pt}, and MATLAB's from
  // below.
  const auto dy = [&](double t) {
    std::complex<double> v = 0.0;
    for (const auto& p : poles) v += N(p) / dD(p) * std::exp(p * t);
    return v.real();
  };
  const double tp = bisect(dy, 0.4, 0.8);
  CHECK(info->peak_time == Approx(tp).margin(0.5e-4 + 1e-12));
  CHECK(info->peak == Approx(y(tp)).margin(1e-6));
  CHECK(info->overshoot_percent == Approx(100.0 * (y(tp) / (32.0 / 24.0) - 1.0)).margin(1e-4));
  CHECK(info->overshoot_percent >= 26.5302 - 0.5e-4);
  CHECK(info->overshoot_percent < 26.5302 + 0.02);
  CHECK(std::abs(info->peak_time - 0.5987) < 0.01);
}

TEST_CASE("step_info: undefined cases are statuses, never NaN", "[step_info]") {
  const Samples ramp = sample([](double t) { return 0.5 * t; }, 0.0, 1.0, 0.01);  // reaches 0.5
  SECTION("never reaches 90 %") {
    auto info = step_info(ramp.t, ramp.y, StepSpec{0.0, 1.0, 0.0, 1.0});
    REQUIRE(info);
    CHECK(info->status == StepStatus::kNotRisen);
    CHECK_FALSE(info->rise_time);
    CHECK_FALSE(info->settling_time);
    CHECK(info->steady_state_error == Approx(0.5));
  }
  SECTION("rises but is still outside the band at the end") {
    auto info = step_info(ramp.t, ramp.y, StepSpec{0.0, 1.0, 0.0, 0.52});
    REQUIRE(info);
    CHECK(info->status == StepStatus::kNotSettled);
    REQUIRE(info->rise_time);
    CHECK(*info->rise_time == Approx(0.8 * 0.52 / 0.5).margin(1e-12));
    CHECK_FALSE(info->settling_time);
  }
  SECTION("no step") {
    auto info = step_info(ramp.t, ramp.y, StepSpec{0.0, 1.0, 0.3, 0.3});
    REQUIRE(info);
    CHECK(info->status == StepStatus::kNoStep);
    CHECK_FALSE(info->rise_time);
  }
  SECTION("window with one sample or none") {
    auto one = step_info(ramp.t, ramp.y, StepSpec{0.995, 1.5, 0.0, 1.0});
    REQUIRE(one);
    CHECK(one->status == StepStatus::kTooShort);
    CHECK(one->steady_state_error == Approx(0.5));
    auto none = step_info(ramp.t, ramp.y, StepSpec{2.0, 3.0, 0.0, 1.0});
    REQUIRE(none);
    CHECK(none->status == StepStatus::kTooShort);
    CHECK(none->steady_state_error == 0.0);
  }
  SECTION("undershoot first (non-minimum phase)") {
    // y = 1 − (1 + 4t) e^{−2t}: y < 1 always, minimum 1 − 2e^{−1/2} at t = 1/4 (a sample).
    const Samples nmp =
        sample([](double t) { return 1.0 - (1.0 + 4.0 * t) * std::exp(-2.0 * t); }, 0.0, 6.0, 1e-3);
    auto info = step_info(nmp.t, nmp.y, StepSpec{0.0, 6.0, 0.0, 1.0});
    REQUIRE(info);
    CHECK(info->undershoot_percent == Approx(100.0 * (2.0 * std::exp(-0.5) - 1.0)).margin(1e-9));
    CHECK(info->overshoot_percent == 0.0);
    CHECK(info->status == StepStatus::kSettled);
  }
}

TEST_CASE("step_info: bad input is refused with the field", "[step_info]") {
  const std::vector<double> t{0.0, 1.0, 2.0}, y{0.0, 0.5, 1.0};
  CHECK(step_info(t, {0.0, 1.0}, StepSpec{0, 2, 0, 1}).message().find("samples") !=
        std::string::npos);
  CHECK(step_info({0.0, 1.0, 1.0}, y, StepSpec{0, 2, 0, 1}).message().find("increasing") !=
        std::string::npos);
  CHECK(step_info(t, {0.0, NAN, 1.0}, StepSpec{0, 2, 0, 1}).message().find("finite") !=
        std::string::npos);
  CHECK(step_info(t, y, StepSpec{1, 1, 0, 1}).message().find("step.end_time") !=
        std::string::npos);
  CHECK(step_info(t, y, StepSpec{0, 2, 0, 1}, StepInfoOptions{0.9, 0.1, 0.02})
            .message()
            .find("rise_low") != std::string::npos);
  CHECK(step_info(t, y, StepSpec{0, 2, 0, 1}, StepInfoOptions{0.1, 0.9, 0.0})
            .message()
            .find("settling_band") != std::string::npos);
}

TEST_CASE("reference_steps: the paper's square wave and a point-to-point quintic",
          "[step_info]") {
  const ReferenceSignal paper = ReferenceSignal::paper();
  // Joint 1: r = 1 from t = 0 (θ(0) = 0: a step 0 → 1), down at 1, up at 2, ... over 5 s.
  const auto j1 = reference_steps(paper.joints[0], 0.0, 5.0);
  REQUIRE(j1.size() == 5);
  CHECK(j1[0].start_time == 0.0);
  CHECK(j1[0].initial == 0.0);
  CHECK(j1[0].final == 1.0);
  CHECK(j1[0].end_time == 1.0);
  CHECK(j1[1].start_time == 1.0);
  CHECK(j1[1].initial == 1.0);
  CHECK(j1[1].final == 0.0);
  CHECK(j1[4].start_time == 4.0);
  CHECK(j1[4].end_time == 5.0);
  // Joint 2 is delayed by 0.5 s and starts at r = 0 = θ(0): no step at t = 0.
  const auto j2 = reference_steps(paper.joints[1], 0.0, 5.0);
  REQUIRE(j2.size() == 5);
  CHECK(j2[0].start_time == 0.5);
  CHECK(j2[0].final == 1.0);
  auto p2p = ReferenceSignal::point_to_point({0.0}, {0.5}, 2.0, 2.0);
  REQUIRE(p2p);
  const auto q = reference_steps(p2p->joints[0], 0.0, 10.0);
  REQUIRE(q.size() == 2);  // out at t = 2, back at t = 6 (the hold segments are no steps)
  CHECK(q[0].start_time == 2.0);
  CHECK(q[0].end_time == 6.0);
  CHECK(q[0].final == 0.5);
  CHECK(q[1].start_time == 6.0);
  CHECK(q[1].final == 0.0);
  CHECK(q[1].end_time == 10.0);
  JointReference sine;
  sine.kind = SignalKind::kSine;
  sine.offset = 0.0;
  CHECK(reference_steps(sine, 0.0, 5.0).empty());
  CHECK(reference_steps(sine, 0.2, 5.0).size() == 1);  // θ(0) = 0.2 ≠ r(0) = 0
}

TEST_CASE("trajectory_step_response: per joint over a recorded trajectory", "[step_info]") {
  // A synthetic trajectory: θ_1 follows the first-order response to every edge of the paper's
  // r_1; θ_2(t_k) = r_2(t_{k−1}): the delayed square, reached one sample after each edge.
  const ReferenceSignal paper = ReferenceSignal::paper();
  const double tau = 0.05;
  Trajectory tr;
  double theta1 = 0.0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * 1e-3;
    if (k > 0) {
      const double r = paper.value(0, (k - 1) * 1e-3);  // exact update of dθ/dt = (r − θ)/τ
      theta1 = r + (theta1 - r) * std::exp(-1e-3 / tau);
    }
    tr.t.push_back(t);
    Eigen::VectorXd th(2);
    th << theta1, paper.value(1, (k > 0 ? k - 1 : 0) * 1e-3);
    tr.theta.push_back(th);
  }
  auto resp = trajectory_step_response(tr, paper);
  REQUIRE(resp);
  REQUIRE(resp->size() == 2);
  const JointStepResponse& j1 = (*resp)[0];
  REQUIRE(j1.steps.size() == 3);  // 0 → 1 at 0, 1 → 0 at 1, 0 → 1 at 2
  // Interpolation error <= h²/(8τ) = 2.5e-6 s.
  for (const StepInfo& s : j1.steps) {
    REQUIRE(s.rise_time);
    CHECK(*s.rise_time == Approx(tau * std::log(9.0)).margin(5e-6));
  }
  CHECK(j1.summary.steps == 3);
  CHECK(j1.summary.settled == 3);
  REQUIRE(j1.summary.max_settling_time);
  CHECK(*j1.summary.max_settling_time == Approx(tau * std::log(50.0)).margin(5e-6));
  CHECK(j1.summary.max_overshoot_percent == 0.0);
  const JointStepResponse& j2 = (*resp)[1];
  CHECK(j2.summary.steps == 3);  // up at 0.5, down at 1.5, up at 2.5
  CHECK(j2.summary.max_abs_steady_state_error == 0.0);
  REQUIRE(j2.summary.max_rise_time);
  CHECK(*j2.summary.max_rise_time == Approx(0.8e-3).margin(1e-12));  // 10 % to 90 % of 1 ms
  Trajectory empty;
  CHECK_FALSE(trajectory_step_response(empty, paper));
}
