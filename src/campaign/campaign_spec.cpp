// CampaignSpec validation, the perturbed closed loop of one sample, the samples of a campaign
// and the fingerprint a resumed run must match.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "ermcsi/campaign/campaign.h"
#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"
#include "ermcsi/robot/planar_arm.h"

namespace ermcsi {

namespace {

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') return false;
  return true;
}

Status validate_controllers(const CampaignSpec& spec) {
  const size_t k = spec.controllers.size();
  if (k < 1 || k > 16)
    return invalid_input(fmt::format("campaign.controllers: {} given, allowed 1..16", k));
  std::set<std::string> names;
  for (const CampaignController& c : spec.controllers) {
    if (!valid_name(c.name))
      return invalid_input(fmt::format("campaign.controllers: name '{}' must be 1..64 characters of "
                                       "[A-Za-z0-9_.-]", c.name));
    if (!names.insert(c.name).second)
      return invalid_input(fmt::format("campaign.controllers: name '{}' appears twice", c.name));
    ERMCSI_RETURN_IF_ERROR(c.nominal.Validate());
    if (c.nominal.robot.dof() != spec.controllers[0].nominal.robot.dof())
      return invalid_input(fmt::format("campaign.controllers: '{}' has {} joints, '{}' {}", c.name,
                                       c.nominal.robot.dof(), spec.controllers[0].name,
                                       spec.controllers[0].nominal.robot.dof()));
  }
  return Status::Ok();
}

// Sample rates: each listed rate must divide every controller's run (rate · duration an
// integer, as the simulator requires) and give a valid simulator configuration.
Status validate_sample_rates(const CampaignSpec& spec, const Uncertainty& u,
                             const std::string& field) {
  for (size_t i = 0; i < u.distribution.values.size(); ++i) {
    SimulatorOptions o = spec.simulator;
    o.sample_rate = u.distribution.values[i];
    const std::string at = fmt::format("{}.values[{}]", field, i + 1);
    if (const Status st = o.Validate(); !st.ok()) return invalid_input(at + ": " + st.message());
    if (o.sample_rate == 0.0) continue;
    for (const CampaignController& c : spec.controllers) {
      const double n = o.sample_rate * c.nominal.scenario.duration;
      if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n))
        return invalid_input(fmt::format(
            "{}: {} Hz does not divide the run of {} s (rate x duration = {} must be an integer; "
            "list rates that do)", at, format_number(o.sample_rate),
            format_number(c.nominal.scenario.duration), format_number(n)));
    }
  }
  return Status::Ok();
}

// An uncertain quantity must exist for the model: a link or joint index within the robot, a
// noise seed a noisy scenario, a noise σ its noisy channel, a torque-limit scale finite limits.
Status validate_applicability(const CampaignSpec& spec, const Uncertainty& u,
                              const std::string& field) {
  using Q = UncertainQuantity;
  const std::string key = uncertainty_index_key(u.quantity);
  for (const CampaignController& c : spec.controllers) {
    const RobotModel& robot = c.nominal.robot;
    if (!key.empty() && u.index > robot.dof())
      return invalid_input(fmt::format("{}: {} {} does not exist for robot '{}' ({} {}s)", field,
                                       key, u.index, robot.name(), robot.dof(), key));
    const NoiseOptions& noise = c.nominal.scenario.noise;
    if (u.quantity == Q::kNoiseSeed && !noise.enabled())
      return invalid_input(fmt::format("{}: scenario '{}' has no observation noise (use a noisy "
                                       "scenario, e.g. paper-noise)", field,
                                       c.nominal.scenario.name));
    if ((u.quantity == Q::kVelocityNoiseSigma && !noise.velocity) ||
        (u.quantity == Q::kPositionNoiseSigma && !noise.position))
      return invalid_input(fmt::format(
          "{}: scenario '{}' has no {} noise (scenario.noise.{} = false)", field,
          c.nominal.scenario.name, u.quantity == Q::kVelocityNoiseSigma ? "velocity" : "position",
          u.quantity == Q::kVelocityNoiseSigma ? "velocity" : "position"));
    if (u.quantity == Q::kTorqueLimitScale)
      for (double l : c.nominal.torque_limits())
        if (!std::isfinite(l))
          return invalid_input(field + ": robot '" + robot.name() +
                               "' has a joint without a torque limit (give scenario.torque_limits)");
  }
  if (u.quantity == Q::kSampleRate) return validate_sample_rates(spec, u, field);
  return Status::Ok();
}

