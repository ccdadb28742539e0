#include "ermcsi/sim/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ermcsi {

double least_squares_slope(const std::vector<double>& t, const std::vector<double>& y) {
  const size_t n = t.size() < y.size() ? t.size() : y.size();
  if (n < 2) return 0.0;
  double tm = 0.0, ym = 0.0;
  for (size_t i = 0; i < n; ++i) {
    tm += t[i];
    ym += y[i];
  }
  tm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < n; ++i) {
    num += (t[i] - tm) * (y[i] - ym);
    den += (t[i] - tm) * (t[i] - tm);
  }
  return den > 0.0 ? num / den : 0.0;
}

void ActuatorChatter::sample(double t, double u) {
  const double applied = std::clamp(u, -limit_, limit_);
  const double excess = u - applied;
  const int sign = excess > 0.0 ? 1 : excess < 0.0 ? -1 : 0;
  if (has_sample_) variation_ += std::abs(applied - applied_);
  if (sign != 0) {
    if (last_sign_ != 0 && sign != last_sign_) ++switches_;
    last_sign_ = sign;
  }
  applied_ = applied;
  t_ = t;
  saturated_ = std::abs(u) >= limit_ ? 1.0 : 0.0;
  has_sample_ = true;
}

void ActuatorChatter::begin(double t, double u) { sample(t, u); }

void ActuatorChatter::step(double t, double u) {
  const double h = t - t_, previous = saturated_;
  sample(t, u);
  saturated_time_ += 0.5 * h * (previous + saturated_);
}

double ActuatorChatter::variation_rate(double duration) const {
  return duration > 0.0 ? variation_ / duration : 0.0;
}

double ActuatorChatter::switching_rate() const {
  return saturated_time_ > 0.0 ? static_cast<double>(switches_) / saturated_time_ : 0.0;
}

double settle_time(const std::vector<double>& t, const std::vector<double>& y, double band) {
  const size_t n = std::min(t.size(), y.size());
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double final_value = y[n - 1];
  size_t k = n - 1;
  while (k > 0 && std::abs(y[k - 1] - final_value) <= band) --k;
  return t[k];
}

}  // namespace ermcsi
