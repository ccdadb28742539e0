// check_spr(): SISO closed forms, the KYP construction, and systems that are not SPR for each of
// the three reasons of the definition.
#include <catch2/catch.hpp>

#include "ermcsi/verify/spr.h"

using namespace ermcsi;

namespace {
Eigen::MatrixXd M1(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }
}  // namespace

TEST_CASE("1/(s + a) is SPR with He G(jω) = a/(a² + ω²)", "[spr]") {
  const double a = 2.0;
  auto v = check_spr(M1(-a), M1(1.0), M1(1.0));
  REQUIRE(v.ok());
  CHECK(v->spr);
  CHECK(v->hurwitz);
  CHECK(v->dc_min_eig == Approx(1.0 / a).epsilon(1e-14));
  // min over the grid is at the top of the grid ω_max = 1e4 ω_c = 2e4.
  CHECK(v->min_eig_omega == Approx(2e4).epsilon(1e-12));
  CHECK(v->min_eig == Approx(a / (a * a + 4e8)).epsilon(1e-6));
  // lim ω² a/(a² + ω²) = a.
  CHECK(v->limit_min_eig == Approx(a).epsilon(1e-14));
  // (1 + ω²/a²) a/(a² + ω²) = 1/a for every ω: the weighted measure is flat.
  CHECK(v->min_weighted_eig == Approx(1.0 / a).epsilon(1e-9));
  CHECK(v->weighted_constant());
  CHECK(v->reason.empty());
}

TEST_CASE("relative degree 2 is not SPR: the limit condition fails", "[spr]") {
  // G = 1/(s + 1)²: CB = 0 and −CAB = −1 < 0 ... and Re G(jω) < 0 above ω = 1.
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -1, -2;
  B << 0, 1;
  C << 1, 0;
  auto v = check_spr(A, B, C);
  REQUIRE(v.ok());
  CHECK_FALSE(v->spr);
  CHECK_FALSE(v->frequency_ok);
  CHECK_FALSE(v->limit_ok);
  CHECK_THAT(v->reason, Catch::Contains("not positive at ω"));
}

TEST_CASE("(s + 1)/((s + 1)(s + 2)) family: SPR, weakly SPR, and not PR", "[spr]") {
  // G = (s + b)/(s² + 3s + 2): Re G(jω) |den|² = 2b + (3 − b) ω² and lim ω² Re G = 3 − b.
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -2, -3;
  B << 0, 1;
  C << 1, 1;  // b = 1: SPR, G(0) = 1/2, limit 2
  auto v = check_spr(A, B, C);
  REQUIRE(v.ok());
  CHECK(v->spr);
  CHECK(v->dc_min_eig == Approx(0.5).epsilon(1e-14));
  CHECK(v->limit_min_eig == Approx(2.0).epsilon(1e-14));
  // b = 1 cancels to 1/(s + 2): with ω_c = 2 the weighted measure is 1/2 at every ω.
  CHECK(v->weighted_constant());
  CHECK(v->min_weighted_eig == Approx(0.5).epsilon(1e-12));
  // b = 1/2: (1 + ω²/4)(1 + 2.5ω²)/((ω² + 1)(ω² + 4)) = (1 + 2.5ω²)/(4(1 + ω²)), 1/4 .. 5/8.
  C << 0.5, 1;
  auto h = check_spr(A, B, C);
  REQUIRE(h.ok());
  CHECK(h->spr);
  CHECK_FALSE(h->weighted_constant());
  CHECK(h->min_weighted_eig == Approx(0.25).epsilon(1e-12));
  CHECK(h->max_weighted_eig == Approx(0.625).epsilon(1e-6));
  C << 1, 1;
  C << 3, 1;  // b = 3: Re G = 6/|den|² > 0 everywhere, but ~ 6/ω⁴: weakly SPR only
  auto w = check_spr(A, B, C);
  REQUIRE(w.ok());
  // At high ω, Re G ≈ 6/ω⁴ also sinks below the rounding level of |G| ≈ 1/ω, so the grid may
  // fail first; either way the verdict is no, and the limit condition pins why.
  CHECK_FALSE(w->spr);
  CHECK_FALSE(w->limit_ok);
  CHECK(w->limit_min_eig == Approx(0.0).margin(1e-14));
  C << -1, 1;  // b = −1: G(0) = −1/2 < 0
  auto x = check_spr(A, B, C);
  REQUIRE(x.ok());
  CHECK_FALSE(x->spr);
  CHECK(x->dc_min_eig == Approx(-0.5).epsilon(1e-14));
  CHECK_THAT(x->reason, Catch::Contains("ω = 0"));
}

TEST_CASE("badly scaled block-diagonal system is judged block by block", "[spr]") {
  // Two decoupled SPR first-order joints, 1/(s + 1e-3) and 1e-6/(s + 1e3): the second block's
  // He G is ~1e-15 of the first one's, far below a norm-relative threshold.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2), B = Eigen::MatrixXd::Identity(2, 2);
  A(0, 0) = -1e-3;
  A(1, 1) = -1e3;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 2);
  C(0, 0) = 1.0;
  C(1, 1) = 1e-6;
  auto v = check_spr(A, B, C);
  REQUIRE(v.ok());
  CHECK(v->spr);
  CHECK(v->dc_min_eig == Approx(1e-9).epsilon(1e-12));
}

