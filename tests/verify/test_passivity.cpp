// Exact OSP verdicts (issue 3). Every expected number is derived by hand in the comment above
// it, with x = ω², N(jω) D(−jω) expanded, Re[1/G] = Re[D(jω) N(−jω)]/|N(jω)|² and
// Re G = Re[N(jω) D(−jω)]/|D(jω)|². Tolerances: 1e-9 relative for values computed exactly
// (closed-form critical points, limits); the cross-check grid must agree to its own resolution.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <limits>
#include <random>

#include "ermcsi/verify/paper_filters.h"
#include "ermcsi/verify/passivity.h"

using namespace ermcsi;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

FilterVerdict check(std::vector<double> num, std::vector<double> den, FilterCheckOptions o = {}) {
  auto g = make_transfer_function(std::move(num), std::move(den));
  REQUIRE(g.ok());
  auto v = check_filter(*g, o);
  REQUIRE(v.ok());
  CHECK(v->grid.consistent);
  return *v;
}
FilterVerdict check(const TransferFunction& g, FilterCheckOptions o = {}) {
  auto v = check_filter(g, o);
  REQUIRE(v.ok());
  CHECK(v->grid.consistent);
  return *v;
}
}  // namespace

TEST_CASE("1/(s+1): rho* = 1, nu* = 0 at infinity", "[verify][passivity]") {
  // 1/G = s + 1, Re = 1 for every ω. Re G = 1/(1 + x) → 0 as ω → ∞ (never attained).
  const auto v = check({1}, {1, 1});
  CHECK(v.stable);
  CHECK(v.osp);
  CHECK(v.output_index.value == Approx(1.0).epsilon(1e-12));
  CHECK(v.input_index.value == 0.0);
  CHECK(std::isinf(v.input_index.frequency));
  CHECK(v.negative_real_bands.empty());
}

TEST_CASE("(s+2)/(s+1): rho* = 1/2 at 0, nu* = 1 at infinity", "[verify][passivity]") {
  // Re[1/G] = Re[(1 + jω)(2 − jω)]/(4 + x) = (2 + x)/(4 + x), increasing: 1/2 at ω = 0.
  // Re G = (2 + x)/(1 + x), decreasing to 1.
  const auto v = check({1, 2}, {1, 1});
  CHECK(v.osp);
  CHECK(v.output_index.value == Approx(0.5).epsilon(1e-12));
  CHECK(v.output_index.frequency == 0.0);
  CHECK(v.input_index.value == Approx(1.0).epsilon(1e-12));
  CHECK(std::isinf(v.input_index.frequency));
}

TEST_CASE("1/(s+1)^2: not OSP, nu* = -1/8 at sqrt(3), band (1, inf)", "[verify][passivity]") {
  // 1/G = (s+1)², Re = 1 − x → −∞. Re G = (1 − x)/(1 + x)², derivative ∝ (x − 3): minimum
  // −2/16 = −1/8 at x = 3. Re G < 0 exactly for ω > 1.
  const auto v = check({1}, {1, 2, 1});
  CHECK(v.stable);
  CHECK_FALSE(v.osp);
  CHECK(v.output_index.value == -kInf);
  CHECK(std::isinf(v.output_index.frequency));
  CHECK(v.input_index.value == Approx(-0.125).epsilon(1e-10));
  CHECK(v.input_index.frequency == Approx(std::sqrt(3.0)).epsilon(1e-8));
  REQUIRE(v.negative_real_bands.size() == 1);
  CHECK(v.negative_real_bands[0].low == Approx(1.0).epsilon(1e-12));
  CHECK(v.negative_real_bands[0].high == kInf);
}

TEST_CASE("lead 10(s+1)/(s+10) and lag (0.1s+1)/(s+1)", "[verify][passivity]") {
  // Lead: 1/G = (0.1s + 1)/(s + 1): Re = (1 + 0.1x)/(1 + x), decreasing from 1 to 0.1 (limit).
  // Re G = (1 + 0.1x)/(1 + 0.01x) · ... = 10(10 + x)/(100 + x)·... ; directly: Re G =
  // Re[(10jω + 10)(10 − jω)]/(100 + x) = (100 + 10x)/(100 + x): increasing from 1 to 10.
  const auto lead = check({10, 10}, {1, 10});
  CHECK(lead.osp);
  CHECK(lead.output_index.value == Approx(0.1).epsilon(1e-12));
  CHECK(std::isinf(lead.output_index.frequency));
  CHECK(lead.input_index.value == Approx(1.0).epsilon(1e-12));
  CHECK(lead.input_index.frequency == 0.0);
  // Lag: 1/G = (s + 1)/(0.1s + 1): Re = (1 + 0.1x)/(1 + 0.01x) increasing 1 → 10; Re G =
  // (1 + 0.1x)/(1 + x) decreasing 1 → 0.1.
  const auto lag = check({0.1, 1}, {1, 1});
  CHECK(lag.osp);
  CHECK(lag.output_index.value == Approx(1.0).epsilon(1e-12));
  CHECK(lag.output_index.frequency == 0.0);
  CHECK(lag.input_index.value == Approx(0.1).epsilon(1e-12));
}

