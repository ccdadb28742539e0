#include "ermcsi/verify/polynomial.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ermcsi {

double Polynomial::operator()(double x) const {
  double acc = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) acc = acc * x + *it;
  return acc;
}

double Polynomial::magnitude(double x) const {
  double acc = 0.0;
  const double ax = std::fabs(x);
  for (auto it = c.rbegin(); it != c.rend(); ++it) acc = acc * ax + std::fabs(*it);
  return acc;
}

Polynomial trim(Polynomial p) {
  while (!p.c.empty() && p.c.back() == 0.0) p.c.pop_back();
  return p;
}

Polynomial from_descending(const std::vector<double>& descending) {
  return trim(Polynomial{{descending.rbegin(), descending.rend()}});
}

Polynomial operator+(const Polynomial& a, const Polynomial& b) {
  Polynomial r{std::vector<double>(std::max(a.c.size(), b.c.size()), 0.0)};
  for (size_t i = 0; i < a.c.size(); ++i) r.c[i] += a.c[i];
  for (size_t i = 0; i < b.c.size(); ++i) r.c[i] += b.c[i];
  return trim(r);
}

Polynomial operator-(const Polynomial& a, const Polynomial& b) { return a + scale(b, -1.0); }

Polynomial operator*(const Polynomial& a, const Polynomial& b) { return tracked_product(a, b).value; }

Polynomial scale(const Polynomial& p, double factor) {
  Polynomial r = p;
  for (double& v : r.c) v *= factor;
  return trim(r);
}

Polynomial derivative(const Polynomial& p) {
  Polynomial r;
  for (size_t i = 1; i < p.c.size(); ++i) r.c.push_back(static_cast<double>(i) * p.c[i]);
  return trim(r);
}

Polynomial reflect(const Polynomial& p) {
  Polynomial r = p;
  for (size_t i = 1; i < r.c.size(); i += 2) r.c[i] = -r.c[i];
  return r;
}

Polynomial shift_up(const Polynomial& p, int k) {
  if (p.is_zero() || k <= 0) return p;
  Polynomial r{std::vector<double>(static_cast<size_t>(k), 0.0)};
  r.c.insert(r.c.end(), p.c.begin(), p.c.end());
  return r;
}

int trailing_zeros(const Polynomial& p) {
  int k = 0;
  while (static_cast<size_t>(k) < p.c.size() && p.c[static_cast<size_t>(k)] == 0.0) ++k;
  return static_cast<size_t>(k) == p.c.size() ? 0 : k;
}

Polynomial shift_down(const Polynomial& p, int k) {
  if (k <= 0 || p.is_zero()) return p;
  return trim(Polynomial{{p.c.begin() + std::min<std::ptrdiff_t>(k, p.degree() + 1), p.c.end()}});
}

Polynomial deflate(const Polynomial& p, double r) {
  if (p.degree() < 1) return {};
  Polynomial q{std::vector<double>(p.c.size() - 1, 0.0)};
  double acc = 0.0;
  for (size_t i = p.c.size() - 1; i >= 1; --i) {
    acc = acc * r + p.c[i];
    q.c[i - 1] = acc;
  }
  return trim(q);
}

Polynomial divide(const Polynomial& p, const Polynomial& d, Polynomial* remainder) {
  Polynomial rem = trim(p);
  const Polynomial den = trim(d);
  if (den.is_zero() || rem.degree() < den.degree()) {
    if (remainder) *remainder = rem;
    return {};
  }
  Polynomial q{std::vector<double>(static_cast<size_t>(rem.degree() - den.degree() + 1), 0.0)};
  for (int k = rem.degree() - den.degree(); k >= 0; --k) {
    const double f = rem.c[static_cast<size_t>(k + den.degree())] / den.leading();
    q.c[static_cast<size_t>(k)] = f;
    for (int j = 0; j <= den.degree(); ++j)
      rem.c[static_cast<size_t>(k + j)] -= f * den.c[static_cast<size_t>(j)];
    rem.c[static_cast<size_t>(k + den.degree())] = 0.0;
  }
  if (remainder) *remainder = trim(rem);
  return trim(q);
}

Polynomial even_part_on_axis(const Polynomial& p) {
  Polynomial r;
  for (size_t i = 0; i < p.c.size(); i += 2) r.c.push_back((i / 2) % 2 == 0 ? p.c[i] : -p.c[i]);
  return trim(r);
}

TrackedPolynomial tracked_product(const Polynomial& a, const Polynomial& b) {
  TrackedPolynomial r;
  if (a.is_zero() || b.is_zero()) return r;
  r.value.c.assign(a.c.size() + b.c.size() - 1, 0.0);
  r.scale.assign(r.value.c.size(), 0.0);
  for (size_t i = 0; i < a.c.size(); ++i)
    for (size_t j = 0; j < b.c.size(); ++j) {
      r.value.c[i + j] += a.c[i] * b.c[j];
      r.scale[i + j] += std::fabs(a.c[i] * b.c[j]);
    }
  return r;
}

Polynomial clean_even_part_on_axis(const TrackedPolynomial& p) {
  constexpr double u = std::numeric_limits<double>::epsilon() / 2;
  Polynomial r;
  const double terms = static_cast<double>(p.value.c.size());
  for (size_t i = 0; i < p.value.c.size(); i += 2) {
    double v = (i / 2) % 2 == 0 ? p.value.c[i] : -p.value.c[i];
    // A coefficient that is a sum of products can cancel to a few ulps instead of exactly 0,
    // which would flip the limit at ω → ∞ or at ω = 0; within 16 (n+1) u of its terms it is 0.
    if (std::fabs(v) <= 16.0 * terms * u * p.scale[i]) v = 0.0;
    r.c.push_back(v);
  }
  return trim(r);
}

double evaluate_ratio(const Polynomial& p, const Polynomial& q, double x) {
  if (std::fabs(x) <= 1.0) {
    const double num = p(x), den = q(x);
    if (den == 0.0) {
      if (num == 0.0) return std::numeric_limits<double>::quiet_NaN();
      return std::copysign(std::numeric_limits<double>::infinity(), num);
    }
    return num / den;
  }
  // p(x)/q(x) = x^{dp−dq} · (Σ p_i t^{dp−i}) / (Σ q_i t^{dq−i}), t = 1/x: no overflow of x^n.
  const double t = 1.0 / x;
  auto reversed = [t](const Polynomial& r) {
    double acc = 0.0;
    for (double v : r.c) acc = acc * t + v;
    return acc;
  };
  const double num = reversed(p), den = reversed(q);
  if (den == 0.0) {
    if (num == 0.0) return std::numeric_limits<double>::quiet_NaN();
    return std::copysign(std::numeric_limits<double>::infinity(), num);
  }
  return num / den * std::pow(x, p.degree() - q.degree());
}

}  // namespace ermcsi