TEST_CASE("lightly damped resonance: sign of Re G decided by the numerator zero", "[spr]") {
  // G = (s + b)/(s² + 0.02 s + 1): Re G(jω) |den|² = b + (0.02 − b) ω², so b ∈ (0, 0.02] is SPR
  // and b > 0.02 fails above ω = sqrt(b/(b − 0.02)). With b = 0.019 the margin near the
  // resonance ω = 1 is tiny; the grid includes ω = |λ| = 1 exactly.
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -1, -0.02;
  B << 0, 1;
  C << 0.019, 1;
  auto v = check_spr(A, B, C);
  REQUIRE(v.ok());
  CHECK(v->spr);
  C << 0.0201, 1;  // crossing at ω = sqrt(201) ≈ 14.2 rad/s
  auto w = check_spr(A, B, C);
  REQUIRE(w.ok());
  CHECK_FALSE(w->spr);
  CHECK_FALSE(w->frequency_ok);
}

TEST_CASE("MIMO: the KYP construction C = BᵀP is SPR, a rotated C is not", "[spr]") {
  // Ā of the paper (ω_n = 4/0.3, ζ = 1), P of section IV-C with d = 1.
  const double wn = 4.0 / 0.3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2);
  A(0, 1) = A(2, 3) = 1;
  A(1, 0) = A(3, 2) = -wn * wn;
  A(1, 1) = A(3, 3) = -2 * wn;
  B(1, 0) = B(3, 1) = 1;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 4);
  C(0, 0) = C(1, 2) = 1 / wn;
  C(0, 1) = C(1, 3) = 1 / (wn * wn);
  auto v = check_spr(A, B, C);
  REQUIRE(v.ok());
  CHECK(v->spr);
  CHECK(v->cb_asymmetry == 0.0);
  CHECK(v->limit_min_eig == Approx(1.0 / wn).epsilon(1e-12));  // B_EᵀQB_E/2 = (2d−1)/ω_n
  // Mixing the outputs with an asymmetric rotation makes CB asymmetric: not SPR.
  Eigen::MatrixXd R(2, 2);
  R << 1, 0.5, -0.5, 1;
  auto w = check_spr(A, B, R * C);
  REQUIRE(w.ok());
  CHECK_FALSE(w->spr);
  CHECK_FALSE(w->limit_ok);
  CHECK(w->cb_asymmetry > 0.1);
}

TEST_CASE("feedthrough: D ≻ 0 makes the limit condition hold", "[spr]") {
  SprCheckOptions o;
  o.D = M1(0.5);
  auto v = check_spr(M1(-1.0), M1(1.0), M1(1.0), o);
  REQUIRE(v.ok());
  CHECK(v->spr);
  CHECK(v->feedthrough_min_eig == Approx(0.5));
  o.D = M1(-0.5);
  auto w = check_spr(M1(-1.0), M1(1.0), M1(1.0), o);
  REQUIRE(w.ok());
  CHECK_FALSE(w->spr);
}

TEST_CASE("non-Hurwitz A is not SPR and says which eigenvalue", "[spr]") {
  auto v = check_spr(M1(0.5), M1(1.0), M1(1.0));
  REQUIRE(v.ok());
  CHECK_FALSE(v->spr);
  CHECK_FALSE(v->hurwitz);
  CHECK_THAT(v->reason, Catch::Contains("eigenvalue 0.5"));
}

TEST_CASE("check_spr refusals", "[spr]") {
  SECTION("C of the wrong size") {
    auto v = check_spr(M1(-1), M1(1), Eigen::MatrixXd::Ones(2, 1));
    REQUIRE_FALSE(v.ok());
    CHECK_THAT(v.message(), Catch::Contains("C: size 2x1 must be 1x1"));
  }
  SECTION("omega range reversed") {
    SprCheckOptions o;
    o.omega_min = 10;
    o.omega_max = 1;
    auto v = check_spr(M1(-1), M1(1), M1(1), o);
    REQUIRE_FALSE(v.ok());
    CHECK_THAT(v.message(), Catch::Contains("omega_min"));
  }
  SECTION("grid too coarse") {
    SprCheckOptions o;
    o.points_per_decade = 2;
    auto v = check_spr(M1(-1), M1(1), M1(1), o);
    REQUIRE_FALSE(v.ok());
    CHECK_THAT(v.message(), Catch::Contains("points_per_decade: value 2"));
  }
  SECTION("non-finite B") {
    auto v = check_spr(M1(-1), M1(std::numeric_limits<double>::infinity()), M1(1));
    REQUIRE_FALSE(v.ok());
    CHECK_THAT(v.message(), Catch::Contains("B: has a non-finite entry"));
  }
}