TEST_CASE("MATLAB getPassiveIndex example (s^3+s^2+5s+0.1)/(s^3+2s^2+3s+4)", "[verify][passivity]") {
  // N(jω) = (0.1 − x) + jω(5 − x), D(jω) = (4 − 2x) + jω(3 − x):
  //   R  = Re N D̄ = (0.1 − x)(4 − 2x) + x(5 − x)(3 − x) = x³ − 6x² + 10.8x + 0.4
  //   |N|² = x³ − 9x² + 24.8x + 0.01,  |D|² = x³ − 2x² − 7x + 16.
  // ν* = R(0)/|D(0)|² = 0.4/16 = 0.025 (MATLAB: 0.0250); ρ* = min R/|N|² ≈ 0.2583 (MATLAB),
  // confirmed here by golden-section search on the closed form R/|N|² (a second method).
  const auto v = check({1, 1, 5, 0.1}, {1, 2, 3, 4});
  CHECK(v.stable);
  CHECK(v.osp);
  CHECK(v.input_index.value == Approx(0.025).epsilon(1e-12));
  CHECK(v.input_index.frequency == 0.0);
  CHECK(v.output_index.value == Approx(0.2583).margin(5e-5));
  auto f = [](double x) {
    return (x * x * x - 6 * x * x + 10.8 * x + 0.4) / (x * x * x - 9 * x * x + 24.8 * x + 0.01);
  };
  double a = 1.0, b = 5.0;
  const double r = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    (f(c) < f(d) ? b : a) = (f(c) < f(d) ? d : c);
  }
  CHECK(v.output_index.value == Approx(f(0.5 * (a + b))).epsilon(1e-10));
  CHECK(v.output_index.frequency == Approx(std::sqrt(0.5 * (a + b))).epsilon(1e-6));
  // The grid (a different evaluation, from G(jω) directly, which also samples the exact
  // minimiser) is never below the exact value beyond rounding, and matches it there to 1e-12.
  CHECK(v.grid.output_index.value >= v.output_index.value * (1 - 1e-12));
  CHECK(v.grid.output_index.value == Approx(v.output_index.value).epsilon(1e-12));
}

TEST_CASE("s/(s^2+0.2s+1): zero at s = 0, rho* = 0.2 for every frequency", "[verify][passivity]") {
  // 1/G = s + 0.2 + 1/s: Re = 0.2 exactly (the limit at the zero ω = 0 included).
  // Re G = 0.2x/((1 − x)² + 0.04x) >= 0, → 0 at ω = 0 and ω → ∞: ν* = 0 (boundary).
  const auto v = check({1, 0}, {1, 0.2, 1});
  CHECK(v.osp);
  CHECK(v.output_index.value == Approx(0.2).epsilon(1e-12));
  CHECK(v.input_index.value == 0.0);
  CHECK(v.input_index.boundary);
  CHECK(v.negative_real_bands.empty());
}

TEST_CASE("boundary rho* = 0 exactly is reported as not OSP", "[verify][passivity]") {
  // (s² + s + 1)/(s² + s + 4): Re[D N̄] = (4 − x)(1 − x) + x = (x − 2)², |N|² = x² − x + 1 > 0,
  // so Re[1/G] >= 0 with equality exactly at ω = √2: ρ* = 0, the boundary.
  const auto v = check({1, 1, 1}, {1, 1, 4});
  CHECK(v.stable);
  CHECK_FALSE(v.osp);
  CHECK(v.output_index.value == 0.0);
  CHECK(v.output_index.boundary);
  CHECK(v.output_index.frequency == Approx(std::sqrt(2.0)).epsilon(1e-7));
  CHECK(v.negative_real_bands.empty());  // touches 0, never below
  CHECK(v.reason.find("boundary") != std::string::npos);
  // (s + 1)/(s² + s + 1): 1/G = s + 1/(s + 1), Re = 1/(1 + x) → 0 only as ω → ∞.
  const auto at_inf = check({1, 1}, {1, 1, 1});
  CHECK_FALSE(at_inf.osp);
  CHECK(at_inf.output_index.value == 0.0);
  CHECK(at_inf.output_index.boundary);
  CHECK(std::isinf(at_inf.output_index.frequency));
}

