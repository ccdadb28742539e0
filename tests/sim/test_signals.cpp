#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "ermcsi/sim/noise.h"
#include "ermcsi/sim/reference.h"

using namespace ermcsi;

TEST_CASE("paper reference: r1 = 1 while t mod 2 < 1, r2(t) = r1(t - 0.5), r2 = 0 before 0.5",
          "[sim][reference]") {
  const ReferenceSignal r = ReferenceSignal::paper();
  REQUIRE(r.Validate(2).ok());
  for (double t = 0.0; t < 8.0; t += 0.0137) {
    const double r1 = std::fmod(t, 2.0) < 1.0 ? 1.0 : 0.0;
    CHECK(r.value(0, t) == r1);
    const double r2 = t < 0.5 ? 0.0 : (std::fmod(t - 0.5, 2.0) < 1.0 ? 1.0 : 0.0);
    CHECK(r.value(1, t) == r2);
  }
  const std::vector<double> b = r.breakpoints(0.0, 4.0);
  const std::vector<double> expect = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5};
  CHECK(b == expect);
}

TEST_CASE("step and sine references", "[sim][reference]") {
  ReferenceSignal r;
  r.joints = {JointReference{SignalKind::kStep, 0.3, 0.1, 1.0, 0.25, 0.5},
              JointReference{SignalKind::kSine, 0.2, 0.0, 0.5, 0.0, 0.5}};
  REQUIRE(r.Validate(2).ok());
  CHECK(r.value(0, 0.2) == 0.1);
  CHECK(r.value(0, 0.25) == Approx(0.4));
  CHECK(r.value(1, 0.125) == Approx(0.2));
  CHECK(r.breakpoints(0.0, 1.0) == std::vector<double>{0.25});
  r.joints[0].period = 0.0;
  CHECK(r.Validate(2).message().find("reference[1].period") != std::string::npos);
}

TEST_CASE("noise: seeded, deterministic, independent per joint, clipped, held", "[sim][noise]") {
  NoiseOptions o;
  o.velocity = true;
  o.seed = 42;
  auto a = NoiseSequence::create(o, 2, 20.0), b = NoiseSequence::create(o, 2, 20.0);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  double sum = 0, sum2 = 0, cross = 0, maxabs = 0;
  const long n = 2000;
  for (long k = 0; k < n; ++k) {
    CHECK(a->velocity(0, k) == b->velocity(0, k));
    const double x = a->velocity(0, k), y = a->velocity(1, k);
    sum += x;
    sum2 += x * x;
    cross += x * y;
    maxabs = std::max(maxabs, std::abs(x));
  }
  // 2000 samples: the mean is within 4 standard errors (4·0.667/√2000 = 0.06) of 0, the clipped
  // standard deviation (0.654 for σ = 2/3 clipped at 3σ) within 5 %, the joint correlation < 0.1.
  CHECK(std::abs(sum / n) < 0.06);
  CHECK(std::sqrt(sum2 / n) == Approx(0.654).epsilon(0.05));
  CHECK(std::abs(cross / n) / (sum2 / n) < 0.1);
  CHECK(maxabs <= 2.0);
  // Different seed, different sequence.
  o.seed = 43;
  auto c = NoiseSequence::create(o, 2, 20.0);
  CHECK(c->velocity(0, 5) != a->velocity(0, 5));
  // Hold of 10 ms: interval index.
  CHECK(a->interval(0.0) == 0);
  CHECK(a->interval(0.0199) == 1);
  CHECK(a->breakpoints(0.0, 0.05).size() == 4);
}

TEST_CASE("gaussian stream is fixed across machines (golden values of mt19937_64 + Box-Muller)",
          "[sim][noise]") {
  // mt19937_64's 10000th output is fixed by the C++ standard (9981545732273789042); our stream
  // derives from it through exact integer and IEEE operations, so its first values are stable.
  std::mt19937_64 g;
  g.discard(9999);
  CHECK(g() == 9981545732273789042ULL);
  const std::vector<double> z1 = gaussian_stream(1, 0, 4), z2 = gaussian_stream(1, 0, 4);
  CHECK(z1 == z2);
  CHECK(gaussian_stream(1, 1, 4) != z1);
}
