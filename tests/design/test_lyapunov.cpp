// Bartels–Stewart Lyapunov solver against a second method (the Kronecker system in long double),
// closed forms, and the SLICOT SB03QD documentation example.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "ermcsi/design/lyapunov.h"
#include "support/random_matrices.h"

using ermcsi::solve_lyapunov;
using ermcsi::solve_lyapunov_kronecker;

namespace {

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

using ermcsi_test::hurwitz_pairs;
using ermcsi_test::random_spd;

}  // namespace

TEST_CASE("scalar Lyapunov equation has P = q / (2a)", "[lyapunov]") {
  // -a p - a p = -q  =>  p = q / (2a): exact in binary for these values.
  auto s = solve_lyapunov(Eigen::MatrixXd::Constant(1, 1, -4.0), Eigen::MatrixXd::Constant(1, 1, 2.0));
  REQUIRE(s.ok());
  CHECK(s->P(0, 0) == Approx(0.25).epsilon(1e-15));
  CHECK(s->residual <= 1e-15);
  CHECK(s->condition_method == "kronecker-svd");
  CHECK(s->sep == Approx(8.0).epsilon(1e-14));
}

TEST_CASE("SLICOT SB03QD example: A'X + XA = C", "[lyapunov]") {
  Eigen::MatrixXd A(3, 3), C(3, 3);
  A << 3, 1, 1, 1, 3, 0, 0, 0, 3;
  C << 25, 24, 15, 24, 32, 8, 15, 8, 40;
  // Our convention is AᵀP + PA = −Q, so Q = −C.
  auto s = solve_lyapunov(A, -C);
  REQUIRE(s.ok());
  // The documentation prints X to 4 decimals: row 1 = [3.2604 2.7187 1.8616].
  CHECK(s->P(0, 0) == Approx(3.2604).margin(5e-5));
  CHECK(s->P(0, 1) == Approx(2.7187).margin(5e-5));
  CHECK(s->P(0, 2) == Approx(1.8616).margin(5e-5));
  // The printed digits only pin 4 decimals; the second method pins the rest.
  auto k = solve_lyapunov_kronecker(A, -C);
  REQUIRE(k.ok());
  CHECK(rel(s->P, *k) <= 1e-14);
  CHECK(s->relative_residual <= 1e-15);
  // sep(Aᵀ, −A) = σ_min(I⊗Aᵀ + Aᵀ⊗I) > 0 and the problem is well conditioned.
  CHECK(s->sep > 1.0);
  CHECK(s->condition < 100.0);
}

TEST_CASE("dense random 12x12 Hurwitz A agrees with the long-double Kronecker solve", "[lyapunov]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Eigen::MatrixXd A = hurwitz_pairs(12, seed);
    const Eigen::MatrixXd Q = random_spd(12, seed + 100);
    auto s = solve_lyapunov(A, Q);
    REQUIRE(s.ok());
    auto k = solve_lyapunov_kronecker(A, Q);
    REQUIRE(k.ok());
    INFO("seed " << seed << " condition " << s->condition);
    // Well-conditioned problems must match to 1e-13 (issue 2); allow cond·1e-15 above that.
    CHECK(rel(s->P, *k) <= std::max(1e-13, s->condition * 1e-15));
    CHECK(s->relative_residual <= 1e-15);
    CHECK(s->symmetry_error <= std::max(1e-13, s->condition * 1e-15));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(s->P);
    CHECK(es.eigenvalues().minCoeff() > 0.0);  // Lyapunov theorem: A Hurwitz, Q ≻ 0 => P ≻ 0
  }
}

TEST_CASE("1-norm condition estimate is within a factor n of the exact 2-norm value", "[lyapunov]") {
  const Eigen::MatrixXd A = hurwitz_pairs(10, 7);
  const Eigen::MatrixXd Q = random_spd(10, 8);
  ermcsi::LyapunovOptions exact, estimate;
  exact.kronecker_max_order = 16;  // the default computes it exactly only up to n = 2
  estimate.kronecker_max_order = 0;
  auto e = solve_lyapunov(A, Q, exact);
  auto h = solve_lyapunov(A, Q, estimate);
  REQUIRE(e.ok());
  REQUIRE(h.ok());
  CHECK(h->condition_method == "1-norm estimate");
  // ‖K⁻¹‖₁ and ‖K⁻¹‖₂ differ by at most sqrt(N) = n for N = n² (and the estimator is a lower
  // bound of the 1-norm, usually exact): so sep differs by a factor within [1/n, n].
  const double ratio = h->sep / e->sep;
  CHECK(ratio >= 1.0 / 10.0);
  CHECK(ratio <= 10.0);
  CHECK(rel(h->P, e->P) == 0.0);  // the solve itself does not depend on the estimator
}

