// Reference model of eq. (6): block structure, B_E, B̄, and every refusal.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include "ermcsi/design/reference_model.h"

using namespace ermcsi;

TEST_CASE("paper model: t_s = 0.3 gives ω_n = 4/t_s and the IV-B blocks", "[model]") {
  ReferenceModelOptions o;  // defaults: m = 2, n = 2, t_s = 0.3, ζ = 1
  auto m = build_reference_model(o);
  REQUIRE(m.ok());
  const double wn = 4.0 / 0.3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
  A(0, 1) = A(2, 3) = 1.0;
  A(1, 0) = A(3, 2) = -wn * wn;
  A(1, 1) = A(3, 3) = -2.0 * wn;
  CHECK((m->Abar - A).norm() == 0.0);  // built from the same two products: bitwise equal
  Eigen::MatrixXd BE = Eigen::MatrixXd::Zero(4, 2);
  BE(1, 0) = BE(3, 1) = 1.0;
  CHECK(m->B_E == BE);
  CHECK(m->Bbar(1, 0) == wn * wn);
  CHECK(m->Bbar(3, 1) == wn * wn);
  REQUIRE(m->wn.size() == 2);
  CHECK(m->wn[0] == wn);
  CHECK(m->zeta[1] == 1.0);
}

TEST_CASE("coefficient models of any order have unit DC gain and the right poles", "[model]") {
  for (int n : {1, 3, 4}) {
    ReferenceModelOptions o;
    o.dof = 3;
    o.order = n;
    // (s + 1)(s + 2)...(s + n): coefficients from the product, ascending powers.
    Eigen::VectorXd poly = Eigen::VectorXd::Zero(n + 1);
    poly(0) = 1.0;
    for (int r = 1; r <= n; ++r) {
      Eigen::VectorXd next = Eigen::VectorXd::Zero(n + 1);
      for (int k = 0; k < n; ++k) {
        next(k) += r * poly(k);
        next(k + 1) += poly(k);
      }
      poly = next;
    }
    std::vector<double> coeffs(poly.data(), poly.data() + n);  // ā_1..ā_n
    o.joints = {JointModelSpec{std::nullopt, std::nullopt, 1.0, coeffs}};
    auto m = build_reference_model(o);
    REQUIRE(m.ok());
    CHECK(m->Abar.rows() == 3 * n);
    Eigen::EigenSolver<Eigen::MatrixXd> es(m->Abar);
    for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
      const double re = es.eigenvalues()(k).real();
      CHECK(std::abs(re - std::round(re)) < 1e-8);  // poles at −1..−n
      CHECK(re <= -1.0 + 1e-8);
    }
    // DC gain from r to the joint positions: −C Ā⁻¹ B̄ = I.
    Eigen::MatrixXd Cpos = Eigen::MatrixXd::Zero(3, 3 * n);
    for (int i = 0; i < 3; ++i) Cpos(i, i * n) = 1.0;
    const Eigen::MatrixXd dc = -Cpos * m->Abar.inverse() * m->Bbar;
    CHECK((dc - Eigen::MatrixXd::Identity(3, 3)).norm() < 1e-12);
    CHECK(m->wn.empty() == (n != 2));
  }
}

TEST_CASE("per-joint specs and a full coupled abar", "[model]") {
  ReferenceModelOptions o;
  o.joints = {JointModelSpec{0.3, std::nullopt, 1.0, {}}, JointModelSpec{std::nullopt, 10.0, 0.7, {}}};
  auto m = build_reference_model(o);
  REQUIRE(m.ok());
  CHECK(m->Abar(3, 2) == -100.0);
  CHECK(m->Abar(3, 3) == Approx(-14.0).epsilon(1e-15));

  ReferenceModelOptions c;
  c.abar = m->Abar;
  (*c.abar)(1, 2) = 5.0;  // couple joint 2 into joint 1
  auto mc = build_reference_model(c);
  REQUIRE(mc.ok());
  CHECK(mc->wn.empty());
  Eigen::MatrixXd Cpos = Eigen::MatrixXd::Zero(2, 4);
  Cpos(0, 0) = Cpos(1, 2) = 1.0;
  const Eigen::MatrixXd dc = -Cpos * mc->Abar.inverse() * mc->Bbar;
  CHECK((dc - Eigen::MatrixXd::Identity(2, 2)).norm() < 1e-12);
}

TEST_CASE("reference model refusals name the field", "[model]") {
  auto refuse = [](const ReferenceModelOptions& o, const std::string& text) {
    auto m = build_reference_model(o);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().code == ErrorCode::kInvalidInput);
    CHECK_THAT(m.message(), Catch::Contains(text));
    CHECK(m.message().find('\n') == std::string::npos);
  };
  ReferenceModelOptions o;
  SECTION("zeta <= 0") {
    o.joints[0].zeta = 0.0;
    refuse(o, "zeta: value 0 is outside the allowed range (0, inf)");
  }
  SECTION("t_s <= 0") {
    o.joints[0].settling_time = -0.3;
    refuse(o, "settling_time: value -0.3 is outside");
  }
  SECTION("dof out of range") {
    o.dof = 0;
    refuse(o, "dof: value 0");
  }
  SECTION("settling time with order 3") {
    o.order = 3;
    refuse(o, "settling_time: only defines a second-order block");
  }
  SECTION("two ways at once") {
    o.joints[0].wn = 3.0;
    refuse(o, "give exactly one of settling_time, wn or coeffs");
  }
  SECTION("coeff count mismatch") {
    o.joints = {JointModelSpec{std::nullopt, std::nullopt, 1.0, {1.0, 2.0, 3.0}}};
    refuse(o, "coeffs: has 3 entries but order = 2");
  }
  SECTION("non-Hurwitz coefficients name the root") {
    o.joints = {JointModelSpec{std::nullopt, std::nullopt, 1.0, {1.0, -0.5}}};
    refuse(o, "has real part >= 0");
  }
  SECTION("per-joint list of the wrong length") {
    o.dof = 3;
    o.joints = {o.joints[0], o.joints[0]};
    refuse(o, "joints: 2 joint specs given, need 1 or dof = 3");
  }
  SECTION("per-joint field carries the joint number") {
    o.joints = {o.joints[0], o.joints[0]};
    o.joints[1].zeta = -1.0;
    refuse(o, "joint 2 zeta: value -1");
  }
  SECTION("abar of the wrong size") {
    o.abar = -Eigen::MatrixXd::Identity(3, 3);
    refuse(o, "abar: size 3x3 does not match dof*order = 2*2 = 4");
  }
  SECTION("abar not Hurwitz") {
    Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(4, 4);
    A(2, 2) = 0.25;
    o.abar = A;
    refuse(o, "abar: eigenvalue 0.25 has real part >= 0");
  }
  SECTION("marginally stable: a pole at 0 is refused") {
    o.joints = {JointModelSpec{std::nullopt, std::nullopt, 1.0, {0.0, 1.0}}};
    refuse(o, "has real part >= 0");
  }
}
