// Profiles of a tuned point: J along each free parameter with the others fixed, walked out
// from the tuned value until J leaves a tolerance band or a requirement fails. They say which
// parameters the cost determines and over which range an undetermined one may be chosen.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/tune/thread_pool.h"
#include "ermcsi/tune/tuning_problem.h"

namespace ermcsi {

/// One point of a parameter profile: J with that parameter moved, the others at the tuned point.
struct ProfilePoint {
  double value = 0;   ///< the parameter's value
  double cost = 0;    ///< J; NaN when refused (stability) or a simulation failed
  bool feasible = false;  ///< evaluated, and every requirement met
  std::string note;   ///< why cost is missing or the point is infeasible, else empty
};

/// How well J determines one parameter (a one-at-a-time profile through the tuned point).
struct ParameterProfile {
  std::string name;
  double tuned = 0;
  bool tuned_at_bound = false;           ///< the tuned value is a bound of the parameter box
  std::vector<ProfilePoint> points;      ///< by increasing value, the tuned point included
  /// The interval around the tuned value, between profile points, where J <= (1 + tol) J_tuned
  /// with every requirement met (the ends are sampled points, so the true range is at least
  /// this wide and at most one step wider on each side).
  double range_lower = 0, range_upper = 0;
  bool range_at_lower_bound = false, range_at_upper_bound = false;
  /// The range spans three profile steps or more: J does not pin the parameter down (one
  /// step either side is the profile's own resolution).
  bool undetermined = false;
  double recommended = 0;      ///< the value the report recommends
  std::string recommendation;  ///< why that value
};

struct ProfileOptions {
  double step = 0.1;         ///< unit-box step, (0, 0.5]
  double tolerance = 0.005;  ///< relative J band, (0, 1]
  int max_steps = 10;        ///< per direction, [1, 100]
  /// No new profile point is started after this moment (unset = no limit); the profiles then
  /// end where they got to, and `*timed_out` is set.
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

/// Profiles every free parameter of `obj` through the tuned point `tuned_unit` (unit box)
/// whose J is `tuned_cost`; the directions run concurrently on `pool`. Recommends the centre
/// (in unit coordinates) of an undetermined parameter's range, else the tuned value.
std::vector<ParameterProfile> profile_parameters(const TuningObjective& obj,
                                                 const std::vector<double>& tuned_unit,
                                                 double tuned_cost, const ProfileOptions& options,
                                                 ThreadPool& pool, bool* timed_out);

}  // namespace ermcsi
