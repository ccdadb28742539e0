#include "ermcsi/sim/metrics.h"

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

}  // namespace ermcsi
