// Continuous-time Lyapunov equation Aᵀ P + P A = −Q (eq. 14) by the Bartels–Stewart method on
// the real Schur form: Eigen's RealSchur below order 16; from 16 on Eigen's algorithm with its
// reflectors inlined (src/design/francis_schur.h), or LAPACK's (dhseqr) when the build was
// configured with ERMCSI_WITH_LAPACK=ON (off by default: not faster, cmake/ermcsiLapack.cmake).
// From order 16 on, only one triangle of the symmetric equation is solved (SLICOT SB03MY's
// scheme) and the condition is estimated on the operator restricted to symmetric matrices
// (SB03QY's); below 16 the full equation, unchanged.
// Eigen 3.4 has no Lyapunov/Sylvester solver of its own (its unsupported MatrixFunctions
// module has none either), so the quasi-triangular back substitution is implemented here, in
// the style of SLICOT SB03MY, with 1x1/2x2 diagonal blocks.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// Options of solve_lyapunov.
struct LyapunovOptions {
  /// Steps of iterative refinement, [0, 5]: the residual is formed in long double and the
  /// correction solved with the same Schur factors. One step brings well-conditioned problems
  /// to ~1 ulp relative accuracy.
  int refinement_steps = 1;
  /// Largest order n for which sep and the condition are computed exactly from the SVD of the
  /// n² x n² Kronecker operator, [0, 40]; above it they are estimated from a Hager/Higham
  /// 1-norm estimate of the inverse operator in Schur coordinates (as SLICOT SB03QD/SB03QY do
  /// via DLACN2), a few triangular solves with the factors already computed; from n = 16 on of
  /// the operator on symmetric matrices, with half solves (see LyapunovSolution::sep). Default 2: exact
  /// only where the SVD is 4x4 and cheap; the SVD costs O(n⁶) (at n = 4, 16x16, about 3x the
  /// whole solve). lyap() (LyapOptions) asks for 16 by default, for its rigorous error bound.
  int kronecker_max_order = 2;

  Status Validate() const;
};

/// The solution and its accuracy evidence.
struct LyapunovSolution {
  Eigen::MatrixXd P;  ///< n x n, symmetrised solution of Aᵀ P + P A = −Q
  double residual = 0.0;           ///< ‖AᵀP + PA + Q‖_F (formed in long double)
  double relative_residual = 0.0;  ///< residual / (2‖A‖_F‖P‖_F + ‖Q‖_F)
  /// ‖X − Xᵀ‖_F / ‖X‖_F of the raw solution X before symmetrisation. n < 16: after refinement;
  /// the back substitution computes every block independently, so this measures its rounding
  /// error. n >= 16: the back substitution solves one triangle of the symmetric Z = UᵀXU and
  /// mirrors it, so this measures only the rounding of the back transformation X = U Z Uᵀ of the
  /// first (unrefined) solve, a few n·ε.
  double symmetry_error = 0.0;
  /// sep(Aᵀ, −A) = σ_min(I⊗Aᵀ + Aᵀ⊗I) (exact, 2-norm) or 1/‖Ω⁻¹‖₁ (estimate); 0 if singular.
  /// From n = 16 on the estimate is 1/‖Ω_sym⁻¹‖₁ of the operator restricted to symmetric
  /// matrices (1-norm Σ|X_ij|): every right-hand side of the problem (Q, residuals,
  /// ΔAᵀP + PΔA, ΔQ) is symmetric, so this is the sep that bounds the error of P; its 2-norm
  /// value equals the full sep for Hurwitz A (Byers & Nash, SIAM J. Alg. Disc. Meth. 8, 1987:
  /// the minimising X is symmetric when all Re λ have one sign) and is at least sep otherwise.
  double sep = 0.0;
  /// Relative condition number of the problem, first-order bound (Higham, Accuracy and
  /// Stability, §16.2): κ = (‖Q‖ + 2‖A‖‖P‖) / (sep · ‖P‖), with sep as above (for symmetric
  /// perturbations from n = 16 on); an upper bound on SB03QD's estimate.
  double condition = 0.0;
  /// 2-norm condition number of the Kronecker operator (only when computed exactly, else 0).
  double kronecker_condition = 0.0;
  std::string condition_method;  ///< "kronecker-svd" or "1-norm estimate"
  int refinement_steps = 0;      ///< steps actually taken
};

