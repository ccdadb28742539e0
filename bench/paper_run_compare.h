// Shared by the plain-program benchmarks that judge a simulator setting against a tighter run:
// the error measure and the tolerance scaling they all use.
#pragma once

#include <algorithm>

#include "ermcsi/sim/simulator.h"

namespace ermcsi::bench {

/// Largest |θ_a − θ_b| over the common 1 ms grid, rad.
inline double max_theta_difference(const Trajectory& a, const Trajectory& b) {
  double e = 0.0;
  for (size_t k = 0; k < std::min(a.t.size(), b.t.size()); ++k)
    e = std::max(e, (a.theta[k] - b.theta[k]).cwiseAbs().maxCoeff());
  return e;
}

/// `o` with rtol set and every absolute tolerance multiplied by atol_scale.
inline SimulatorOptions with_tolerances(SimulatorOptions o, double rtol, double atol_scale) {
  o.rtol = rtol;
  o.atol_angle *= atol_scale;
  o.atol_velocity *= atol_scale;
  o.atol_error_state *= atol_scale;
  o.atol_gain *= atol_scale;
  return o;
}

}  // namespace ermcsi::bench
