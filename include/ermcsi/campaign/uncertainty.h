// What the engineer does not know about the arm in front of them: uncertain quantities, each with
// a distribution, and the values one campaign sample takes (section IV-E's experiment, perturbed).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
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

/// The uncertain quantities a campaign can vary.
enum class UncertainQuantity {
  kPayload,           ///< tip payload, kg, [0, 1e4] (paper arm: m_3; URDF: point mass at the tip)
  kMassScale,         ///< factor on every link's mass and inertia (paper arm only), (0, inf)
  kTorqueLimitScale,  ///< factor on every torque limit u_Li, (0, inf)
  kNoiseSeed,         ///< the observation-noise seed, sample i gets first_seed + i (noisy scenarios)
};
/// "payload", "mass_scale", "torque_limit_scale", "noise_seed".
std::string to_string(UncertainQuantity q);
/// The inverse of to_string; an unknown name is kInvalidInput naming `field` and listing the names.
Expected<UncertainQuantity> parse_uncertain_quantity(const std::string& text,
                                                     const std::string& field);

struct Uncertainty {
  UncertainQuantity quantity = UncertainQuantity::kPayload;
  Distribution distribution;        ///< not used by kNoiseSeed
  std::uint64_t first_seed = 1;     ///< kNoiseSeed: seed of sample 0, [0, 2^62]

  /// Range checks (a scale factor must stay > 0, a payload in [0, 1e4]); messages name `field`.
  Status Validate(const std::string& field) const;
  /// Whether the quantity takes a dimension of the sampling design (all but kNoiseSeed).
  bool sampled() const { return quantity != UncertainQuantity::kNoiseSeed; }
  std::string describe() const;
};

/// The values of one sample; unset = nominal.
struct SampleValues {
  std::optional<double> payload, mass_scale, torque_limit_scale;
  std::optional<std::uint64_t> noise_seed;
};

/// The values of sample `index` from its row of the unit design (one u per sampled quantity,
/// in the order of `uncertainties`).
SampleValues sample_values(const std::vector<Uncertainty>& uncertainties,
                           const std::vector<double>& unit_row, long index);

}  // namespace ermcsi
