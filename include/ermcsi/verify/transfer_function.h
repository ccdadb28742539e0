// SISO real rational transfer function G(s) = N(s)/D(s): the common currency of the verifier
// (exact passivity indices), the simulator (adaptive gain filters G_P, G_F of eq. (18)) and the
// tuner (OSP constraint).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// G(s) = num(s)/den(s), coefficients in descending powers of s. Built only through
/// make_transfer_function, which guarantees: finite coefficients, den leading coefficient != 0,
/// no leading zeros in num (num = {0} for G = 0), deg num <= deg den (proper).
struct TransferFunction {
  std::string name;
  std::vector<double> num;  ///< numerator, descending powers of s
  std::vector<double> den;  ///< denominator, descending powers of s, den[0] != 0

  int order() const { return static_cast<int>(den.size()) - 1; }  ///< deg den
  bool strictly_proper() const { return num.size() < den.size() || is_zero(); }
  bool is_zero() const { return num.size() == 1 && num[0] == 0.0; }

  /// G(s) at a complex point (Horner; no scaling). Infinite at a pole.
  std::complex<double> evaluate(std::complex<double> s) const;
  /// G(jw).
  std::complex<double> frequency_response(double omega) const { return evaluate({0.0, omega}); }
  /// Feedthrough G(inf) (0 for strictly proper).
  double feedthrough() const;
  /// Roots of den (complex, via companion-matrix eigenvalues).
  std::vector<std::complex<double>> poles() const;
  /// All poles with real part < 0.
  bool asymptotically_stable() const;
};

/// Validates and normalises (strips leading zeros). Errors: empty list, non-finite coefficient,
/// all-zero denominator, improper (deg num > deg den). `field` prefixes messages (e.g. "--num").
Expected<TransferFunction> make_transfer_function(std::vector<double> num, std::vector<double> den,
                                                  std::string name = "G",
                                                  const std::string& field = "transfer function");

/// Series connection G1(s) G2(s) (polynomial products; no cancellation).
TransferFunction series(const TransferFunction& g1, const TransferFunction& g2, std::string name);

/// Minimal-order controllable-canonical state-space realisation x' = A x + B u, y = C x + D u
/// of a proper G (order = deg den). Used by the simulator to run each element-wise filter.
struct SisoStateSpace {
  Eigen::MatrixXd A;  ///< order x order
  Eigen::VectorXd B;  ///< order
  Eigen::RowVectorXd C;  ///< order
  double D = 0.0;
};
SisoStateSpace realize(const TransferFunction& g);

/// G(s) = c (sI − A)⁻¹ b + d of one input/output pair, by the Faddeev–LeVerrier recursion
/// (adj(sI − A) = Σ s^{n−1−k} M_k). No cancellation of uncontrollable/unobservable modes.
/// Adequate for the small, well-scaled A of the reference model (n <= ~12). Errors on sizes
/// or non-finite entries.
Expected<TransferFunction> siso_transfer_function(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                  const Eigen::RowVectorXd& c, double d = 0.0,
                                                  std::string name = "G");

}  // namespace ermcsi
