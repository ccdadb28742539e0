// Exact output-strict-passivity (OSP) verdicts for SISO real rational transfer functions: the
// condition the Proposition of section III-D puts on the adaptive gain filters G_P(q) and
// (1/(q+ε0)) G_F(q) of eqs. (18)–(19), and that Remarks 1–2 discuss.
//
// Definitions (G = N/D proper):
//  * G is OSP iff it is asymptotically stable and ρ* > 0, where the output passivity index is
//    ρ* = inf_{ω∈[0,∞]} Re G(jω)/|G(jω)|² = inf Re[1/G(jω)] (−∞ when unbounded below; at a zero
//    of G on the imaginary axis the ratio is its limit). ρ* = 0 exactly is NOT OSP (boundary).
//  * Input passivity index ν* = inf_ω Re G(jω).
//  * Negative-real bands: the frequency intervals where Re G(jω) < 0 (also where Re[1/G] < 0).
//
// Method (exact, no frequency grid): Re[D(jω) N(−jω)] and |N(jω)|² are polynomials in x = ω²,
// so Re[1/G(jω)] = P(x)/Q(x). Exact factors x^k and (ω0² − x)^k from zeros of G at 0 and on the
// axis are cancelled symbolically; the infimum is then at x = 0, at a real non-negative root of
// P'Q − PQ' (real_roots.h), at the limit x → ∞, or −∞ at an uncancelled axis pole. A dense
// logarithmic grid is evaluated independently from G(jω) and reported beside the exact values.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/verify/polynomial.h"
#include "ermcsi/verify/transfer_function.h"

namespace ermcsi {

/// Options of check_filter. Defaults suit filters up to order ~10 at any coefficient scale.
struct FilterCheckOptions {
  /// Optional band [low, high] in rad/s, 0 <= low < high <= inf: a second verdict restricted to
  /// it, reported beside (never instead of) the all-frequency verdict.
  std::optional<std::pair<double, double>> band;
  /// Points of the logarithmic cross-check grid, [16, 1e6]. The grid is only a cross-check.
  int grid_points = 2001;
  /// The grid spans the pole/zero magnitudes widened by this many decades each side, [0, 12].
  double grid_margin_decades = 3.0;
  /// Relative resolution below which a value of Re[1/G] or Re G is exactly 0 (|P(x)| <=
  /// tol · Σ|p_i| x^i), (0, 1e-3]. Makes the boundary ρ* = 0 robust to rounding.
  double zero_tolerance = 1e-12;
  /// A zero or pole z of G counts as lying on the imaginary axis (and its limit is taken
  /// analytically) when |Re z| <= tol·|z| AND s² + |z|² divides the polynomial with a remainder
  /// below 10·tol of its size, (0, 1e-6]. Kept near rounding level on purpose: a lightly damped
  /// pole (e.g. s² + 1e-9 s + 1) is a different function from an undamped one.
  double axis_tolerance = 1e-11;

  Status Validate() const;
};

/// An infimum over frequency and where it is attained.
struct IndexResult {
  double value = 0.0;      ///< the infimum; −inf when unbounded below
  double frequency = 0.0;  ///< ω of the infimum in rad/s; +inf for the limit ω → ∞
  bool boundary = false;   ///< value is exactly 0 (within zero_tolerance)
};

/// A frequency interval in rad/s; `high` may be +inf.
struct FrequencyBand {
  double low = 0.0, high = 0.0;
};

/// The dense logarithmic grid evaluation of G(jω), independent of the exact method.
struct GridCheck {
  int points = 0;  ///< grid_points log-spaced, plus pole/zero magnitudes and exact minimisers
  double omega_min = 0.0, omega_max = 0.0;  ///< rad/s
  IndexResult output_index;  ///< min over the grid of Re[1/G(jω)]
  IndexResult input_index;   ///< min over the grid of Re G(jω)
  /// Every grid value is >= the exact infimum (to 1e-9 relative): the exact values are lower
  /// bounds the grid confirms. (The grid cannot see limits outside its range.) When false, the
  /// exact method lost resolution and the verdict's index is the (lower) grid value instead.
  bool consistent = true;
  std::vector<double> omega, re_g, im_g, re_inv_g;  ///< samples, for the report's plots
};

/// Verdict restricted to a band (FilterCheckOptions::band).
struct BandVerdict {
  FrequencyBand band;
  bool osp = false;  ///< stable and ρ*_band > 0
  IndexResult output_index, input_index;
};

/// Everything check_filter found about one filter.
struct FilterVerdict {
  TransferFunction filter;
  std::vector<std::complex<double>> poles;
  bool stable = false;  ///< all poles in Re s < 0
  bool osp = false;     ///< stable and output_index.value > 0
  IndexResult output_index;  ///< ρ* = inf Re[1/G(jω)]
  IndexResult input_index;   ///< ν* = inf Re G(jω)
  std::vector<FrequencyBand> negative_real_bands;  ///< Re G(jω) < 0
  std::optional<BandVerdict> band;
  GridCheck grid;
  std::string reason;               ///< one line: why OSP or why not
  std::vector<std::string> notes;   ///< limits taken, cancellations made