TEST_CASE("zeros of G on the imaginary axis: limits", "[verify][passivity]") {
  // Notch (s² + 1)/(s² + s + 1): 1/G = 1 + s/(s² + 1), the second term is purely imaginary on
  // the axis, so Re[1/G] = 1 everywhere including the limit at ω = 1: OSP, ρ* = 1.
  // Re G = (1 − x)²/((1 − x)² + x) >= 0 touches 0 at ω = 1: ν* = 0.
  const auto notch = check({1, 0, 1}, {1, 1, 1});
  CHECK(notch.osp);
  CHECK(notch.output_index.value == Approx(1.0).epsilon(1e-9));
  CHECK(notch.input_index.value == Approx(0.0).margin(1e-12));
  // (s² + 1)/((s + 1)(s + 2)): 1/G = 1 + (3s + 1)/(s² + 1), Re = 1 + 1/(1 − x), unbounded below
  // just above ω = 1.
  const auto pole = check({1, 0, 1}, {1, 3, 2});
  CHECK_FALSE(pole.osp);
  CHECK(pole.output_index.value == -kInf);
  CHECK(pole.output_index.frequency == Approx(1.0).epsilon(1e-9));
}

TEST_CASE("paper type 1 at alpha=1e7, beta=1e9, eps=eps0=0.1: both filters OSP", "[verify][passivity][paper]") {
  // G_P = (βs + c)/(s + ε), c = βε + α = 1.1e8: Re[1/G_P] = (εc + βx)/(c² + β²x), monotone,
  // ρ* = ε/c = 0.1/1.1e8 = 9.0909e-10 at ω = 0; Re G_P = β + αε/(ε² + x) → ν* = β = 1e9 (∞).
  auto pair = paper_filter_pair(FilterType::kType1, FilterParameters{});
  REQUIRE(pair.ok());
  const auto gp = check(pair->G_P);
  CHECK(gp.osp);
  CHECK(gp.output_index.value == Approx(0.1 / 1.1e8).epsilon(1e-10));
  CHECK(gp.output_index.frequency == 0.0);
  CHECK(gp.input_index.value == Approx(1e9).epsilon(1e-12));
  // K_F = (βs + c)/(s + 0.1)²: Re[1/K] = (ε0εc + (βε0 − α)x)/(c² + β²x): 0.01/1.1e8 = 9.0909e-11
  // at ω = 0 and (1e8 − 1e7)/1e18 = 9e-11 as ω → ∞, so ρ* = 9e-11 (the limit).
  // Re K = (cε² + (2εβ − c)x)/(ε² + x)² > 0 → 0: ν* = 0 at ∞.
  const auto kf = check(kf_path(pair->G_F, 0.1));
  CHECK(kf.osp);
  CHECK(kf.output_index.value == Approx(9e-11).epsilon(1e-9));
  CHECK(std::isinf(kf.output_index.frequency));
  CHECK(kf.input_index.value == 0.0);
  CHECK(kf.negative_real_bands.empty());
}

