#include <catch2/catch.hpp>

#include <string>

#include "ermcsi/config/scenario_config.h"

using namespace ermcsi;

TEST_CASE("[simulator] saturation_events is read, and a non-boolean value is refused naming it",
          "[config][simulator]") {
  SimulationConfig c;
  CHECK_FALSE(c.simulator.saturation_events);  // the measured default (simulator.h)
  REQUIRE(apply_simulation_toml("[simulator]\nsaturation_events = true\n", "sim.toml", &c).ok());
  CHECK(c.simulator.saturation_events);
  SimulationConfig d;
  const Status bad = apply_simulation_toml("[simulator]\nsaturation_events = 1\n", "sim.toml", &d);
  CHECK_FALSE(bad.ok());
  CHECK(bad.message().find("saturation_events") != std::string::npos);
  CHECK_FALSE(d.simulator.saturation_events);
}

TEST_CASE("[simulator] newton_convergence_coefficient is read, and values outside 0 < c <= 1 "
          "are refused", "[config][simulator]") {
  SimulationConfig c;
  CHECK(c.simulator.newton_convergence_coefficient == 0.01);  // the measured default
  REQUIRE(apply_simulation_toml("[simulator]\nnewton_convergence_coefficient = 0.1\n", "sim.toml",
                                &c)
              .ok());
  CHECK(c.simulator.newton_convergence_coefficient == 0.1);
  CHECK(c.simulator.Validate().ok());
  for (const char* bad : {"0.0", "1.5", "-0.1", "nan"}) {
    SimulationConfig d;
    const std::string text = std::string("[simulator]\nnewton_convergence_coefficient = ") + bad;
    const Status read = apply_simulation_toml(text, "sim.toml", &d);
    const Status status = read.ok() ? d.simulator.Validate() : read;
    CAPTURE(bad, status.message());
    CHECK_FALSE(status.ok());
    CHECK(status.message().find("newton_convergence_coefficient") != std::string::npos);
  }
}