/// Solves Aᵀ P + P A = −Q for P (n x n). A: n x n, any matrix with λ_i + λ_j ≠ 0 for all
/// eigenvalue pairs (Hurwitz A guarantees it); Q: n x n symmetric (to 1e-12 relative). Errors:
/// empty/non-square/mismatched sizes, non-finite entries, asymmetric Q (kInvalidInput); a
/// (numerically) singular operator, λ_i + λ_j ≈ 0 (kNumericalFailure).
Expected<LyapunovSolution> solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                          const LyapunovOptions& options = {});

/// Options of lyap.
struct LyapOptions {
  /// Solver settings; unlike LyapunovOptions' own default, the condition is computed exactly
  /// (Kronecker SVD) up to n = 16, so that the forward-error bound is rigorous there.
  LyapunovOptions solver = [] {
    LyapunovOptions o;
    o.kronecker_max_order = 16;
    return o;
  }();
  /// Pass threshold of the relative residual ‖AᵀP + PA + Q‖_F / (2‖A‖_F‖P‖_F + ‖Q‖_F),
  /// (0, 1e-3]; the solver reaches ~1e-16 on any problem it accepts.
  double residual_tolerance = 1e-12;

  Status Validate() const;
};

/// A plain Lyapunov solve with its accuracy evidence and the Hurwitz verdict.
struct LyapResult {
  LyapunovSolution solution;         ///< P, residuals, sep, condition (see LyapunovSolution)
  /// λ(A): below n = 16 from Eigen::EigenSolver, from 16 on from the solver's own Schur form.
  Eigen::VectorXcd eigenvalues;
  double spectral_abscissa = 0.0;    ///< max Re λ(A)
  bool hurwitz = false;              ///< spectral_abscissa < 0
  double min_eig_P = 0.0;            ///< λ_min(P); > 0 for Hurwitz A and Q ≻ 0
  /// Bound on ‖P̂ − P‖_F / ‖P̂‖_F: the error E = P̂ − P solves AᵀE + EA = R (R the residual), so
  /// ‖E‖_F <= ‖R‖_F / sep (Higham, Accuracy and Stability, §16.2). Rigorous when sep is exact
  /// (Kronecker SVD, n <= LyapunovOptions::kronecker_max_order; up to sep's own error ε‖Ω‖);
  /// with the 1-norm estimate of ‖Ω⁻¹‖ it is multiplied by n (‖·‖₂ <= n‖·‖₁ on n² vectors) and
  /// is an estimate. Includes the rounding of R itself (formed in long double).
  double forward_error_bound = 0.0;
  bool forward_error_bound_rigorous = false;
  double residual_tolerance = 0.0;
  bool residual_ok = false;  ///< relative_residual <= residual_tolerance
  bool passed() const { return hurwitz && residual_ok; }
  /// Why not passed ("A is not Hurwitz: max Re λ = 0.5 >= 0", ...); empty when passed.
  std::string reason;
  std::string FullReport() const;
};

/// Solves Aᵀ P + P A = −Q for P, as MATLAB's lyap(A', Q) (MATLAB's lyap(A, Q) solves
/// A X + X Aᵀ + Q = 0) and python-control's lyap(A.T, Q). A: n x n, finite; Q: n x n symmetric.
/// A that is not Hurwitz is not an error: the result says so (hurwitz = false, reason) and holds
/// the P of the equation when it is uniquely solvable (λ_i + λ_j ≠ 0). Errors: kInvalidInput as
/// solve_lyapunov (sizes, non-finite, asymmetric Q, options); kNumericalFailure when the equation
/// is singular to working precision.
Expected<LyapResult> lyap(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                          const LyapOptions& options = {});

/// A second, independent method for tests and small problems: the n² x n² Kronecker system
/// (I⊗Aᵀ + Aᵀ⊗I) vec(P) = −vec(Q) solved by full-pivot LU in long double. O(n⁶); n <= 30.
Expected<Eigen::MatrixXd> solve_lyapunov_kronecker(const Eigen::MatrixXd& A,
                                                   const Eigen::MatrixXd& Q);

}  // namespace ermcsi