// Builds the loops at the extremes of every distribution so a bad range fails before any work.
Status validate_extremes(const CampaignSpec& spec) {
  for (int side = 0; side < 2; ++side) {
    SampleValues v;
    for (const Uncertainty& u : spec.uncertainties)
      v.set(u, u.quantity == UncertainQuantity::kNoiseSeed
                   ? static_cast<double>(u.first_seed)
                   : side ? u.distribution.max_value() : u.distribution.min_value());
    for (const CampaignController& c : spec.controllers) {
      auto loop = perturbed_loop(c.nominal, spec.paper_arm, v);
      if (!loop) return loop.error();
    }
  }
  return Status::Ok();
}

}  // namespace

Status CampaignSpec::Validate() const {
  ERMCSI_RETURN_IF_ERROR(validate_controllers(*this));
  ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit("campaign.samples", samples, 1,
                                                          limits::kMaxCampaignSamples,
                                                          "kMaxCampaignSamples"));
  std::set<std::string> seen;
  for (const Uncertainty& u : uncertainties) {
    const std::string field = "campaign.uncertainty." + u.name();
    if (!seen.insert(u.name()).second) return invalid_input(field + ": given twice");
    ERMCSI_RETURN_IF_ERROR(u.Validate(field));
    ERMCSI_RETURN_IF_ERROR(validate_applicability(*this, u, field));
  }
  for (const MetricThreshold& r : requirements) {
    const std::string field = "campaign.requirements." + r.metric;
    if (sample_metric_index(r.metric) < 0)
      return invalid_input(field + ": unknown metric (" + fmt::format("{}", fmt::join(sample_metric_names(), ", ")) + ")");
    ERMCSI_RETURN_IF_ERROR(require_finite(field, r.threshold));
  }
  ERMCSI_RETURN_IF_ERROR(simulator.Validate());
  return validate_extremes(*this);
}

Status CampaignOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit("--threads", threads, 1,
                                                          limits::kMaxThreads, "kMaxThreads"));
  ERMCSI_RETURN_IF_ERROR(require_in_range("--max-time", max_time, 0.0, 1e9));
  ERMCSI_RETURN_IF_ERROR(require_int_in_range("bootstrap resamples", bootstrap.resamples, 10, 1000000));
  ERMCSI_RETURN_IF_ERROR(require_in_range("bootstrap confidence", bootstrap.confidence, 0.0, 1.0,
                                          true, true));
  if (resume && results_path.empty())
    return invalid_input("--resume: needs --results FILE (the results file of the interrupted run)");
  return Status::Ok();
}

namespace {

// Paper arm: the sample's arm parameters, from which the robot is rebuilt (as paper_closed_loop
// builds it, so that the replay's [scenario.arm] gives the same robot).
void perturb_arm(const SampleValues& v, ArmParameters* arm) {
  if (v.payload) arm->payload = *v.payload;
  if (v.mass_scale)
    for (int i = 0; i < arm->dof(); ++i) {
      arm->mass[i] *= *v.mass_scale;
      arm->inertia[i] *= *v.mass_scale;
    }
  for (const auto& [k, x] : v.link_mass_scale) arm->mass[k - 1] *= x;
  for (const auto& [k, x] : v.link_com_scale) arm->com[k - 1] *= x;
  for (const auto& [k, x] : v.link_inertia_scale) arm->inertia[k - 1] *= x;
  if (!v.joint_damping.empty()) arm->viscous_friction.resize(arm->length.size(), 0.0);
  for (const auto& [k, x] : v.joint_damping) arm->viscous_friction[k - 1] = x;
}

// Any other robot: InertialScales (the replay's [robot] mass_scale, com_scale, inertia_scale)
// and damping ([robot] damping) applied to the nominal model.
Expected<RobotModel> perturb_robot(const SampleValues& v, const RobotModel& nominal) {
  RobotModel robot = nominal;
  const size_t m = static_cast<size_t>(nominal.dof());
  InertialScales s;
  if (v.mass_scale || !v.link_mass_scale.empty()) s.mass.assign(m, v.mass_scale.value_or(1.0));
  if (v.mass_scale || !v.link_inertia_scale.empty())
    s.inertia.assign(m, v.mass_scale.value_or(1.0));
  if (!v.link_com_scale.empty()) s.com.assign(m, 1.0);
  for (const auto& [k, x] : v.link_mass_scale) s.mass[k - 1] *= x;
  for (const auto& [k, x] : v.link_com_scale) s.com[k - 1] *= x;
  for (const auto& [k, x] : v.link_inertia_scale) s.inertia[k - 1] *= x;
  if (!s.empty()) {
    auto scaled = robot.with_inertial_scales(s);
    if (!scaled) return scaled.error();
    robot = *scaled;
  }
  if (!v.joint_damping.empty()) {
    std::vector<double> b = robot.damping();
    for (const auto& [k, x] : v.joint_damping) b[k - 1] = x;
    auto damped = robot.with_damping(b);
    if (!damped) return damped.error();
    robot = *damped;
  }
  return robot;
}

// A link or joint index beyond the robot (checked by Validate; here for direct callers).
Status check_indices(const SampleValues& v, int m) {
  for (const auto& [name, x] : v.named()) {
    const auto bracket = name.find('[');
    if (bracket == std::string::npos) continue;
    const int k = std::stoi(name.substr(bracket + 1));
    if (k < 1 || k > m)
      return invalid_input(fmt::format("campaign.uncertainty.{}: index {} does not exist for a "
                                       "robot of {} joints", name, k, m));
  }
  return Status::Ok();
}

}  // namespace

