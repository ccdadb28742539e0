// Real polynomial arithmetic for the exact frequency-domain checks (passivity.h): everything the
// verifier needs to turn Re[N(jω) D(−jω)] and |N(jω)|² into polynomials in x = ω² and to
// evaluate them without overflow at the paper's scales (β = 1e9, ε = 1e-3).
#pragma once

#include <vector>

namespace ermcsi {

/// p(x) = c[0] + c[1] x + ... + c[n] x^n (ASCENDING powers, unlike TransferFunction).
/// The zero polynomial is {} or all-zero coefficients; trim() normalises it to {}.
struct Polynomial {
  std::vector<double> c;

  int degree() const { return static_cast<int>(c.size()) - 1; }  ///< −1 for the zero polynomial
  bool is_zero() const { return c.empty(); }
  double leading() const { return c.empty() ? 0.0 : c.back(); }
  /// Horner value at x.
  double operator()(double x) const;
  /// Σ |c_i| |x|^i: the scale against which a computed value's rounding error is judged.
  double magnitude(double x) const;
};

/// Drops high-order exact zeros.
Polynomial trim(Polynomial p);
/// From TransferFunction order (descending powers) to ascending, trimmed.
Polynomial from_descending(const std::vector<double>& descending);
Polynomial operator+(const Polynomial& a, const Polynomial& b);
Polynomial operator-(const Polynomial& a, const Polynomial& b);
Polynomial operator*(const Polynomial& a, const Polynomial& b);
Polynomial scale(const Polynomial& p, double factor);
Polynomial derivative(const Polynomial& p);
/// p(−s): odd coefficients negated.
Polynomial reflect(const Polynomial& p);
/// x^k p(x).
Polynomial shift_up(const Polynomial& p, int k);
/// Number of exact zero coefficients at the low end (multiplicity of the root x = 0).
int trailing_zeros(const Polynomial& p);
/// p(x)/x^k for k <= trailing_zeros(p).
Polynomial shift_down(const Polynomial& p, int k);
/// Quotient of p by (x − r) (synthetic division); the remainder p(r) is dropped.
Polynomial deflate(const Polynomial& p, double r);
/// Long division p = q d + r; returns q and stores r.
Polynomial divide(const Polynomial& p, const Polynomial& d, Polynomial* remainder);

/// Re P(jω) as a polynomial in x = ω²: the even part of P(s) with s² = −x, i.e.
/// Σ_j (−1)^j c_{2j} x^j.
Polynomial even_part_on_axis(const Polynomial& p);

/// A product polynomial together with Σ|a_i||b_j| per coefficient, so that coefficients that
/// cancelled to rounding noise can be recognised and set to exactly zero.
struct TrackedPolynomial {
  Polynomial value;
  std::vector<double> scale;  ///< same length as value.c
};
TrackedPolynomial tracked_product(const Polynomial& a, const Polynomial& b);
/// even_part_on_axis of a tracked product, cleaned: any coefficient with
/// |c_i| <= 16 (deg + 1) u Σ|terms| (u = unit roundoff) is rounding noise and set to 0.
Polynomial clean_even_part_on_axis(const TrackedPolynomial& p);

/// p(x)/q(x) evaluated without overflow for large x (Horner in 1/x when |x| > 1).
/// Returns ±inf where q(x) = 0 and p(x) != 0, and NaN only when both vanish.
double evaluate_ratio(const Polynomial& p, const Polynomial& q, double x);

}  // namespace ermcsi