TEST_CASE("paper type 2 G_P is not OSP: Re[1/G_P] = (1 - gamma^2 w^2)/beta", "[verify][passivity][paper]") {
  // With τ = √2 and u = γ²x: Re G_P = β(1 − u)/(1 + u²); d/du = 0 at u² − 2u − 1 = 0, u = 1 + √2:
  // ν* = −β√2/(4 + 2√2) = −β(√2 − 1)/2 ≈ −2.0711e8 at ω = √(1 + √2)/γ, for any γ.
  for (double gamma : {0.01, 0.04}) {
    FilterParameters p;
    p.gamma = gamma;
    auto pair = paper_filter_pair(FilterType::kType2, p);
    REQUIRE(pair.ok());
    const auto gp = check(pair->G_P);
    CHECK(gp.stable);
    CHECK_FALSE(gp.osp);
    CHECK(gp.output_index.value == -kInf);
    CHECK(std::isinf(gp.output_index.frequency));
    CHECK(gp.input_index.value == Approx(-1e9 * (std::sqrt(2.0) - 1) / 2).epsilon(1e-9));
    CHECK(gp.input_index.frequency == Approx(std::sqrt(1 + std::sqrt(2.0)) / gamma).epsilon(1e-8));
    REQUIRE(gp.negative_real_bands.size() == 1);
    CHECK(gp.negative_real_bands[0].low == Approx(1.0 / gamma).epsilon(1e-10));
    CHECK(gp.negative_real_bands[0].high == kInf);
    // Band-restricted verdict beside the global one: on [0, 1/(2γ)], Re[1/G_P] decreases to
    // (1 − 1/4)/β = 7.5e-10 at the upper edge: OSP in that band only.
    FilterCheckOptions o;
    o.band = std::make_pair(0.0, 0.5 / gamma);
    const auto banded = check(pair->G_P, o);
    REQUIRE(banded.band);
    CHECK(banded.band->osp);
    CHECK_FALSE(banded.osp);
    CHECK(banded.band->output_index.value == Approx(0.75e-9).epsilon(1e-10));
    CHECK(banded.band->output_index.frequency == Approx(0.5 / gamma).epsilon(1e-12));
  }
}

TEST_CASE("PI law beta + alpha/q (Remark 1): not OSP", "[verify][passivity][paper]") {
  // G = (βs + α)/s: a pole at 0 (not asymptotically stable); Re[1/G] = βx/(α² + β²x), 0 at ω=0.
  // Re G = β exactly (limit at the pole included).
  auto pair = paper_filter_pair(FilterType::kPi, FilterParameters{});
  REQUIRE(pair.ok());
  const auto gp = check(pair->G_P);
  CHECK_FALSE(gp.stable);
  CHECK_FALSE(gp.osp);
  CHECK(gp.output_index.value == 0.0);
  CHECK(gp.output_index.boundary);
  CHECK(gp.input_index.value == Approx(1e9).epsilon(1e-12));
  // K_F: (βs + α)/(s(s + ε0)): Re[1/K] = (βε0 − α)x/(α² + β²x): 0 at ω = 0.
  const auto kf = check(kf_path(pair->G_F, 0.1));
  CHECK_FALSE(kf.osp);
  CHECK(kf.output_index.value == 0.0);
}

TEST_CASE("scaling alpha, beta by 1e6 and 1e-6 keeps every verdict (rho* scales as 1/k)", "[verify][passivity]") {
  // G_P and K_F of type 1 are β·(…)(α/β): multiplying α and β by k multiplies G by k and
  // ρ* by 1/k (see osp_conditions.h), so k·ρ*(k) = ρ*(1) to 1e-9.
  FilterParameters base;
  auto p0 = paper_filter_pair(FilterType::kType1, base);
  REQUIRE(p0.ok());
  const double gp0 = check(p0->G_P).output_index.value;
  const double kf0 = check(kf_path(p0->G_F, base.eps0)).output_index.value;
  for (double k : {1e6, 1e-6}) {
    FilterParameters p = base;
    p.alpha *= k;
    p.beta *= k;
    auto pair = paper_filter_pair(FilterType::kType1, p);
    REQUIRE(pair.ok());
    const auto gp = check(pair->G_P);
    const auto kf = check(kf_path(pair->G_F, p.eps0));
    CHECK(gp.osp);
    CHECK(kf.osp);
    CHECK(k * gp.output_index.value == Approx(gp0).epsilon(1e-9));
    CHECK(k * kf.output_index.value == Approx(kf0).epsilon(1e-9));
    p.gamma = 0.01;
    auto t2 = paper_filter_pair(FilterType::kType2, p);
    REQUIRE(t2.ok());
    CHECK_FALSE(check(t2->G_P).osp);
  }
}

