#include "ermcsi/campaign/statistics.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <numeric>

#include "ermcsi/campaign/sampling.h"

namespace ermcsi {

double quantile_sorted(const std::vector<double>& sorted, double p) {
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

Interval wilson_interval(long k, long n, double confidence) {
  const double z = boost::math::quantile(boost::math::normal(), 0.5 + confidence / 2.0);
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

constexpr double kLevels[3] = {0.05, 0.5, 0.95};

// The percentile interval of B bootstrap replicates of the statistic in `replicates`.
Interval percentile_interval(double value, std::vector<double>* replicates, double confidence) {
  std::sort(replicates->begin(), replicates->end());
  const double a = (1.0 - confidence) / 2.0;
  return {value, quantile_sorted(*replicates, a), quantile_sorted(*replicates, 1.0 - a)};
}

}  // namespace

DistributionSummary summarize(const std::vector<double>& x, const BootstrapOptions& o) {
  DistributionSummary s;
  s.n = static_cast<long>(x.size());
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  const double n = static_cast<double>(s.n);
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  s.sd = s.n > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  s.min = sorted.front();
  s.max = sorted.back();
  // B resamples with replacement, indices from one seeded splitmix64 stream.
  std::vector<double> rep_mean(o.resamples), rep_q[3];
  for (auto& r : rep_q) r.resize(o.resamples);
  std::vector<double> resample(x.size());
  std::uint64_t state = splitmix64(o.seed ^ 0x424F4F54ULL);
  for (int b = 0; b < o.resamples; ++b) {
    double sum = 0.0;
    for (double& v : resample) {
      state = splitmix64(state);
      v = x[static_cast<size_t>(state % x.size())];  // modulo bias below n / 2^64
      sum += v;
    }
    rep_mean[b] = sum / n;
    std::sort(resample.begin(), resample.end());
    for (int k = 0; k < 3; ++k) rep_q[k][b] = quantile_sorted(resample, kLevels[k]);
  }
  s.mean = percentile_interval(mean, &rep_mean, o.confidence);
  Interval* q[3] = {&s.q05, &s.q50, &s.q95};
  for (int k = 0; k < 3; ++k)
    *q[k] = percentile_interval(quantile_sorted(sorted, kLevels[k]), &rep_q[k], o.confidence);
  return s;
}

}  // namespace ermcsi