  double worst_frequency() const { return output_index.frequency; }
  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Checks one filter. Errors (kInvalidInput) for invalid options, and for coefficients whose
/// nonzero magnitudes span more than 1e140 (their squares would underflow).
Expected<FilterVerdict> check_filter(const TransferFunction& g,
                                     const FilterCheckOptions& options = {});

/// Re[A(jω)/B(jω)] as f(x) = P(x)/Q(x), x = ω², after the exact cancellations described above.
/// Exposed for the SPR check and for tests.
struct AxisRealPart {
  Polynomial P, Q;  ///< Q >= 0 on [0, ∞) except at +∞ poles; may change sign at odd poles
  std::vector<double> minus_infinity_at;  ///< x where f is unbounded below
  std::vector<std::string> notes;
};
AxisRealPart real_part_on_axis(const Polynomial& a, const Polynomial& b,
                               const FilterCheckOptions& options = {});

/// inf of f = P/Q over x ∈ [x_low, x_high] (x_high may be +inf), see AxisRealPart.
IndexResult infimum_on_axis(const AxisRealPart& f, double x_low, double x_high,
                            const FilterCheckOptions& options = {});

/// Exact strict-positive-realness verdict of a SISO G (the triple {Ā_i, b0, C_E,i} of one
/// decoupled joint, section III-D eqs. 14–15), with the same polynomial machinery:
/// SPR ⇔ stable, and either G(∞) > 0 and inf Re G(jω) > 0, or G strictly proper of relative
/// degree 1 with inf_ω (1 + ω²/ω_c²) Re G(jω) > 0 (ω_c = 1 rad/s; this also requires
/// lim ω² Re G(jω) > 0, Khalil Lemma 6.1).
struct SisoSprVerdict {
  bool spr = false;
  bool stable = false;
  int relative_degree = 0;
  IndexResult weighted_index;  ///< inf (1 + ω²) Re G(jω) (relative degree 1) or inf Re G(jω)
  std::vector<FrequencyBand> negative_real_bands;
  std::string reason;
};
Expected<SisoSprVerdict> check_siso_spr(const TransferFunction& g,
                                        const FilterCheckOptions& options = {});

/// Exact per-channel SPR of a square G(s) = C (sI − A)⁻¹ B whose transfer matrix is diagonal
/// (the paper's decoupled joints): then G is SPR iff every diagonal g_ii is. `decoupled` is
/// false (and `verdicts` empty) when an off-diagonal g_ij has a numerator coefficient above
/// 1e-10 of the largest diagonal one; only a matrix check (spr.h) applies then.
struct ChannelSprResult {
  bool decoupled = false;
  double coupling = 0.0;  ///< max |off-diagonal numerator coeff| / max |diagonal numerator coeff|
  std::vector<TransferFunction> channels;  ///< g_ii, named "g_11", "g_22", …
  std::vector<SisoSprVerdict> verdicts;
  bool spr() const;
};
Expected<ChannelSprResult> check_spr_channels(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                              const Eigen::MatrixXd& C,
                                              const FilterCheckOptions& options = {});

/// Frequency intervals within [0, ∞) where f < 0.
std::vector<FrequencyBand> negative_bands(const AxisRealPart& f,
                                          const FilterCheckOptions& options = {});

}  // namespace ermcsi
