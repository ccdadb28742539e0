// Statistics of a campaign's samples: moments, quantiles with seeded percentile-bootstrap
// confidence intervals, and binomial proportions with Wilson score intervals.
#pragma once

#include <cstdint>
#include <vector>

namespace ermcsi {

/// An estimate and its confidence interval.
struct Interval {
  double value = 0.0, lower = 0.0, upper = 0.0;
};

/// Sample quantile of sorted data (type 7 of Hyndman & Fan: linear interpolation between order
/// statistics, h = (n − 1) p); p in [0, 1], n >= 1.
double quantile_sorted(const std::vector<double>& sorted, double p);

/// The Wilson score interval for k successes in n trials at level 1 − α (z = Φ⁻¹(1 − α/2)):
/// centre (p̂ + z²/2n)/(1 + z²/n), half-width z/(1 + z²/n) √(p̂(1 − p̂)/n + z²/4n²); n >= 1.
Interval wilson_interval(long k, long n, double confidence = 0.95);

struct BootstrapOptions {
  int resamples = 1000;        ///< B, [10, 1e6]
  double confidence = 0.95;    ///< (0, 1)
  std::uint64_t seed = 1;      ///< stream of the resampling indices
};

/// Mean, sample standard deviation (n − 1), extremes and the 5/50/95 % quantiles; the mean and
/// quantiles with percentile-bootstrap intervals (B resamples with replacement, each statistic's
/// α/2 and 1 − α/2 type-7 quantiles). Needs n >= 1 (sd = 0 for n = 1).
struct DistributionSummary {
  long n = 0;
  Interval mean, q05, q50, q95;
  double sd = 0.0, min = 0.0, max = 0.0;
};
DistributionSummary summarize(const std::vector<double>& x, const BootstrapOptions& options);

}  // namespace ermcsi
