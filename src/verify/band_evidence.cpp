#include "ermcsi/verify/band_evidence.h"

#include <algorithm>
#include <cmath>

#include "ermcsi/core/checks.h"

namespace ermcsi {
namespace {

// (2/π) ∫₀^X sinc² x dx by composite Simpson: the integrand is smooth and bounded by 1, and 64
// intervals per unit of X (capped at X = 2000, where the remaining tail is < 2/(πX) ≈ 3e-4)
// resolve its half-period π to ~1e-10. Hand-written: one integral does not justify a dependency
// (GSL's gsl_sf_Si) for the reports.
double sinc2_power_fraction(double X) {
  if (!std::isfinite(X)) return 1.0;
  X = std::min(X, 2000.0);
  const int n = 2 * static_cast<int>(std::ceil(32.0 * X) + 8);
  const double h = X / n;
  auto f = [](double x) {
    if (x == 0.0) return 1.0;
    const double s = std::sin(x) / x;
    return s * s;
  };
  double sum = f(0.0) + f(X);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return std::min(1.0, (2.0 / M_PI) * sum * h / 3.0);
}

}  // namespace

Expected<BandEvidence> band_evidence(double band_high, double wn, double zeta, double hold) {
  if (!(band_high > 0.0))  // +inf is allowed: the whole axis
    return invalid_input("band_high: value " + format_number(band_high) +
                         " is outside the allowed range (0, inf]");
  ERMCSI_RETURN_IF_ERROR(require_greater("wn", wn, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("zeta", zeta, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("hold", hold, 0.0));
  BandEvidence e;
  e.band_high = band_high;
  e.model_wn = wn;
  e.model_zeta = zeta;
  // |H(jω)|² = 1/2 for H = ω_n²/(s² + 2ζω_n s + ω_n²): ω² = ω_n² (1 − 2ζ² + √((1 − 2ζ²)² + 1)).
  const double a = 1.0 - 2.0 * zeta * zeta;
  e.model_bandwidth = wn * std::sqrt(a + std::sqrt(a * a + 1.0));
  e.noise_hold = hold;
  e.noise_first_null = 2.0 * M_PI / hold;
  e.noise_half_power = 2.0 * 1.39155737825151 / hold;
  e.noise_power_in_band = sinc2_power_fraction(0.5 * band_high * hold);
  return e;
}

}  // namespace ermcsi
