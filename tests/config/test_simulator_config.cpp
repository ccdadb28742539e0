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
