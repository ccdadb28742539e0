// What a frequency band [0, ω_b] must cover before an OSP verdict restricted to it (the
// band-restricted verdict of check_filter) can stand in for the Proposition of section III-D:
// the closed loop's own bandwidth (the reference model of eq. (6), which the loop is designed to
// follow) and the measurement noise of section IV-E(3), a zero-order-held white sequence.
//
// Noise spectrum: a white sequence of variance σ² held for T_h seconds (random phase) has the
// one-sided power spectral density S(ω) ∝ sinc²(ωT_h/2), sinc x = sin x / x; its first null is at
// 2π/T_h, its half-power frequency at 2.7831/T_h (sinc² x = 1/2 at x = 1.391557), and the fraction
// of its power below ω_b is (2/π) ∫₀^{ω_b T_h/2} sinc² x dx = (2/π)[Si(ω_b T_h) − sin²(ω_b T_h/2)/(ω_b T_h/2)].
#pragma once

#include "ermcsi/core/status.h"

namespace ermcsi {

struct BandEvidence {
  double band_high = 0;            ///< ω_b, rad/s
  double model_wn = 0, model_zeta = 0;  ///< reference model ω_n (rad/s) and ζ (eq. 6)
  double model_bandwidth = 0;      ///< −3 dB bandwidth of ω_n²/(s² + 2ζω_n s + ω_n²), rad/s
  double noise_hold = 0;           ///< zero-order-hold time T_h, s
  double noise_first_null = 0;     ///< 2π/T_h, rad/s
  double noise_half_power = 0;     ///< where S(ω) = S(0)/2, rad/s
  double noise_power_in_band = 0;  ///< fraction of the held noise's power in [0, ω_b], [0, 1]

  bool covers_model() const { return band_high >= model_bandwidth; }
  /// The band holds at least 99 % of the noise power (else noise drives the filters outside it).
  bool covers_noise() const { return noise_power_in_band >= 0.99; }
};

/// band_high > 0 (may be +inf), wn > 0, zeta > 0, hold > 0; else kInvalidInput naming the field.
Expected<BandEvidence> band_evidence(double band_high, double wn, double zeta, double hold);

}  // namespace ermcsi
