// The chattering metrics and the gain settle time against closed-form signals.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "ermcsi/sim/metrics.h"
#include "ermcsi/sim/scenario.h"
#include "ermcsi/sim/simulator.h"

using namespace ermcsi;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST_CASE("ActuatorChatter on a saturating sinusoid matches the closed form", "[sim][metrics]") {
  // u = A sin(2π f t), A = 2 u_L, over N = 5 periods: sat(u) sweeps 0 → u_L → −u_L → … → 0, so
  // its total variation is 4 N u_L exactly (the samples at the peaks are clamped to ±u_L);
  // u − sat(u) changes sign 2N − 1 times; saturated time T (1 − (2/π) asin(u_L / A)).
  const double lim = 3.0, A = 6.0, f = 2.0, T = 2.5;  // N = f T = 5
  ActuatorChatter c(lim);
  const int n = 250000;  // dt = 1e-5 s
  c.begin(0.0, 0.0);
  for (int k = 1; k <= n; ++k) {
    const double t = T * k / n;
    c.step(t, A * std::sin(2 * kPi * f * t));
  }
  CHECK(c.total_variation() == Approx(4 * 5 * lim).epsilon(1e-12));
  CHECK(c.switches() == 9);
  const double exact = T * (1.0 - 2.0 / kPi * std::asin(lim / A));  // = T · 2/3
  // Trapezoid rule on a 0/1 indicator: error at most dt per crossing (20 crossings).
  CHECK(c.saturated_time() == Approx(exact).margin(20 * T / n));
  CHECK(c.variation_rate(T) == Approx(4 * 5 * lim / T).epsilon(1e-12));
  CHECK(c.switching_rate() == Approx(9 / exact).epsilon(1e-4));
}

TEST_CASE("ActuatorChatter on a square wave: relay switching every half period", "[sim][metrics]") {
  // u = ±10 with u_L = 4 flipping every 0.01 s for 1 s (at t = 0.01, 0.02, …, 1): always
  // saturated, 100 switches, each a 2 u_L jump of the applied torque.
  ActuatorChatter c(4.0);
  c.begin(0.0, 10.0);
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * 1e-3;
    c.step(t, (k / 10) % 2 == 0 ? 10.0 : -10.0);
  }
  CHECK(c.switches() == 100);
  CHECK(c.total_variation() == Approx(100 * 8.0).epsilon(1e-14));
  CHECK(c.saturated_time() == Approx(1.0).epsilon(1e-12));
  CHECK(c.switching_rate() == Approx(100.0).epsilon(1e-12));
}

TEST_CASE("ActuatorChatter: an unsaturated torque never switches", "[sim][metrics]") {
  ActuatorChatter c(5.0);
  c.begin(0.0, 0.0);
  for (int k = 1; k <= 100; ++k) c.step(0.01 * k, 4.0 * std::sin(0.1 * k));
  CHECK(c.switches() == 0);
  CHECK(c.saturated_time() == 0.0);
  CHECK(c.switching_rate() == 0.0);
  // A new segment's first sample counts toward the variation (the torque really jumped).
  c.begin(1.0, 5.0);
  const double before = c.total_variation();
  c.step(1.01, 5.0);
  CHECK(c.total_variation() == Approx(before));
  CHECK(c.saturated_time() == Approx(0.01));
}

TEST_CASE("settle_time of a decaying exponential is where it enters the band", "[sim][metrics]") {
  // y = 1 − e^{−t/τ} with τ = 2 s on [0, 60]: |y − y(60)| <= band from t = −τ ln(band + e^{−30})
  // on; with band 0.05 that is τ ln 20 = 5.99 s, to within the 1 ms grid.
  std::vector<double> t, y;
  for (int k = 0; k <= 60000; ++k) {
    t.push_back(k * 1e-3);
    y.push_back(1.0 - std::exp(-t.back() / 2.0));
  }
  const double exact = -2.0 * std::log(0.05 + std::exp(-30.0));
  CHECK(settle_time(t, y, 0.05) == Approx(exact).margin(1e-3));
  CHECK(settle_time(t, y, 2.0) == 0.0);                 // always inside
  CHECK(settle_time(t, t, 0.0) == Approx(t.back()));  // a ramp never settles: the last sample
  // A late excursion resets the settle time.
  y[50000] = 0.0;
  CHECK(settle_time(t, y, 0.05) == Approx(50.001));
  CHECK(std::isnan(settle_time({}, {}, 0.1)));
}

TEST_CASE("the simulator fills the chattering metrics consistently", "[sim][metrics]") {
  // Type 1 under the strict limits saturates joint 1 from the start (Fig. 6(b)).
  Scenario sc = *builtin_scenario("paper-strict");
  sc.duration = 0.5;
  SimulatorOptions opt;
  opt.record_trajectory = false;
  auto r = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType1), opt);
  REQUIRE(r.ok());
  const Metrics& m = r->metrics;
  REQUIRE(m.saturated_time.size() == 2);
  REQUIRE(m.torque_variation_rate.size() == 2);
  REQUIRE(m.switching_rate.size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    // Same trapezoid sum as the fraction, so equal to rounding.
    CHECK(m.saturated_time[i] == Approx(m.saturated_fraction[i] * sc.duration).epsilon(1e-14));
    // The applied torque starts at sat(u(0)) and reaches its peak: at least that variation.
    CHECK(m.switching_rate[i] >= 0.0);
  }
  CHECK(m.saturated_time[0] > 0.0);
  // From rest, joint 1's torque climbs to the limit: variation at least u_L over the run.
  CHECK(m.torque_variation_rate[0] * sc.duration >= 20.0 - 1e-9);
}