TEST_CASE("beta = 1e9 with eps = eps0 = 1e-3 (12 decades apart)", "[verify][passivity]") {
  // K_F: ρ* = min(ε0ε/(βε+α), (βε0 − α)/β²). α = 1e7: βε0 = 1e6 < α, ρ* = −9e6/1e18 = −9e-12
  // (limit ω → ∞; Re[1/K] < 0 for x > 11/9e6). α = 1e5: βε0 > α, ρ* = min(1e-6/1.1e6,
  // 9e5/1e18) = 9e-13 (the limit, since 9.0909e-13 at ω = 0 is larger).
  FilterParameters p;
  p.eps = p.eps0 = 1e-3;
  auto bad = paper_filter_pair(FilterType::kType1, p);
  REQUIRE(bad.ok());
  const auto v1 = check(kf_path(bad->G_F, p.eps0));
  CHECK_FALSE(v1.osp);
  CHECK(v1.output_index.value == Approx(-9e-12).epsilon(1e-9));
  REQUIRE(v1.negative_real_bands.size() == 1);
  // Re K < 0 ⇔ cε² + (2εβ − c)x < 0 with c = 1.001e7... here (s+ε)² shared: Re K numerator
  // c ε² + (2εβ − c) x, c = βε + α = 1.1e7: 2εβ − c = 2e6 − 1.1e7 < 0, so the band starts at
  // x = cε²/(c − 2εβ) = 11/9e6.
  CHECK(v1.negative_real_bands[0].low == Approx(std::sqrt(11.0 / 9e6)).epsilon(1e-9));
  p.alpha = 1e5;
  auto good = paper_filter_pair(FilterType::kType1, p);
  REQUIRE(good.ok());
  const auto v2 = check(kf_path(good->G_F, p.eps0));
  CHECK(v2.osp);
  CHECK(v2.output_index.value == Approx(9e-13).epsilon(1e-9));
}

TEST_CASE("refusals: improper, zero denominator, non-finite, empty, NaN parameter, bad options",
          "[verify][passivity]") {
  CHECK(make_transfer_function({1, 0, 0}, {1, 1}).error().code == ErrorCode::kInvalidInput);
  CHECK_FALSE(make_transfer_function({1}, {0, 0}).ok());
  CHECK_FALSE(make_transfer_function({1, std::nan("")}, {1, 1}).ok());
  CHECK_FALSE(make_transfer_function({1}, {1, kInf}).ok());
  CHECK_FALSE(make_transfer_function({}, {1}).ok());
  FilterParameters p;
  p.alpha = std::nan("");
  auto pair = paper_filter_pair(FilterType::kType1, p);
  REQUIRE_FALSE(pair.ok());
  CHECK(pair.message().find("alpha") != std::string::npos);
  auto g = make_transfer_function({1}, {1, 1});
  REQUIRE(g.ok());
  FilterCheckOptions o;
  o.grid_points = 3;
  auto v = check_filter(*g, o);
  REQUIRE_FALSE(v.ok());
  CHECK(v.message().find("grid_points") != std::string::npos);
  o = {};
  o.band = std::make_pair(10.0, 1.0);
  CHECK_FALSE(check_filter(*g, o).ok());
}

TEST_CASE("exact SISO SPR of the paper's joint triple {A_i, b0, C_E,i}", "[verify][spr-exact]") {
  // Ā_i = [[0, 1], [−ω_n², −2ζω_n]], b0 = [0, 1]ᵀ, C_E,i = [1/ω_n, d/(ζω_n²)] (eq. 20):
  // g = (c2 s + c1)/(s² + 2ζω_n s + ω_n²), Re g = (c1ω_n² + (2ζω_n c2 − c1)x)/|D|² with
  // 2ζω_n c2 − c1 = (2d − 1)/ω_n: SPR ⇔ d > 1/2 (the paper's d_i > 0.5). At d = 1/2 the
  // ω² Re g limit is 0: the boundary, not SPR.
  const double wn = 4.0 / 0.3, zeta = 1.0;
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -wn * wn, -2 * zeta * wn;
  const Eigen::VectorXd b = Eigen::Vector2d(0, 1);
  for (double d : {1.0, 0.5, 0.4}) {
    Eigen::RowVectorXd c(2);
    c << 1 / wn, d / (zeta * wn * wn);
    auto g = siso_transfer_function(A, b, c);
    REQUIRE(g.ok());
    REQUIRE(g->num.size() == 2);
    CHECK(g->num[0] == Approx(d / (zeta * wn * wn)).epsilon(1e-12));
    CHECK(g->den[2] == Approx(wn * wn).epsilon(1e-12));
    auto v = check_siso_spr(*g);
    REQUIRE(v.ok());
    INFO("d = " << d << ": " << v->reason);
    CHECK(v->spr == (d > 0.5));
    CHECK(v->relative_degree == 1);
  }
  // 1/(s+1)² has relative degree 2: never SPR. (s+2)/(s+1): biproper, Re >= 1: SPR.
  CHECK_FALSE(check_siso_spr(*make_transfer_function({1}, {1, 2, 1}))->spr);
  CHECK(check_siso_spr(*make_transfer_function({1, 2}, {1, 1}))->spr);
}

