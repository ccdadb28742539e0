// Sampling designs: the defining property of each (stratification, low discrepancy), seeding and
// independence from the order of evaluation.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "ermcsi/campaign/sampling.h"
#include "ermcsi/campaign/uncertainty.h"

using namespace ermcsi;

namespace {

std::vector<std::vector<double>> design(SamplingMethod m, long n, int d, std::uint64_t seed) {
  auto r = unit_design(m, n, d, seed);
  REQUIRE(r);
  return *r;
}

// L2-star discrepancy (Warnock's formula), the classic measure of how evenly points fill the cube.
double l2_star_discrepancy(const std::vector<std::vector<double>>& x) {
  const double n = static_cast<double>(x.size());
  const size_t d = x[0].size();
  double a = 0, b = 0;
  for (const auto& p : x) {
    double prod = 1;
    for (double v : p) prod *= (1 - v * v) / 2;
    a += prod;
  }
  for (const auto& p : x)
    for (const auto& q : x) {
      double prod = 1;
      for (size_t k = 0; k < d; ++k) prod *= 1 - std::max(p[k], q[k]);
      b += prod;
    }
  return std::sqrt(std::pow(3.0, -static_cast<double>(d)) - 2 * a / n + b / (n * n));
}

}  // namespace

TEST_CASE("every design lies strictly inside the unit cube and is reproducible") {
  for (auto m : {SamplingMethod::kMonteCarlo, SamplingMethod::kLatinHypercube, SamplingMethod::kSobol}) {
    const auto x = design(m, 257, 3, 11);
    for (const auto& row : x)
      for (double v : row) {
        CHECK(v > 0.0);
        CHECK(v < 1.0);
      }
    CHECK(design(m, 257, 3, 11) == x);
    CHECK(design(m, 257, 3, 12) != x);
  }
}

TEST_CASE("Latin hypercube: every dimension hits each of the N strata exactly once") {
  const long n = 50;
  const auto x = design(SamplingMethod::kLatinHypercube, n, 4, 5);
  for (int j = 0; j < 4; ++j) {
    std::set<long> strata;
    for (const auto& row : x) strata.insert(static_cast<long>(std::floor(row[j] * n)));
    CHECK(strata.size() == static_cast<size_t>(n));
  }
}

TEST_CASE("Monte Carlo: sample i does not depend on N") {
  const auto small = design(SamplingMethod::kMonteCarlo, 10, 2, 1);
  const auto large = design(SamplingMethod::kMonteCarlo, 100, 2, 1);
  for (int i = 0; i < 10; ++i) CHECK(small[i] == large[i]);
}

TEST_CASE("Sobol: a digital shift keeps the (0, m, 1)-net property and beats Monte Carlo") {
  // Points 0..2^m − 1 of a Sobol sequence put one point in each interval [k/2^m, (k+1)/2^m) of
  // every dimension, and an XOR shift only permutes the intervals. Boost skips the origin, so our
  // first 2^m − 1 points must lie in 2^m − 1 distinct intervals (Monte Carlo would collide).
  const long n = 64;
  const auto x = design(SamplingMethod::kSobol, n, 2, 9);
  for (int j = 0; j < 2; ++j) {
    std::set<long> strata;
    for (long i = 0; i + 1 < n; ++i) strata.insert(static_cast<long>(std::floor(x[i][j] * n)));
    CHECK(strata.size() == static_cast<size_t>(n - 1));
  }
  // Discrepancy: Sobol well below the expected Monte Carlo value for N = 256, d = 3.
  const double sobol = l2_star_discrepancy(design(SamplingMethod::kSobol, 256, 3, 1));
  double mc = 0;
  for (int s = 1; s <= 5; ++s) mc += l2_star_discrepancy(design(SamplingMethod::kMonteCarlo, 256, 3, s)) / 5;
  CHECK(sobol < 0.5 * mc);
}

TEST_CASE("N = 0 and N above the limit are refused naming the limit") {
  CHECK_FALSE(unit_design(SamplingMethod::kSobol, 0, 2, 1));
  auto big = unit_design(SamplingMethod::kSobol, 1'000'001, 2, 1);
  REQUIRE_FALSE(big);
  CHECK(big.message().find("kMaxCampaignSamples") != std::string::npos);
}

TEST_CASE("distributions map u to values by inverse transform") {
  Distribution u;
  u.lower = 2;
  u.upper = 4;
  CHECK(u.at(0.25) == 2.5);
  Distribution n;
  n.kind = Distribution::Kind::kNormal;
  n.mean = 1;
  n.sd = 0.1;
  CHECK(n.at(0.5) == Approx(1.0).margin(1e-15));
  // Φ⁻¹ of the truncated normal: u = 0.975 of the ±4σ window, Φ(−4) = 3.167e-5.
  const double lo = 3.167124183311992e-05;
  CHECK(n.at((0.975 - lo) / (1 - 2 * lo)) == Approx(1 + 0.1 * 1.959963984540054).epsilon(1e-12));
  CHECK(n.at(1e-300) >= 1 - 0.4 - 1e-12);
  Distribution c;
  c.kind = Distribution::Kind::kChoice;
  c.values = {0.8, 0.9, 1.0};
  CHECK(c.at(0.01) == 0.8);
  CHECK(c.at(0.5) == 0.9);
  CHECK(c.at(0.999) == 1.0);
}

TEST_CASE("invalid distributions are refused naming the field") {
  Uncertainty u;
  u.quantity = UncertainQuantity::kMassScale;
  u.distribution.lower = 1.2;
  u.distribution.upper = 0.8;
  auto st = u.Validate("campaign.uncertainty.mass_scale");
  REQUIRE_FALSE(st.ok());
  CHECK(st.message().find("lower") != std::string::npos);
  u.distribution = Distribution{};
  u.distribution.kind = Distribution::Kind::kNormal;
  u.distribution.mean = 1;
  u.distribution.sd = -0.1;
  CHECK(u.Validate("x").message().find("x.sd") != std::string::npos);
  u.distribution.sd = 0.3;  // mean − 4 sd < 0: a scale factor could reach ≤ 0
  CHECK(u.Validate("x").message().find("> 0") != std::string::npos);
  u.quantity = UncertainQuantity::kPayload;
  u.distribution = Distribution{};
  u.distribution.lower = -1;
  CHECK_FALSE(u.Validate("p").ok());
}
