// Free parameters of a tuning problem and their map onto the unit box [0, 1]^n in which every
// optimiser works. α, β, γ, ε span decades (section IV-E(5): "four or five decades"), so they are
// searched on a log scale; d and τ ("within the range 0.5-2.0") on a linear one.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

enum class ParameterScale {
  kLinear,  ///< u = (x − lower)/(upper − lower)
  kLog,     ///< u = (ln x − ln lower)/(ln upper − ln lower); needs lower > 0
};

/// Parses "linear" / "log". Error names `field` and the allowed values.
Expected<ParameterScale> parse_parameter_scale(const std::string& text, const std::string& field);
std::string to_string(ParameterScale scale);

/// One free parameter, in physical units.
struct ParameterSpec {
  std::string name;       ///< e.g. "alpha"; unique within a space, [A-Za-z0-9_]+
  double lower = 0.0;     ///< lower bound, finite, < upper (> 0 on a log scale)
  double upper = 1.0;     ///< upper bound, finite
  double start = 0.5;     ///< start value (usually the paper's), in [lower, upper]
  ParameterScale scale = ParameterScale::kLinear;

  /// Field names in messages are "<name>.lower" etc.
  Status Validate() const;
};

/// An ordered set of parameters with the unit-box map. Built only through make().
class ParameterSpace {
 public:
  /// Validates every spec, refuses duplicate names and an empty list.
  static Expected<ParameterSpace> make(std::vector<ParameterSpec> specs);

  int size() const { return static_cast<int>(specs_.size()); }
  const std::vector<ParameterSpec>& specs() const { return specs_; }
  /// Index of `name`, or −1.
  int index_of(const std::string& name) const;

  /// Physical → unit box (values outside the bounds map outside [0, 1]).
  std::vector<double> to_unit(const std::vector<double>& x) const;
  /// Unit box → physical. u is clamped to [0, 1] first, so the result is always within the
  /// bounds (finite-difference probes of the refinement may step slightly outside the box).
  /// The start's unit coordinates map back to the start exactly (no log/exp round-off), so the
  /// start point simulates exactly the paper's parameters.
  std::vector<double> from_unit(const std::vector<double>& u) const;
  std::vector<double> start() const;
  std::vector<double> start_unit() const { return start_unit_; }

  /// "alpha=1e+07 beta=1e+09 d=1" (shortest round-trip numbers).
  std::string describe(const std::vector<double>& x) const;

 private:
  std::vector<ParameterSpec> specs_;
  std::vector<double> start_unit_;
};

}  // namespace ermcsi
