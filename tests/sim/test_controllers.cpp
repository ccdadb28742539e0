#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "ermcsi/sim/controllers.h"
#include "ermcsi/sim/mrac.h"

using namespace ermcsi;

namespace {

Eigen::MatrixXd paper_ce() {
  // eq. (20) with ω_n = 4/0.3, ζ = 1, d = 1.
  const double wn = 4.0 / 0.3;
  Eigen::MatrixXd ce = Eigen::MatrixXd::Zero(2, 4);
  ce(0, 0) = ce(1, 2) = 1.0 / wn;
  ce(0, 1) = ce(1, 3) = 1.0 / (wn * wn);
  return ce;
}

// Central differences of evaluate() in every input, compared with jacobian(). The controller is
// polynomial of degree 3 in its inputs, so central differences at h = 1e-6 are exact up to
// O(h²·|third derivative|) plus rounding: we allow 1e-6 relative to the largest entry.
void check_jacobian(const Controller& c, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  const int m = c.dof(), mn = 2 * m, nc = c.num_states();
  std::vector<double> xm(mn), xb(mn), r(m), st(nc);
  for (auto& v : xm) v = U(gen);
  for (auto& v : xb) v = U(gen);
  for (auto& v : r) v = U(gen);
  for (auto& v : st) v = 10.0 * U(gen);
  ControllerSignals s{xm.data(), xb.data(), r.data()};
  ControllerJacobian J;
  c.jacobian(s, st.data(), &J);
  const auto eval = [&](std::vector<double>& u, std::vector<double>& cd) {
    u.assign(m, 0.0);
    cd.assign(nc, 0.0);
    c.evaluate(s, st.data(), u.data(), cd.data());
  };
  const auto fd = [&](std::vector<double>& var, int k, Eigen::MatrixXd* du, Eigen::MatrixXd* dc) {
    const double x0 = var[k], h = 1e-6 * std::max(1.0, std::abs(x0));
    std::vector<double> up, cp, um, cm;
    var[k] = x0 + h;
    eval(up, cp);
    var[k] = x0 - h;
    eval(um, cm);
    var[k] = x0;
    for (int i = 0; i < m; ++i) (*du)(i, k) = (up[i] - um[i]) / (2 * h);
    for (int i = 0; i < nc; ++i) (*dc)(i, k) = (cp[i] - cm[i]) / (2 * h);
  };
  Eigen::MatrixXd du_x(m, mn), dc_x(nc, mn), du_b(m, mn), dc_b(nc, mn), du_c(m, nc), dc_c(nc, nc);
  for (int k = 0; k < mn; ++k) fd(xm, k, &du_x, &dc_x);
  for (int k = 0; k < mn; ++k) fd(xb, k, &du_b, &dc_b);
  for (int k = 0; k < nc; ++k) fd(st, k, &du_c, &dc_c);
  const auto close = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
    return (a - b).cwiseAbs().maxCoeff() <= 1e-6 * scale;
  };
  CHECK(close(J.du_dxmeas, du_x));
  CHECK(close(J.dc_dxmeas, dc_x));
  CHECK(close(J.du_dxbar, du_b));
  CHECK(close(J.dc_dxbar, dc_b));
  CHECK(close(J.du_dc, du_c));
  CHECK(close(J.dc_dc, dc_c));
}

}  // namespace

TEST_CASE("analytic controller Jacobians match central differences", "[sim][controllers]") {
  for (ControllerKind kind : {ControllerKind::kType1, ControllerKind::kType2,
                              ControllerKind::kErMcsi, ControllerKind::kMcs, ControllerKind::kPid}) {
    ControllerSpec spec = ControllerSpec::paper(kind);
    // Moderate gains keep the finite differences well conditioned; the structure is the same.
    spec.filters.alpha = 3.0;
    spec.filters.beta = 5.0;
    spec.filters.gamma = 0.3;
    auto c = make_controller(spec, paper_ce(), {30.0, 11.0});
    REQUIRE(c.ok());
    INFO(to_string(kind));
    check_jacobian(**c, 7);
  }
}

TEST_CASE("analytic MRAC Jacobian matches central differences", "[sim][controllers][mrac]") {
  // Fixed gains K, K_r of eq. (3) (any values: they enter linearly) on top of the δ laws.
  ControllerSpec spec = ControllerSpec::paper(ControllerKind::kMrac);
  spec.mrac.alpha = 3.0;
  spec.mrac.beta = 5.0;
  MracNominalGains g;
  g.K = (Eigen::MatrixXd(2, 4) << 12.0, 1.5, -0.7, 0.2, 0.4, -0.3, 4.0, 0.9).finished();
  g.K_r = (Eigen::MatrixXd(2, 2) << 11.0, -0.6, 0.3, 3.5).finished();
  auto c = make_mrac_controller(spec, paper_ce(), g);
  REQUIRE(c.ok());
  CHECK((*c)->num_states() == 2 * 4 + 2 * 2);  // one PI state per entry of δK, δK_r
  check_jacobian(**c, 11);
}