TEST_CASE("ill-conditioned problem is flagged by the condition estimate and still accurate to cond*eps",
          "[lyapunov]") {
  // Nearly defective, badly scaled A: eigenvalues −1 and −1e-4, strong coupling.
  Eigen::MatrixXd A(2, 2);
  A << -1e-4, 1e3, 0.0, -1.0;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  auto s = solve_lyapunov(A, Q);
  REQUIRE(s.ok());
  auto k = solve_lyapunov_kronecker(A, Q);
  REQUIRE(k.ok());
  CHECK(s->condition > 1e6);
  CHECK(rel(s->P, *k) <= s->condition * 1e-15);
}

TEST_CASE("refinement never hurts and the unrefined solve is already accurate", "[lyapunov]") {
  const Eigen::MatrixXd A = hurwitz_pairs(12, 11);
  const Eigen::MatrixXd Q = random_spd(12, 12);
  ermcsi::LyapunovOptions none;
  none.refinement_steps = 0;
  auto s0 = solve_lyapunov(A, Q, none);
  auto s1 = solve_lyapunov(A, Q);
  auto k = solve_lyapunov_kronecker(A, Q);
  REQUIRE((s0.ok() && s1.ok() && k.ok()));
  CHECK(s0->refinement_steps == 0);
  CHECK(s1->refinement_steps == 1);
  CHECK(rel(s0->P, *k) <= 1e-12);
  CHECK(rel(s1->P, *k) <= rel(s0->P, *k) * 1.5 + 1e-16);
}

TEST_CASE("Lyapunov refusals", "[lyapunov]") {
  const Eigen::MatrixXd I2 = Eigen::MatrixXd::Identity(2, 2);
  SECTION("non-square A") {
    auto s = solve_lyapunov(Eigen::MatrixXd::Zero(2, 3), I2);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().code == ermcsi::ErrorCode::kInvalidInput);
    CHECK_THAT(s.message(), Catch::Contains("A:"));
  }
  SECTION("size mismatch") {
    auto s = solve_lyapunov(-I2, Eigen::MatrixXd::Identity(3, 3));
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.message(), Catch::Contains("Q: size 3x3"));
  }
  SECTION("asymmetric Q") {
    Eigen::MatrixXd Q = I2;
    Q(0, 1) = 0.5;
    auto s = solve_lyapunov(-I2, Q);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.message(), Catch::Contains("not symmetric"));
  }
  SECTION("non-finite A") {
    Eigen::MatrixXd A = -I2;
    A(1, 0) = std::nan("");
    auto s = solve_lyapunov(A, I2);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.message(), Catch::Contains("non-finite"));
  }
  SECTION("singular operator: eigenvalues ±1 give λ_1 + λ_2 = 0") {
    Eigen::MatrixXd A(2, 2);
    A << 1, 0, 0, -1;
    auto s = solve_lyapunov(A, I2);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().code == ermcsi::ErrorCode::kNumericalFailure);
    CHECK_THAT(s.message(), Catch::Contains("singular"));
  }
  SECTION("bad options") {
    ermcsi::LyapunovOptions o;
    o.refinement_steps = 9;
    auto s = solve_lyapunov(-I2, I2, o);
    REQUIRE_FALSE(s.ok());
    CHECK_THAT(s.message(), Catch::Contains("refinement_steps: value 9"));
  }
}

TEST_CASE("lyap: MATLAB's documented example lyap(A', Q) and its transpose convention",
          "[design][lyap]") {
  // MATLAB: X = lyap([1 2; -3 -4], [3 1; 1 1]) = [37/6 -23/6; -23/6 3] solves AX + XAᵀ + Q = 0
  // (checked by hand: 2a + 4b + 3 = 0, −3a − 3b + 2c + 1 = 0, −6b − 8c + 1 = 0). Aᵀ P + P A = −Q
  // with A = [1 2; -3 -4]ᵀ is the same equation.
  Eigen::MatrixXd Am(2, 2), Q(2, 2), X(2, 2);
  Am << 1, 2, -3, -4;
  Q << 3, 1, 1, 1;
  X << 37.0 / 6.0, -23.0 / 6.0, -23.0 / 6.0, 3.0;
  auto r = ermcsi::lyap(Am.transpose(), Q);
  REQUIRE(r);
  CHECK(rel(r->solution.P, X) < 1e-15);
  CHECK(r->hurwitz);
  CHECK(r->spectral_abscissa == Approx(-1.0));  // λ = −1, −2
  CHECK(r->passed());
  CHECK(r->reason.empty());
  CHECK(r->min_eig_P > 0.0);
  CHECK(r->forward_error_bound_rigorous);
  // A well-conditioned problem: the bound is a few ulps (the X above is itself rounded, so the
  // bound is checked against an exact solution in the next test).
  CHECK(r->forward_error_bound > 0.0);
  CHECK(r->forward_error_bound < 1e-14);
}

