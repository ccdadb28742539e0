// Robust isolation of the real non-negative roots of a real polynomial: the critical points and
// sign changes of Re[1/G(jω)] and Re G(jω) as functions of x = ω² (passivity.h).
//
// Method: substitute x = σ y with σ = (|c_0|/|c_n|)^{1/n} so that the coefficients are balanced
// (β = 1e9 and ε = 1e-3 then live together), compute the roots of the scaled polynomial as the
// eigenvalues of its balanced companion matrix (Eigen's PolynomialSolver), polish each nearly
// real one by safeguarded Newton/bisection on a sign-change bracket, and add any sign change that
// a logarithmic scan between the Fujiwara root bounds finds and the eigenvalues missed.
#pragma once

#include <vector>

#include "ermcsi/verify/polynomial.h"

namespace ermcsi {

/// Sorted, de-duplicated real roots of `p` in [0, ∞), including 0 when p(0) = 0 exactly.
/// Even-multiplicity roots (no sign change) are returned when the eigenvalue step finds them
/// (to within the usual ~sqrt(u) accuracy of multiple roots). The zero polynomial has none.
std::vector<double> nonnegative_real_roots(const Polynomial& p);

}  // namespace ermcsi
