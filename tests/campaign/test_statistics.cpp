// Statistics of a campaign against closed forms and independent computations.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>

#include "ermcsi/campaign/sampling.h"
#include "ermcsi/campaign/statistics.h"

using namespace ermcsi;

TEST_CASE("quantile_sorted interpolates linearly between order statistics (type 7)") {
  const std::vector<double> x = {1, 2, 3, 4, 10};
  CHECK(quantile_sorted(x, 0.0) == 1.0);
  CHECK(quantile_sorted(x, 1.0) == 10.0);
  CHECK(quantile_sorted(x, 0.5) == 3.0);
  // h = 4 * 0.9 = 3.6 -> 4 + 0.6 * (10 - 4) = 7.6 (numpy.quantile's default gives the same)
  CHECK(quantile_sorted(x, 0.9) == Approx(7.6).epsilon(1e-15));
  CHECK(quantile_sorted({5.0}, 0.05) == 5.0);
}

TEST_CASE("wilson_interval matches the closed form and published values") {
  // k = 0: the interval is [0, z^2 / (n + z^2)]; for n = 10, z = 1.959964: 0.2775.
  const Interval a = wilson_interval(0, 10);
  CHECK(a.value == 0.0);
  CHECK(a.lower == 0.0);
  const double z = 1.959963984540054;
  CHECK(a.upper == Approx(z * z / (10 + z * z)).epsilon(1e-12));
  // Newcombe (1998), Table I, case 81/263: 0.2553 to 0.3662 (95 %).
  const Interval b = wilson_interval(81, 263);
  CHECK(b.lower == Approx(0.2553).margin(5e-5));
  CHECK(b.upper == Approx(0.3662).margin(5e-5));
  // Symmetric: k successes and n - k failures mirror each other.
  const Interval c = wilson_interval(3, 20), d = wilson_interval(17, 20);
  CHECK(c.lower == Approx(1.0 - d.upper).epsilon(1e-12));
}

TEST_CASE("summarize: moments exact, bootstrap intervals cover and are seeded") {
  std::vector<double> x(400);
  for (size_t i = 0; i < x.size(); ++i) x[i] = unit_from_bits(splitmix64(i + 7));  // U(0, 1)
  BootstrapOptions o;
  o.seed = 3;
  const DistributionSummary s = summarize(x, o);
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / 400.0;
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  CHECK(s.n == 400);
  CHECK(s.mean.value == Approx(mean).epsilon(1e-14));
  CHECK(s.sd == Approx(std::sqrt(ss / 399.0)).epsilon(1e-14));
  CHECK(s.min == *std::min_element(x.begin(), x.end()));
  // The bootstrap interval of the mean is close to the normal one, mean ± 1.96 sd / sqrt(n)
  // (for n = 400 the two agree to ~10 % of the half-width; 1000 resamples add ~5 %).
  const double half = 1.959964 * s.sd / 20.0;
  CHECK(s.mean.lower == Approx(mean - half).margin(0.2 * half));
  CHECK(s.mean.upper == Approx(mean + half).margin(0.2 * half));
  // Quantile intervals bracket the estimate and the true U(0,1) quantiles (within ~4 se).
  for (auto [q, p] : {std::pair{s.q05, 0.05}, {s.q50, 0.5}, {s.q95, 0.95}}) {
    CHECK(q.lower <= q.value);
    CHECK(q.value <= q.upper);
    CHECK(std::abs(q.value - p) < 4 * std::sqrt(p * (1 - p) / 400.0));
  }
  // Same seed, same bytes; another seed, another resampling.
  const DistributionSummary again = summarize(x, o);
  CHECK(again.q95.lower == s.q95.lower);
  o.seed = 4;
  CHECK(summarize(x, o).mean.lower != s.mean.lower);
}

TEST_CASE("summarize: one sample has zero spread and a degenerate interval") {
  const DistributionSummary s = summarize({2.5}, BootstrapOptions{});
  CHECK(s.sd == 0.0);
  CHECK(s.q05.lower == 2.5);
  CHECK(s.q95.upper == 2.5);
}