TEST_CASE("generalized Er-MCSI law: u = K_P x_PE + K_F x_FE with K = G{y_E x^T}", "[sim][controllers]") {
  // With zero filter states the dynamic parts vanish and K_P = D_P y_E x_PEᵀ, K_F = D_F y_E x_FEᵀ:
  // type 1 has D = β on both, so u = β y_E (|x_PE|² + |x_FE|²) (eqs. (9), (18), (21)).
  ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType1);
  const Eigen::MatrixXd ce = paper_ce();
  auto c = make_controller(spec, ce, {30.0, 11.0});
  REQUIRE(c.ok());
  const int nc = (*c)->num_states();
  CHECK(nc == 4 + 8 + 8);
  std::vector<double> xm = {0.01, -0.2, 0.03, 0.1}, xb = {0.02, 0.1, 0.0, 0.05}, r = {1, 0};
  std::vector<double> st(nc, 0.0);
  st[0] = 1e-3;  // x_FE(1)
  ControllerSignals s{xm.data(), xb.data(), r.data()};
  double u[2], cd[64];
  (*c)->evaluate(s, st.data(), u, cd);
  Eigen::Vector4d xpe, xfe(1e-3, 0, 0, 0);
  for (int k = 0; k < 4; ++k) xpe(k) = xb[k] - xm[k];
  const Eigen::Vector2d y = ce * xpe;
  for (int i = 0; i < 2; ++i)
    CHECK(u[i] == Approx(1e9 * y(i) * (xpe.squaredNorm() + xfe.squaredNorm())).epsilon(1e-12));
  // x_FE' = -eps0 x_FE + x_PE (eq. (8)).
  CHECK(cd[0] == Approx(-0.1 * 1e-3 + xpe(0)).epsilon(1e-12));
  const auto g = (*c)->gains(s, st.data());
  REQUIRE(g.size() == 2);
  CHECK(g[1].full.rows() == 2);
  CHECK(g[1].full.cols() == 4);
  CHECK(g[1].full(0, 0) == Approx(1e9 * y(0) * 1e-3).epsilon(1e-12));
}

TEST_CASE("controller specs are validated", "[sim][controllers]") {
  ControllerSpec s = ControllerSpec::paper(ControllerKind::kType2);
  s.filters.alpha = std::nan("");
  CHECK(s.Validate(2).message().find("alpha") != std::string::npos);
  s = ControllerSpec::paper(ControllerKind::kType2);
  s.d = 0.5;
  CHECK(s.Validate(2).message().find("d:") != std::string::npos);
  s = ControllerSpec::paper(ControllerKind::kPid);
  s.kp = {1.0};
  CHECK(s.Validate(2).message().find("kp") != std::string::npos);
  CHECK(parse_controller_kind("typo", "--controller").message().find("--controller") == 0);
}

TEST_CASE("jacobian() and gains_into() reuse the caller's storage to the same bits",
          "[sim][controllers]") {
  // The simulator keeps one ControllerJacobian and one gain vector per run: what an earlier call
  // (another point, other sizes, NaN) left there must not leak into the next result.
  std::vector<std::shared_ptr<const Controller>> all;
  for (ControllerKind kind : {ControllerKind::kType1, ControllerKind::kType2,
                              ControllerKind::kErMcsi, ControllerKind::kMcs, ControllerKind::kPid}) {
    auto c = make_controller(ControllerSpec::paper(kind), paper_ce(), {30.0, 11.0});
    REQUIRE(c.ok());
    all.push_back(*c);
  }
  MracNominalGains ng;
  ng.K = Eigen::MatrixXd::Constant(2, 4, 0.5);
  ng.K_r = Eigen::MatrixXd::Identity(2, 2);
  auto mrac = make_mrac_controller(ControllerSpec::paper(ControllerKind::kMrac), paper_ce(), ng);
  REQUIRE(mrac.ok());
  all.push_back(*mrac);
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto same = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() && a == b;  // exact: same bits wanted
  };
  for (const auto& c : all) {
    INFO(c->name());
    const int nc = c->num_states();
    std::vector<double> xm(4), xb(4), r(2), st(static_cast<size_t>(nc));
    ControllerSignals s{xm.data(), xb.data(), r.data()};
    ControllerJacobian reused;
    for (Eigen::MatrixXd* M : {&reused.du_dxmeas, &reused.du_dxbar, &reused.du_dc,
                               &reused.dc_dxmeas, &reused.dc_dxbar, &reused.dc_dc})
      *M = Eigen::MatrixXd::Constant(3, 5, nan);
    std::vector<GainMatrix> g_reused(3, GainMatrix{"x", Eigen::MatrixXd::Constant(7, 1, nan),
                                                   Eigen::MatrixXd::Constant(1, 7, nan)});
    for (int point = 0; point < 3; ++point) {
      for (auto* v : {&xm, &xb, &r, &st})
        for (double& x : *v) x = U(gen);
      ControllerJacobian fresh;
      c->jacobian(s, st.data(), &fresh);
      c->jacobian(s, st.data(), &reused);
      CHECK(same(reused.du_dxmeas, fresh.du_dxmeas));
      CHECK(same(reused.du_dxbar, fresh.du_dxbar));
      CHECK(same(reused.du_dc, fresh.du_dc));
      CHECK(same(reused.dc_dxmeas, fresh.dc_dxmeas));
      CHECK(same(reused.dc_dxbar, fresh.dc_dxbar));
      CHECK(same(reused.dc_dc, fresh.dc_dc));
      const std::vector<GainMatrix> g = c->gains(s, st.data());
      c->gains_into(s, st.data(), &g_reused);
      REQUIRE(g_reused.size() == g.size());
      for (size_t k = 0; k < g.size(); ++k) {
        CHECK(g_reused[k].name == g[k].name);
        CHECK(same(g_reused[k].full, g[k].full));
        CHECK(same(g_reused[k].dynamic, g[k].dynamic));
      }
    }
  }
}