TEST_CASE("lyap: the forward-error bound covers the error of an ill-conditioned problem",
          "[design][lyap]") {
  // A = [[-h, 1], [0, -h]] with h = 2^-12: a Jordan-like block, sep(Aᵀ, −A) ~ h², condition
  // ~1e7. P is chosen with small integer entries and Q = −(AᵀP + PA) is exact in binary (h is a
  // power of two), so the true solution is known exactly.
  const double h = std::ldexp(1.0, -12);
  Eigen::MatrixXd A(2, 2), P(2, 2);
  A << -h, 1, 0, -h;
  P << 3, -1, -1, 2;
  const Eigen::MatrixXd Q = -(A.transpose() * P + P * A);
  auto r = ermcsi::lyap(A, Q);
  REQUIRE(r);
  const double err = (r->solution.P - P).norm() / r->solution.P.norm();
  CHECK(r->solution.condition > 1e6);
  CHECK(err <= r->forward_error_bound);
  // Not vacuous: within a few orders of magnitude of κ·ε.
  CHECK(r->forward_error_bound < 1e3 * r->solution.condition * 2.2e-16);
  // The 1-norm estimate path (kronecker_max_order 0) gives an estimate, also covering it here.
  ermcsi::LyapOptions est;
  est.solver.kronecker_max_order = 0;
  auto e = ermcsi::lyap(A, Q, est);
  REQUIRE(e);
  CHECK_FALSE(e->forward_error_bound_rigorous);
  CHECK(err <= e->forward_error_bound);
}

TEST_CASE("lyap: a non-Hurwitz A is a verdict, a singular one an error", "[design][lyap]") {
  Eigen::MatrixXd A(2, 2), Q = Eigen::MatrixXd::Identity(2, 2);
  A << 1, 0, 0, -2;  // λ_i + λ_j = 2, −1, −4: uniquely solvable
  auto r = ermcsi::lyap(A, Q);
  REQUIRE(r);
  CHECK_FALSE(r->hurwitz);
  CHECK_FALSE(r->passed());
  CHECK_THAT(r->reason, Catch::Contains("not Hurwitz"));
  CHECK(r->solution.P(0, 0) == Approx(-0.5));  // 2p = −1
  CHECK(r->solution.P(1, 1) == Approx(0.25));  // −4p = −1
  CHECK(r->min_eig_P < 0.0);
  A << 1, 0, 0, -1;  // λ_1 + λ_2 = 0
  auto s = ermcsi::lyap(A, Q);
  REQUIRE_FALSE(s);
  CHECK(s.error().code == ermcsi::ErrorCode::kNumericalFailure);
  Eigen::MatrixXd asym(2, 2);
  asym << 1, 2, 0, 1;
  auto bad = ermcsi::lyap(-Eigen::MatrixXd::Identity(2, 2), asym);
  REQUIRE_FALSE(bad);
  CHECK(bad.error().code == ermcsi::ErrorCode::kInvalidInput);
  ermcsi::LyapOptions o;
  o.residual_tolerance = 0.0;
  CHECK_FALSE(ermcsi::lyap(-Eigen::MatrixXd::Identity(2, 2), Q, o));
}

TEST_CASE("Lyapunov defaults: the exact Kronecker SVD up to n = 2 in solve_lyapunov, 16 in lyap",
          "[lyapunov]") {
  const Eigen::MatrixXd A = hurwitz_pairs(4, 21);
  const Eigen::MatrixXd Q = random_spd(4, 22);
  auto s = solve_lyapunov(A, Q);
  auto l = ermcsi::lyap(A, Q);
  REQUIRE((s.ok() && l.ok()));
  CHECK(s->condition_method == "1-norm estimate");
  CHECK(l->solution.condition_method == "kronecker-svd");
  CHECK(l->forward_error_bound_rigorous);
  // The estimate works on the operator in Schur coordinates, whose 2-norm inverse is the same:
  // its sep lies within a factor n of the exact one.
  CHECK(s->sep / l->solution.sep >= 1.0 / 4.0);
  CHECK(s->sep / l->solution.sep <= 4.0);
  CHECK(rel(s->P, l->solution.P) == 0.0);  // the solve itself does not depend on the estimator
  auto two = solve_lyapunov(A.topLeftCorner(2, 2), Q.topLeftCorner(2, 2));
  REQUIRE(two.ok());
  CHECK(two->condition_method == "kronecker-svd");
}

TEST_CASE("Lyapunov: the small-storage path (n <= 8) and the heap path agree around n = 8",
          "[lyapunov]") {
  // n = 8 runs on fixed-capacity storage, n = 9 on the heap; each must match the long-double
  // Kronecker solve to the same 1e-13 as the 12x12 test above.
  for (int n : {7, 8, 9}) {
    const Eigen::MatrixXd A = hurwitz_pairs(n, 30 + n);
    const Eigen::MatrixXd Q = random_spd(n, 40 + n);
    auto s = solve_lyapunov(A, Q);
    auto k = solve_lyapunov_kronecker(A, Q);
    REQUIRE((s.ok() && k.ok()));
    INFO("n " << n << " condition " << s->condition);
    CHECK(rel(s->P, *k) <= std::max(1e-13, s->condition * 1e-15));
    CHECK(s->relative_residual <= 1e-15);
  }
}
