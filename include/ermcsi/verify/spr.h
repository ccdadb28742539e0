// Frequency-domain strict-positive-realness check of a square system G(s) = C (sI − A)⁻¹ B + D,
// used for the triple {Ā, B_E, C_E} of section III-D (eqs. 14, 15) and by `ermcsi-verify spr`.
//
// Definition used (Khalil, Nonlinear Systems, 3rd ed., Def. 6.4 and Lemma 6.1; Tao & Ioannou
// 1988): a p x p proper rational G(s) is SPR iff G(s − ε) is positive real for some ε > 0, which
// for G(s) + Gᵀ(−s) of normal rank p is equivalent to
//   (1) every pole of G has Re < 0 (here: A Hurwitz, a sufficient condition for a realisation),
//   (2) He[G(jω)] = (G(jω) + G(jω)ᴴ)/2 ≻ 0 for every real ω (including ω = 0),
//   (3) He[D] ≻ 0, or else He[D] = 0 and lim_{ω→∞} ω² Mᵀ He[G(jω)] M ≻ 0 for M a basis of
//       the null space of He[D]. For D = 0 (strictly proper, our case) this is
//       C B = (C B)ᵀ (no 1/ω term in He[G]) and −He[C A B] ≻ 0, since
//       G(jω) = −j CB/ω − CAB/ω² + O(ω⁻³).
// (2) is sampled on a dense logarithmic grid plus ω = 0 and the frequencies |λ_i| and |Im λ_i|
// of A's eigenvalues (where resonant dips sit); (3) is evaluated in closed form.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// Options of check_spr.
struct SprCheckOptions {
  /// Grid limits in rad/s. Unset: ω_c·1e-4 .. ω_c·1e4 with ω_c = spectral radius of A (1 if 0).
  std::optional<double> omega_min, omega_max;  ///< (0, inf), omega_min < omega_max
  int points_per_decade = 200;                 ///< [10, 10000]
  /// Positive definiteness of a Hermitian H = He G(jω) (or the limit matrix) is decided on its
  /// unit-diagonal scaling D H D, D = diag(H_ii^(-1/2)) (scale-invariant, as Cholesky is):
  /// λ_min(D H D) must exceed relative_tolerance and every H_ii must exceed relative_tolerance
  /// times its own rounding level (|G_ii(jω)|, or (|C||A||B|)_ii for the limit), so that
  /// rounding noise is never read as positivity. (0, 1e-3].
  double relative_tolerance = 1e-12;
  /// Feedthrough D (p x p); unset means D = 0 (strictly proper).
  std::optional<Eigen::MatrixXd> D;
  /// Keep every grid point's λ_min(He G(jω)) in the verdict (for plots).
  bool keep_samples = false;

  Status Validate() const;
};

/// The evidence of check_spr. Frequencies in rad/s.
struct SprVerdict {
  bool spr = false;              ///< (1) and (2) and (3)
  bool hurwitz = false;          ///< (1): spectral abscissa of A < 0
  bool frequency_ok = false;     ///< (2) on every grid point
  bool limit_ok = false;         ///< (3)
  double spectral_abscissa = 0;  ///< max Re λ(A)
  int grid_points = 0;           ///< including ω = 0 and the eigenvalue frequencies
  double omega_min = 0, omega_max = 0;  ///< log-grid limits actually used
  double omega_scale = 0;        ///< ω_c of the weighting below
  double min_eig = 0;            ///< min over the grid of λ_min(He G(jω))
  double min_eig_omega = 0;      ///< where it occurs
  /// min over the grid of (1 + (ω/ω_c)²) λ_min(He G(jω)): bounded away from 0 for an SPR
  /// strictly proper G, so its minimiser is the genuinely weakest frequency.
  double min_weighted_eig = 0;
  double min_weighted_omega = 0;
  /// max over the grid of the same weighted measure. Equal to min_weighted_eig up to rounding
  /// when λ_min(He G(jω)) = c/(1 + (ω/ω_c)²) exactly (the paper's design with d = ζ = 1 and
  /// equal ω_n: c = 1/ω_n³), so that no frequency is weaker than another (weighted_constant()).
  double max_weighted_eig = 0;
  double dc_min_eig = 0;          ///< λ_min(He G(0))
  double feedthrough_min_eig = 0; ///< λ_min(He D) (0 when D = 0)
  double cb_asymmetry = 0;        ///< ‖CB − (CB)ᵀ‖_F / ‖CB‖_F (strictly proper part of (3))
  double limit_min_eig = 0;       ///< λ_min(lim ω² Mᵀ He G(jω) M); 0 when He D ≻ 0
  std::string reason;             ///< empty when SPR, else the first failing condition
  /// With keep_samples: the grid (ω > 0 points only) and λ_min(He G(jω)) at each.
  std::vector<double> sample_omega, sample_min_eig;

  /// True when the weighted measure varies over the grid by no more than its rounding level,
  /// 100 ε (1 + (ω_max/ω_c)²) relative (He G at high ω is a small real part left after
  /// cancellation); a genuine variation is O(1).
  bool weighted_constant() const;

  std::string BriefReport() const;
};

/// Checks SPR of G(s) = C (sI − A)⁻¹ B (+ D). A: n x n, B: n x p, C: p x n, finite. Errors
/// (kInvalidInput) on sizes/non-finite input/bad options; a "no" is a verdict, not an error.
Expected<SprVerdict> check_spr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                               const Eigen::MatrixXd& C, const SprCheckOptions& options = {});

}  // namespace ermcsi
