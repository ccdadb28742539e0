#include <catch2/catch.hpp>

#include <cmath>

#include "ermcsi/verify/polynomial.h"
#include "ermcsi/verify/real_roots.h"

using namespace ermcsi;

namespace {
Polynomial from_roots(const std::vector<double>& roots, double lead = 1.0) {
  Polynomial p{{lead}};
  for (double r : roots) p = p * Polynomial{{-r, 1.0}};
  return p;
}
}  // namespace

TEST_CASE("nonnegative_real_roots finds roots spread over 12 decades", "[verify][roots]") {
  // (x − 1e-6)(x − 1)(x − 1e6)(x + 3): roots known by construction; relative accuracy 1e-10
  // (simple, well-separated roots after balancing are accurate to a few ulps).
  const auto r = nonnegative_real_roots(from_roots({1e-6, 1.0, 1e6, -3.0}, 1e9));
  REQUIRE(r.size() == 3);
  CHECK(r[0] == Approx(1e-6).epsilon(1e-10));
  CHECK(r[1] == Approx(1.0).epsilon(1e-10));
  CHECK(r[2] == Approx(1e6).epsilon(1e-10));
}

TEST_CASE("nonnegative_real_roots: zero, none, double root, zero polynomial", "[verify][roots]") {
  // x² (x − 5): the root at 0 is exact (trailing zeros), 5 to 1e-12.
  const auto a = nonnegative_real_roots(Polynomial{{0.0, 0.0, -5.0, 1.0}});
  REQUIRE(a.size() == 2);
  CHECK(a[0] == 0.0);
  CHECK(a[1] == Approx(5.0).epsilon(1e-12));
  // x² + 1 and (x + 1)(x + 2): no non-negative real roots.
  CHECK(nonnegative_real_roots(Polynomial{{1.0, 0.0, 1.0}}).empty());
  CHECK(nonnegative_real_roots(from_roots({-1.0, -2.0})).empty());
  // (x − 2)²: a double root is found to ~sqrt(u) ≈ 1e-8 relative.
  const auto d = nonnegative_real_roots(from_roots({2.0, 2.0}));
  REQUIRE_FALSE(d.empty());
  CHECK(d[0] == Approx(2.0).epsilon(1e-7));
  CHECK(nonnegative_real_roots(Polynomial{}).empty());
  CHECK(nonnegative_real_roots(Polynomial{{3.0}}).empty());
}

TEST_CASE("nonnegative_real_roots at the paper's scale (beta = 1e9, eps = 1e-3)", "[verify][roots]") {
  // 11 − 9e6 x (the K_F numerator for eps = eps0 = 1e-3): root 11/9e6 exactly.
  const auto r = nonnegative_real_roots(Polynomial{{11.0, -9e6}});
  REQUIRE(r.size() == 1);
  CHECK(r[0] == Approx(11.0 / 9e6).epsilon(1e-14));
  // Two close roots 1 and 1 + 2^-20 (near-double) beside 2^26; these coefficients are exact in
  // double, so the roots are exactly these. No method can resolve them better than the
  // evaluation limit u Σ|c_i| / |p'(r)| ≈ 1.1e-16 · 2.7e8 / 64 ≈ 5e-10, hence 2e-9.
  const double h = std::ldexp(1.0, -20), big = std::ldexp(1.0, 26);
  const auto c = nonnegative_real_roots(from_roots({1.0, 1.0 + h, big}));
  REQUIRE(c.size() == 3);
  CHECK(c[0] == Approx(1.0).epsilon(2e-9));
  CHECK(c[1] == Approx(1.0 + h).epsilon(2e-9));
  CHECK(c[1] > c[0]);
  CHECK(c[2] == Approx(big).epsilon(1e-12));
}

TEST_CASE("polynomial helpers: axis real part, deflate, divide, ratio", "[verify][roots]") {
  // (1 + s)(1 − s) = 1 − s²: on the axis 1 + x.
  const Polynomial even = even_part_on_axis(Polynomial{{1.0, 0.0, -1.0}});
  REQUIRE(even.c == std::vector<double>{1.0, 1.0});
  // (x − 3)(x + 1) / (x − 3) = x + 1.
  CHECK(deflate(Polynomial{{-3.0, -2.0, 1.0}}, 3.0).c == std::vector<double>{1.0, 1.0});
  Polynomial rem;
  const Polynomial q = divide(Polynomial{{2.0, 0.0, 3.0, 0.0, 1.0}}, Polynomial{{1.0, 0.0, 1.0}}, &rem);
  CHECK(q.c == std::vector<double>{2.0, 0.0, 1.0});  // (s²+1)(s²+2) = s⁴ + 3s² + 2
  CHECK(rem.is_zero());
  // (1 + 2x³)/(x³) at x = 1e200 → 2 without overflow.
  CHECK(evaluate_ratio(Polynomial{{1.0, 0.0, 0.0, 2.0}}, Polynomial{{0.0, 0.0, 0.0, 1.0}}, 1e200) ==
        Approx(2.0));
}
