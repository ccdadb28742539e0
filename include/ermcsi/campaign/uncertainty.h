// What the engineer does not know about the arm in front of them: uncertain quantities, each with
// a distribution, and the values one campaign sample takes (section IV-E's experiment, perturbed).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// A distribution over a real value, sampled by inverse transform from u in (0, 1).
struct Distribution {
  enum class Kind {
    kUniform,  ///< uniform on [lower, upper]
    kNormal,   ///< normal(mean, sd) truncated to mean ± 4 sd (so a scale factor stays > 0)
    kChoice,   ///< one of `values`, equally likely
  };
  Kind kind = Kind::kUniform;
  double lower = 0.0, upper = 1.0;  ///< kUniform: lower <= upper, finite
  double mean = 0.0, sd = 0.0;      ///< kNormal: finite, sd >= 0
  std::vector<double> values;       ///< kChoice: 1..1e6 finite values

  /// The smallest and largest value the distribution can produce.
  double min_value() const;
  double max_value() const;
  /// Checks the parameters; `field` prefixes messages ("campaign.uncertainty.payload").
  Status Validate(const std::string& field) const;
  /// The value at u in (0, 1): lower + u (upper − lower); mean + sd Φ⁻¹(Φ(−4) + u (1 − 2Φ(−4)));
  /// values[floor(u k)].
  double at(double u) const;
  /// "uniform(0.5, 1.5)", "normal(1, 0.05)", "choice(0.8, 0.9, 1)".
  std::string describe() const;
};

/// The uncertain quantities a campaign can vary. The per-link and per-joint ones carry an index
/// (Uncertainty::index, 1-based, base to tip).
enum class UncertainQuantity {
  kPayload,           ///< tip payload, kg, [0, 1e4] (paper arm: m_3; URDF: point mass at the tip)
  kMassScale,         ///< factor on every link's mass and inertia, (0, inf)
  kTorqueLimitScale,  ///< factor on every torque limit u_Li, (0, inf)
  kNoiseSeed,         ///< the observation-noise seed, sample i gets first_seed + i (noisy scenarios)
  kLinkMassScale,     ///< factor on link k's mass m_k, (0, inf) (InertialScales::mass)
  kLinkComScale,      ///< factor on link k's centre-of-mass position r_k, (0, inf)
  kLinkInertiaScale,  ///< factor on link k's inertia about its centre of mass J_k, (0, inf)
  kJointDamping,      ///< joint k's viscous damping b_k, N m s/rad, [0, 1e6] (the D q̇ of eq. (5))
  kVelocityNoiseSigma,  ///< σ of the velocity noise, rad/s, [0, 1e3] (noise on θ̇ only)
  kPositionNoiseSigma,  ///< σ of the position noise, rad, [0, 1e3] (noise on θ only)
  kInitialThetaOffset,  ///< added to joint k's initial angle θ_k(0), rad, [−π, π]
  /// The controller's sample rate, Hz (SimulatorOptions::sample_rate; 0 = continuous-time): a
  /// "choice" list only, each rate · duration an integer, so every sample is a valid run.
  kSampleRate,
};
/// "payload", "mass_scale", "torque_limit_scale", "noise_seed", "link_mass_scale",
/// "link_com_scale", "link_inertia_scale", "joint_damping", "velocity_noise_sigma",
/// "position_noise_sigma", "initial_theta_offset", "sample_rate".
std::string to_string(UncertainQuantity q);
/// The inverse of to_string; an unknown name is kInvalidInput naming `field` and listing the names.
Expected<UncertainQuantity> parse_uncertain_quantity(const std::string& text,
                                                     const std::string& field);
/// All quantities, in the order above.
const std::vector<UncertainQuantity>& all_uncertain_quantities();
/// The TOML key of the index of a per-link ("link") or per-joint ("joint") quantity; "" otherwise.
std::string uncertainty_index_key(UncertainQuantity q);

struct Uncertainty {
  UncertainQuantity quantity = UncertainQuantity::kPayload;
  /// Link or joint, 1-based, [1, kMaxDof], for the quantities uncertainty_index_key() names;
  /// 0 for the others.
  int index = 0;
  Distribution distribution;        ///< not used by kNoiseSeed
  std::uint64_t first_seed = 1;     ///< kNoiseSeed: seed of sample 0, [0, 2^62]

  /// "payload", "link_mass_scale[2]": the quantity and its index, as messages and values name it.
  std::string name() const;
  /// Range checks (a scale factor must stay > 0, a payload in [0, 1e4], ...); messages name
  /// `field`.
  Status Validate(const std::string& field) const;
  /// Whether the quantity takes a dimension of the sampling design (all but kNoiseSeed).
  bool sampled() const { return quantity != UncertainQuantity::kNoiseSeed; }
  std::string describe() const;
};

/// The values of one sample; unset = nominal. Per-link / per-joint maps are keyed by the 1-based
/// index.
struct SampleValues {
  std::optional<double> payload, mass_scale, torque_limit_scale;
  std::optional<std::uint64_t> noise_seed;
  std::map<int, double> link_mass_scale, link_com_scale, link_inertia_scale, joint_damping,
      initial_theta_offset;
  std::optional<double> velocity_noise_sigma, position_noise_sigma, sample_rate;

  /// Sets the value of `u`'s quantity (and index) to x (kNoiseSeed: x is the seed).
  void set(const Uncertainty& u, double x);
  /// The real-valued entries by name ("payload", "link_mass_scale[2]", ...; not noise_seed), in
  /// a fixed order: what results files and summaries write.
  std::vector<std::pair<std::string, double>> named() const;
  /// Sets the entry `name` of named(); kInvalidInput for an unknown name.
  Status set_named(const std::string& name, double x);
};

/// The values of sample `index` from its row of the unit design (one u per sampled quantity,
/// in the order of `uncertainties`).
SampleValues sample_values(const std::vector<Uncertainty>& uncertainties,
                           const std::vector<double>& unit_row, long index);

}  // namespace ermcsi
