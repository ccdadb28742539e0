// band_evidence(): the reference model's −3 dB bandwidth and the share of zero-order-held white
// noise power inside a band, against closed forms.
#include <catch2/catch.hpp>

#include <cmath>

#include "ermcsi/verify/band_evidence.h"

using namespace ermcsi;

namespace {
// Si(z) = Σ (−1)^k z^(2k+1) / ((2k+1)(2k+1)!), exact to rounding for z <= ~5.
double Si(double z) {
  double term = z, sum = z;  // term_k = (−1)^k z^(2k+1)/(2k+1)!
  for (int k = 1; k < 40; ++k) {
    term *= -z * z / ((2.0 * k) * (2.0 * k + 1));
    sum += term / (2 * k + 1);
  }
  return sum;
}
}  // namespace

TEST_CASE("band_evidence: bandwidth and noise share against closed forms", "[verify][band]") {
  const double wn = 4.0 / 0.3;
  auto e = band_evidence(50.0, wn, 1.0, 0.01);
  REQUIRE(e.ok());
  // ζ = 1: |H|² = 1/(1 + (ω/ω_n)²)² = 1/2 at ω = ω_n √(√2 − 1).
  CHECK(e->model_bandwidth == Approx(wn * std::sqrt(std::sqrt(2.0) - 1.0)).epsilon(1e-14));
  // ζ = 1/√2 (Butterworth): the bandwidth is ω_n.
  CHECK(band_evidence(50.0, wn, std::sqrt(0.5), 0.01)->model_bandwidth == Approx(wn).epsilon(1e-14));
  CHECK(e->noise_first_null == Approx(2 * M_PI / 0.01).epsilon(1e-15));
  // sinc²(x) = 1/2 at the half-power point x = ωT_h/2.
  const double x = 0.5 * e->noise_half_power * 0.01;
  CHECK(std::pow(std::sin(x) / x, 2) == Approx(0.5).epsilon(1e-9));
  // Share = (2/π)[Si(2X) − sin²X / X], X = ω_b T_h / 2 = 0.25; Simpson to 1e-10.
  const double X = 0.25, share = (2 / M_PI) * (Si(2 * X) - std::pow(std::sin(X), 2) / X);
  CHECK(e->noise_power_in_band == Approx(share).epsilon(1e-9));
  CHECK(e->noise_power_in_band == Approx(0.158).epsilon(1e-2));
  CHECK(e->covers_model());
  CHECK_FALSE(e->covers_noise());
  // Wide bands: the tail beyond X is 1/(πX) + O(X⁻²); the whole axis holds all the power.
  CHECK(1.0 - band_evidence(2e5, wn, 1.0, 0.01)->noise_power_in_band ==
        Approx(1.0 / (M_PI * 1000.0)).epsilon(2e-3));
  CHECK(band_evidence(INFINITY, wn, 1.0, 0.01)->noise_power_in_band == 1.0);
  CHECK(band_evidence(INFINITY, wn, 1.0, 0.01)->covers_noise());
}

TEST_CASE("band_evidence refuses bad input naming the field", "[verify][band]") {
  CHECK(band_evidence(0.0, 1, 1, 0.01).error().message.find("band_high") != std::string::npos);
  CHECK(band_evidence(50, -1, 1, 0.01).error().message.find("wn") != std::string::npos);
  CHECK(band_evidence(50, 1, NAN, 0.01).error().message.find("zeta") != std::string::npos);
  CHECK(band_evidence(50, 1, 1, 0).error().message.find("hold") != std::string::npos);
}