Expected<ClosedLoopSpec> perturbed_loop(const ClosedLoopSpec& nominal, bool paper_arm,
                                        const SampleValues& v) {
  ClosedLoopSpec s = nominal;
  const int m = nominal.robot.dof();
  ERMCSI_RETURN_IF_ERROR(check_indices(v, m));
  if (v.torque_limit_scale) {
    std::vector<double> limits = nominal.torque_limits();
    for (double& l : limits) l *= *v.torque_limit_scale;
    s.scenario.torque_limits = limits;
  }
  const bool links = v.mass_scale || !v.link_mass_scale.empty() || !v.link_com_scale.empty() ||
                     !v.link_inertia_scale.empty() || !v.joint_damping.empty();
  if (paper_arm && (v.payload || links)) {
    perturb_arm(v, &s.scenario.arm);
    auto robot = make_planar_robot(s.scenario.arm);  // as paper_closed_loop builds it
    if (!robot) return robot.error();
    s.robot = *robot;
  } else {
    if (links) {
      auto robot = perturb_robot(v, nominal.robot);
      if (!robot) return robot.error();
      s.robot = *robot;
    }
    if (v.payload) s.scenario.payload = *v.payload;
  }
  NoiseOptions& noise = s.scenario.noise;
  if ((v.noise_seed && !noise.enabled()) || (v.velocity_noise_sigma && !noise.velocity) ||
      (v.position_noise_sigma && !noise.position))
    return invalid_input("campaign.uncertainty." +
                         std::string(v.noise_seed && !noise.enabled() ? "noise_seed"
                                     : v.velocity_noise_sigma && !noise.velocity
                                         ? "velocity_noise_sigma"
                                         : "position_noise_sigma") +
                         ": scenario '" + s.scenario.name + "' has no such observation noise");
  if (v.noise_seed) noise.seed = *v.noise_seed;
  if (v.velocity_noise_sigma) noise.velocity_sigma = *v.velocity_noise_sigma;
  if (v.position_noise_sigma) noise.position_sigma = *v.position_noise_sigma;
  if (!v.initial_theta_offset.empty()) {
    std::vector<double>& q0 = s.scenario.initial_theta;
    if (q0.empty()) q0.assign(static_cast<size_t>(m), 0.0);
    for (const auto& [k, x] : v.initial_theta_offset) q0[static_cast<size_t>(k - 1)] += x;
  }
  ERMCSI_RETURN_IF_ERROR(s.Validate());
  return s;
}

SimulatorOptions sample_simulator_options(const SimulatorOptions& base, const SampleValues& v) {
  SimulatorOptions o = base;
  if (v.sample_rate) o.sample_rate = *v.sample_rate;
  return o;
}

Expected<std::vector<SampleValues>> campaign_samples(const CampaignSpec& spec) {
  int dims = 0;
  for (const Uncertainty& u : spec.uncertainties) dims += u.sampled() ? 1 : 0;
  auto design = unit_design(spec.sampling, spec.samples, dims, spec.seed);
  if (!design) return design.error();
  std::vector<SampleValues> values(spec.samples);
  for (long i = 0; i < spec.samples; ++i)
    values[i] = sample_values(spec.uncertainties, (*design)[i], i);
  return values;
}

std::map<std::string, std::string> campaign_fingerprint(const CampaignSpec& spec) {
  std::map<std::string, std::string> f;
  f["samples"] = std::to_string(spec.samples);
  f["seed"] = std::to_string(spec.seed);
  f["sampling"] = to_string(spec.sampling);
  std::string u, names;
  for (const Uncertainty& x : spec.uncertainties) u += (u.empty() ? "" : "; ") + x.describe();
  f["uncertainties"] = u.empty() ? "(none)" : u;
  for (const CampaignController& c : spec.controllers) {
    names += (names.empty() ? "" : ", ") + c.name;
    f["controller " + c.name] = c.description;
  }
  f["controllers"] = names;
  const SimulatorOptions& o = spec.simulator;
  f["simulator"] = fmt::format("rtol {} sample_rate {} max_wall_seconds {} max_steps {}",
                               format_number(o.rtol), format_number(o.sample_rate),
                               format_number(o.max_wall_seconds), o.max_steps);
  return f;
}

}  // namespace ermcsi
