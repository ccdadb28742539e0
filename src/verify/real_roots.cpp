#include "ermcsi/verify/real_roots.h"

#include <unsupported/Eigen/Polynomials>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ermcsi {
namespace {

// Safeguarded Newton on a sign-change bracket [lo, hi] of q (lo, hi > 0): converges to full
// precision for simple roots and can never leave the bracket.
double refine_in_bracket(const Polynomial& q, const Polynomial& dq, double lo, double hi) {
  double flo = q(lo);
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    const double fx = q(x);
    if (fx == 0.0) return x;
    if ((fx < 0) == (flo < 0)) {
      lo = x;
      flo = fx;
    } else {
      hi = x;
    }
    const double d = dq(x);
    double next = d != 0.0 ? x - fx / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 4 * std::numeric_limits<double>::epsilon() * hi) return 0.5 * (lo + hi);
    x = next;
  }
  return x;
}

bool sign_differs(double a, double b) { return (a < 0 && b > 0) || (a > 0 && b < 0); }

}  // namespace

std::vector<double> nonnegative_real_roots(const Polynomial& input) {
  Polynomial p = trim(input);
  std::vector<double> roots;
  if (p.degree() < 1) return roots;
  const int zeros_at_origin = trailing_zeros(p);
  if (zeros_at_origin > 0) {
    roots.push_back(0.0);
    p = shift_down(p, zeros_at_origin);
  }
  const int n = p.degree();
  if (n < 1) return roots;

  // Balance: x = σ y with |c_0| ≈ |c_n| σ^n. σ is a power of two and the result is normalised
  // by a power of two, so the scaled coefficients are exact (no rounding, no overflow).
  const double log2_sigma = (std::log2(std::fabs(p.c[0])) - std::log2(std::fabs(p.c.back()))) / n;
  const int e = static_cast<int>(std::lround(log2_sigma));
  int top = std::numeric_limits<int>::min();
  for (size_t i = 0; i < p.c.size(); ++i)
    if (p.c[i] != 0.0) top = std::max(top, std::ilogb(p.c[i]) + static_cast<int>(i) * e);
  Polynomial q;
  for (size_t i = 0; i < p.c.size(); ++i)
    q.c.push_back(std::ldexp(p.c[i], static_cast<int>(i) * e - top));
  q = trim(q);
  const Polynomial dq = derivative(q);
  const double sigma = std::ldexp(1.0, e);

  std::vector<double> ys;
  // 1) Eigenvalues of the balanced companion matrix; nearly-real ones are candidates.
  Eigen::VectorXd coeffs(q.degree() + 1);
  for (int i = 0; i <= q.degree(); ++i) coeffs(i) = q.c[static_cast<size_t>(i)];
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(coeffs);
  for (int i = 0; i < solver.roots().size(); ++i) {
    const std::complex<double> z = solver.roots()(i);
    if (z.real() <= 0.0 || std::fabs(z.imag()) > 1e-6 * std::abs(z)) continue;
    double y = z.real();
    // Polish on a sign-change bracket when there is one (simple root); otherwise keep the
    // eigenvalue (a double root has no bracket and the eigenvalue is as good as it gets).
    for (double w : {1e-10, 1e-8, 1e-6}) {
      const double lo = y * (1 - w), hi = y * (1 + w);
      if (sign_differs(q(lo), q(hi))) {
        y = refine_in_bracket(q, dq, lo, hi);
        break;
      }
    }
    ys.push_back(y);
  }

  // 2) Logarithmic scan between the Fujiwara bounds (all positive roots lie in [lo, hi]) for
  //    sign changes that the eigenvalue step rounded into complex pairs.
  double upper = 0.0, lower = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double a = q.c[static_cast<size_t>(n - i)], a0 = q.c[static_cast<size_t>(i)];
    upper = std::max(upper, std::pow(std::fabs(a / q.leading()), 1.0 / i));
    lower = std::max(lower, std::pow(std::fabs(a0 / q.c[0]), 1.0 / i));
  }
  upper *= 2.0;
  lower = 1.0 / (2.0 * lower);
  if (lower > 0 && upper > lower) {
    const int per_decade = 64;
    const int steps = std::max(2, static_cast<int>(std::ceil(std::log10(upper / lower) * per_decade)));
    double prev_y = lower, prev_f = q(lower);
    for (int k = 1; k <= steps; ++k) {
      const double y = lower * std::pow(upper / lower, static_cast<double>(k) / steps);
      const double f = q(y);
      if (sign_differs(prev_f, f)) {
        const double r = refine_in_bracket(q, dq, prev_y, y);
        const bool known = std::any_of(ys.begin(), ys.end(), [&](double v) {
          return std::fabs(v - r) <= 1e-9 * std::max(v, r);
        });
        if (!known) ys.push_back(r);
      }
      if (f != 0.0) {
        prev_y = y;
        prev_f = f;
      }
    }
  }

  std::sort(ys.begin(), ys.end());
  for (double y : ys) {
    const double x = sigma * y;
    if (!roots.empty() && std::fabs(roots.back() - x) <= 1e-12 * std::max(std::fabs(x), 1e-300))
      continue;
    roots.push_back(x);
  }
  return roots;
}

}  // namespace ermcsi