TEST_CASE("lightly damped is not undamped, and extreme scales are exact or refused", "[verify][passivity]") {
  // (s² + 1)/(s² + 1e-9 s + 1): the poles are off the axis, so G is a smooth function:
  // Re[N D̄] = (1 − x)² >= 0, 0 at ω = 1 (G(j) = 0): ν* = 0 exactly there; 1/G = 1 +
  // 1e-9 s/(s² + 1) has Re = 1: ρ* = 1.
  // The x-polynomial |D(jω)|² = (1 − x)² + 1e-18 x rounds to (1 − x)² in double, so the exact
  // method alone would report ν* = 1; the grid (which hits ω = 1, a pole magnitude) exposes it
  // and its value replaces the index, flagged as inconsistent.
  auto g0 = make_transfer_function({1, 0, 1}, {1, 1e-9, 1});
  REQUIRE(g0.ok());
  const auto vr = check_filter(*g0);
  REQUIRE(vr.ok());
  const auto& v = *vr;
  CHECK_FALSE(v.grid.consistent);
  CHECK(v.osp);
  CHECK(v.output_index.value == Approx(1.0).epsilon(1e-9));
  CHECK(v.input_index.value == 0.0);
  CHECK(v.input_index.frequency == Approx(1.0).epsilon(1e-6));
  // 1e300/(s + 1): 1/G = (s + 1)/1e300, ρ* = 1e-300 exactly (power-of-two normalisation keeps
  // the products finite); ν* = 0 at ∞.
  const auto big = check({1e300}, {1, 1});
  CHECK(big.osp);
  CHECK(big.output_index.value == Approx(1e-300).epsilon(1e-12));
  // 1/(s + 1e-300): squaring 1e-300 underflows, so the exact method refuses (no silent change).
  auto g = make_transfer_function({1}, {1, 1e-300});
  REQUIRE(g.ok());
  auto refused = check_filter(*g);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().code == ErrorCode::kInvalidInput);
  CHECK(refused.message().find("denominator") != std::string::npos);
}

TEST_CASE("random stable filters: exact infima are attained and below every grid value", "[verify][passivity]") {
  // A second method for every case: (1) the dense grid never goes below the exact infimum
  // (GridCheck::consistent), (2) at the reported finite worst frequency, Re[1/G(jω*)] evaluated
  // directly from G in complex arithmetic equals ρ* (1e-7 relative + 1e-9 of |1/G| for rounding).
  // Seeded (12345) so failures reproduce.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0.05, 5.0);
  std::uniform_int_distribution<int> order(1, 4);
  int finite_checked = 0;
  for (int trial = 0; trial < 150; ++trial) {
    // Stable denominator: product of (s + a) and (s² + b s + c) factors, a, b, c > 0.
    std::vector<double> den{1.0};
    auto mul = [](const std::vector<double>& a, const std::vector<double>& b) {
      std::vector<double> r(a.size() + b.size() - 1, 0.0);
      for (size_t i = 0; i < a.size(); ++i)
        for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
      return r;
    };
    const int n = order(rng);
    while (static_cast<int>(den.size()) - 1 < n) {
      if (n - (static_cast<int>(den.size()) - 1) >= 2 && u(rng) > 2.5)
        den = mul(den, {1.0, u(rng), u(rng)});
      else
        den = mul(den, {1.0, u(rng)});
    }
    std::uniform_int_distribution<int> mdeg(0, static_cast<int>(den.size()) - 1);
    std::vector<double> num;
    for (int i = 0, m = mdeg(rng); i <= m; ++i) num.push_back(u(rng) * (u(rng) > 1.0 ? 1.0 : -1.0));
    auto g = make_transfer_function(num, den);
    REQUIRE(g.ok());
    auto v = check_filter(*g);
    REQUIRE(v.ok());
    INFO("trial " << trial);
    CHECK(v->grid.consistent);
    const double w = v->output_index.frequency;
    if (std::isfinite(v->output_index.value) && std::isfinite(w)) {
      const std::complex<double> inv = 1.0 / g->frequency_response(w);
      CHECK(inv.real() == Approx(v->output_index.value).epsilon(1e-7).margin(1e-9 * std::abs(inv)));
      ++finite_checked;
    }
  }
  CHECK(finite_checked > 20);  // the sample must exercise finite critical points
}
