// The simulation report's tables on hand-made results (no simulation): the IAE against r that
// Fig. 7's verdicts compare, and the gains table's note on MRAC's gains.
#include <catch2/catch.hpp>

#include <string>

#include "report/simulation_tables.h"

using namespace ermcsi;

namespace {

// Three samples 1 s apart with r − θ = 0.5 rad on joint 1 and −0.25 rad on joint 2 throughout:
// the trapezoid IAEs over 2 s are exactly 1 and 0.5 rad s.
SimulationResult constant_offset_run(const std::string& controller) {
  SimulationResult r;
  r.controller = controller;
  r.metrics.iae = {0.0, 0.0};
  for (int k = 0; k < 3; ++k) {
    r.trajectory.t.push_back(k);
    r.trajectory.r.push_back(Eigen::Vector2d(1.0, 0.0));
    r.trajectory.theta.push_back(Eigen::Vector2d(0.5, 0.25));
  }
  return r;
}

}  // namespace

TEST_CASE("reference IAE table: IAE of r − θ per joint beside the model's t_s",
          "[report][simulation]") {
  const SimulationResult a = constant_offset_run("type1");
  const std::string md = reference_iae_table({{"fig7-type1", &a, {20.0, 7.3}, 0.35},
                                              {"no-model", &a, {20.0, 7.3}}});
  CHECK(md.find("| run | t_s of θ̄ (s) | IAE of r − θ joint 1 (rad s) | IAE of r − θ joint 2 "
                "(rad s) |") != std::string::npos);
  CHECK(md.find("| fig7-type1 | 0.35 | 1 | 0.5 |") != std::string::npos);
  CHECK(md.find("| no-model | – | 1 | 0.5 |") != std::string::npos);
}

TEST_CASE("gains table: MRAC's columns are said to hold eq. (3)'s K − δK and K_r + δK_r",
          "[report][simulation][mrac]") {
  SimulationResult er = constant_offset_run("type1"), mrac = constant_offset_run("mrac");
  er.metrics.has_gains = mrac.metrics.has_gains = true;
  const std::string only_er = gains_table({{"a", &er, {}}});
  CHECK(only_er.find("| a |") != std::string::npos);
  CHECK(only_er.find("MRAC") == std::string::npos);
  const std::string both = gains_table({{"a", &er, {}}, {"b", &mrac, {}}});
  CHECK(both.find("For MRAC the K_P columns hold eq. (3)'s K − δK (on x) and the K_F columns "
                  "K_r + δK_r") != std::string::npos);
}
