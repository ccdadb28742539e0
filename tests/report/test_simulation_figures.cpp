// The simulation figures on hand-made trajectories (no simulation): Fig. 9's ε = 0 / 0.1 figure
// keeps each chattering whole gain in its own panel on one log axis and overlays the integrator
// parts in two line styles; MRAC's gain figures name eq. (3)'s gains.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "report/simulation_figures.h"
#include "support/text_count.h"

using namespace ermcsi;

namespace {

using ermcsi_test::count;

// 5 s at 10 ms: a 1 x 4 K_F whose whole gain chatters by `scale` x (1 + sin) and whose
// integrator part grows like `scale` x t.
SimulationResult gains_run(const std::string& controller, double scale, int kf_cols = 4) {
  SimulationResult r;
  r.controller = controller;
  Trajectory& tr = r.trajectory;
  tr.kf_rows = tr.kp_rows = 1;
  tr.kf_cols = kf_cols;
  tr.kp_cols = 4;
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.01 * k;
    tr.t.push_back(t);
    tr.kf.push_back(Eigen::VectorXd::Constant(kf_cols, scale * (1.5 + std::sin(40 * t))));
    tr.kf_dynamic.push_back(Eigen::VectorXd::Constant(kf_cols, scale * (0.1 + t)));
    tr.kp.push_back(Eigen::VectorXd::Constant(4, scale));
  }
  return r;
}

}  // namespace

TEST_CASE("Fig. 9 figure: whole gains in two panels on one axis, integrator parts overlaid",
          "[report][simulation][figure]") {
  const std::string svg =
      windup_overlay_figure(gains_run("type1", 1e6), gains_run("type1", 1e5), "Fig. 9 type 1");
  CHECK(svg.find(">‖K_F‖_F (whole gain), ε = ε₀ = 0<") != std::string::npos);
  CHECK(svg.find(">‖K_F‖_F (whole gain), ε = ε₀ = 0.1<") != std::string::npos);
  CHECK(svg.find(">integrator part of K_F, both runs<") != std::string::npos);
  // The integrator panel's axis names the integrator part, not ‖K_F‖_F.
  CHECK(svg.find(">‖integrator part of K_F‖_F<") != std::string::npos);
  CHECK(count(svg, ">‖K_F‖_F<") == 2);
  // ε = 0 is dashed in the overlay (legend swatch and line), so the other run never hides it.
  CHECK(svg.find(">ε = ε₀ = 0 (dashed)<") != std::string::npos);
  CHECK(svg.find("stroke=\"#d62728\" stroke-width=\"1.40\" stroke-dasharray=\"6,4\"") !=
        std::string::npos);
  // Both whole-gain panels share one y range: the same decade labels appear in each (10⁵ for
  // the 1e5 run's low values also on the 1e6 run's panel).
  CHECK(count(svg, ">10⁵<") >= 2);
}

TEST_CASE("gain figures: MRAC's name eq. (3)'s δK − K on θ, θ̇ and K_r + δK_r on r",
          "[report][simulation][figure][mrac]") {
  const SimulationResult mrac = gains_run("mrac", 100.0, 2);
  const std::string k = gains_figure(mrac, 0, "m"), kr = gains_figure(mrac, 1, "m"),
                    ki = gains_figure(mrac, 2, "m");
  CHECK(k.find(">m: adaptive gains δK − K (entries)<") != std::string::npos);
  CHECK(k.find(">δK − K (N m s/rad)<") != std::string::npos);
  CHECK(k.find(">u1 ← θ̇2<") != std::string::npos);
  CHECK(kr.find(">m: adaptive gains K_r + δK_r (entries)<") != std::string::npos);
  CHECK(kr.find(">u1 ← r2<") != std::string::npos);  // one panel, one entry per r_j
  CHECK(kr.find("∫") == std::string::npos);
  CHECK(ki.find(">integrator part of δK_r (N m/rad)<") != std::string::npos);
  // Er-MCSI keeps K_P on e, ė and K_F on ∫e, ∫ė.
  const SimulationResult er = gains_run("type1", 100.0);
  CHECK(gains_figure(er, 1, "e").find(">u1 ← ∫ė2<") != std::string::npos);
  CHECK(gains_figure(er, 2, "e").find(">integrator part of K_F (N m/(rad s))<") != std::string::npos);
}
