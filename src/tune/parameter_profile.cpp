#include "ermcsi/tune/parameter_profile.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/interrupt.h"

namespace ermcsi {

namespace {

bool past(const ProfileOptions& o) {
  return o.deadline && std::chrono::steady_clock::now() >= *o.deadline;
}

/// J and feasibility of the unit-box point `u`.
ProfilePoint evaluate_point(const TuningObjective& obj, const std::vector<double>& u, int i,
                            ThreadPool& pool) {
  const std::vector<double> x = obj.space().from_unit(u);
  ProfilePoint p;
  p.value = x[static_cast<std::size_t>(i)];
  p.cost = std::nan("");
  const ControllerSpec spec = obj.spec_for(x);
  const StabilityVerdict v = check_stability(spec, obj.problem().waive_osp);
  if (!v.ok) {
    p.note = "refused: " + v.reason;
    return p;
  }
  double cost = 0;
  const std::vector<VariantOutcome> out = obj.evaluate_spec(spec, pool, &cost);
  for (const auto& o : out) {
    if (!o.ok) {
      p.note = "simulation failed on " + o.scenario + " [" + o.variant + "]";
      return p;
    }
  }
  p.cost = cost;
  p.feasible = true;
  for (const auto& o : out)
    for (const auto& c : o.checks)
      if (!c.met() && p.feasible) {
        p.feasible = false;
        p.note = fmt::format("violates {} on {} [{}]", c.requirement, o.scenario, o.variant);
      }
  return p;
}

/// One direction of one parameter's profile.
struct Walk {
  std::vector<ProfilePoint> points;  ///< in walking order
  int in_band = 0;                   ///< how many consecutive points from the tuned one are in band
  bool reached_bound = false;        ///< the last in-band point is the box bound
  double last_in_band_unit = 0;
  bool timed_out = false;
};

Walk walk(const TuningObjective& obj, const std::vector<double>& u0, int i, double dir,
          double tuned_cost, const ProfileOptions& o, ThreadPool& pool) {
  Walk w;
  const std::size_t I = static_cast<std::size_t>(i);
  w.last_in_band_unit = u0[I];
  double previous = u0[I];
  for (int k = 1; k <= o.max_steps; ++k) {
    if (previous == (dir < 0 ? 0.0 : 1.0)) {
      w.reached_bound = true;
      break;
    }
    if (interrupt_requested()) break;
    if (past(o)) {
      w.timed_out = true;
      break;
    }
    std::vector<double> u = u0;
    u[I] = std::clamp(u0[I] + dir * k * o.step, 0.0, 1.0);
    previous = u[I];
    ProfilePoint p = evaluate_point(obj, u, i, pool);
    const bool in_band = p.feasible && p.cost <= (1.0 + o.tolerance) * tuned_cost;
    if (in_band && p.note.empty() && !(p.cost <= tuned_cost))
      p.note = fmt::format("within {} % of the tuned J", format_number(100 * o.tolerance));
    w.points.push_back(p);
    if (!in_band) break;
    ++w.in_band;
    w.last_in_band_unit = u[I];
    if (u[I] == (dir < 0 ? 0.0 : 1.0)) w.reached_bound = true;
  }
  return w;
}

ParameterProfile assemble(const TuningObjective& obj, const std::vector<double>& u0, int i,
                          double tuned_cost, const Walk& down, const Walk& up,
                          const ProfileOptions& o) {
  const ParameterSpace& space = obj.space();
  const std::size_t I = static_cast<std::size_t>(i);
  const auto value_at = [&](double unit) {
    std::vector<double> u = u0;
    u[I] = unit;
    return space.from_unit(u)[I];
  };
  ParameterProfile p;
  p.name = space.specs()[I].name;
  p.tuned = space.from_unit(u0)[I];
  p.tuned_at_bound = u0[I] <= 0.0 || u0[I] >= 1.0;
  for (auto it = down.points.rbegin(); it != down.points.rend(); ++it) p.points.push_back(*it);
  p.points.push_back(ProfilePoint{p.tuned, tuned_cost, true, "tuned"});
  p.points.insert(p.points.end(), up.points.begin(), up.points.end());
  p.range_lower = value_at(down.last_in_band_unit);
  p.range_upper = value_at(up.last_in_band_unit);
  p.range_at_lower_bound = down.reached_bound || u0[I] <= 0.0;
  p.range_at_upper_bound = up.reached_bound || u0[I] >= 1.0;
  // One in-band step either side is the resolution of the profile, not a flat cost.
  p.undetermined = down.in_band + up.in_band >= 3;
  const std::string band = format_number(100 * o.tolerance);
  if (p.undetermined) {
    p.recommended = value_at(0.5 * (down.last_in_band_unit + up.last_in_band_unit));
    p.recommendation = fmt::format(
        "J stays within {} % of the tuned J over [{:.4g}, {:.4g}]{}; the centre of that range ({} "
        "scale) keeps the most distance from where J rises",
        band, p.range_lower, p.range_upper,
        p.range_at_lower_bound || p.range_at_upper_bound ? " (up to a bound of the box)" : "",
        to_string(space.specs()[I].scale));
  } else {
    p.recommended = p.tuned;
    p.recommendation = fmt::format(
        "J leaves the {} % band (or a requirement fails) after {} step(s) down and {} up (steps of "
        "{} of the unit range): the cost determines it to about a step",
        band, down.in_band + 1, up.in_band + 1, format_number(o.step));
  }
  return p;
}

}  // namespace

std::vector<ParameterProfile> profile_parameters(const TuningObjective& obj,
                                                 const std::vector<double>& tuned_unit,
                                                 double tuned_cost, const ProfileOptions& options,
                                                 ThreadPool& pool, bool* timed_out) {
  const int n = obj.space().size();
  std::vector<Walk> walks(static_cast<std::size_t>(2 * n));
  const auto one = [&](int k) {
    walks[static_cast<std::size_t>(k)] =
        walk(obj, tuned_unit, k / 2, k % 2 == 0 ? -1.0 : 1.0, tuned_cost, options, pool);
  };
  if (pool.threads() > 1) {
    // Every direction on its own thread, the simulations of all of them on the shared pool.
    std::vector<std::thread> threads;
    for (int k = 0; k < 2 * n; ++k) threads.emplace_back(one, k);
    for (auto& t : threads) t.join();
  } else {
    for (int k = 0; k < 2 * n; ++k) one(k);
  }
  std::vector<ParameterProfile> out;
  for (int i = 0; i < n; ++i) {
    const Walk& down = walks[static_cast<std::size_t>(2 * i)];
    const Walk& up = walks[static_cast<std::size_t>(2 * i + 1)];
    if (timed_out && (down.timed_out || up.timed_out)) *timed_out = true;
    out.push_back(assemble(obj, tuned_unit, i, tuned_cost, down, up, options));
  }
  return out;
}

}  // namespace ermcsi
