// Observation noise (section IV-E(3)): band-limited white noise on the measured joint velocities
// (optionally positions), realised as a zero-order-held Gaussian sequence, clipped, seeded, one
// independent stream per joint. Bit-identical on every machine: std::mt19937_64 (fully specified by
// the standard) with our own Box–Muller transform (std::normal_distribution is implementation-defined).
#pragma once

#include <cstdint>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

struct NoiseOptions {
  bool velocity = false;         ///< add noise to the measured θ̇ (the paper's case)
  bool position = false;         ///< add noise to the measured θ
  double hold = 0.01;            ///< zero-order-hold time, s, (0, inf)
  double velocity_sigma = 2.0 / 3.0;  ///< standard deviation before clipping, rad/s, [0, inf)
  double velocity_clip = 2.0;    ///< |noise| <= clip, rad/s, (0, inf) (paper: "maximum ~2 rad/s")
  double position_sigma = 1e-3;  ///< rad, [0, inf)
  double position_clip = 3e-3;   ///< rad, (0, inf)
  std::uint64_t seed = 1;        ///< printed in every report

  bool enabled() const { return velocity || position; }
  Status Validate() const;
};

/// The noise realisation for a run: precomputed samples, const once built.
class NoiseSequence {
 public:
  NoiseSequence() = default;
  /// Samples covering [0, duration] for `dof` joints (validates `options`).
  static Expected<NoiseSequence> create(const NoiseOptions& options, int dof, double duration);

  bool enabled() const { return enabled_; }
  int dof() const { return dof_; }
  /// Index of the hold interval containing t (t in [k·hold, (k+1)·hold) → k).
  long interval(double t) const;
  /// Noise of interval k on joint i: position and velocity, rad and rad/s.
  double position(int joint, long k) const;
  double velocity(int joint, long k) const;
  /// Interval starts k·hold in (t0, t1): integrator restart points.
  std::vector<double> breakpoints(double t0, double t1) const;
  double hold() const { return hold_; }

 private:
  bool enabled_ = false;
  int dof_ = 0;
  double hold_ = 0.01;
  long count_ = 0;
  std::vector<double> pos_, vel_;  // joint-major: [joint * count_ + k]
};

/// The k-th standard normal sample of the stream (seed, stream): Box–Muller over mt19937_64
/// seeded with splitmix64(seed, stream). Exposed for tests.
std::vector<double> gaussian_stream(std::uint64_t seed, std::uint64_t stream, long count);

}  // namespace ermcsi
