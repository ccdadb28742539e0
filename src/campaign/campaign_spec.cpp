// CampaignSpec validation, the perturbed closed loop of one sample, the samples of a campaign
// and the fingerprint a resumed run must match.
#include <fmt/format.h>
#include <fmt/ranges.h>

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

// An uncertain quantity must exist for the model: a mass scale needs the planar arm, a noise
// seed a noisy scenario, a torque-limit scale finite limits.
Status validate_applicability(const CampaignSpec& spec, const Uncertainty& u,
                              const std::string& field) {
  for (const CampaignController& c : spec.controllers) {
    if (u.quantity == UncertainQuantity::kMassScale && !spec.paper_arm)
      return invalid_input(field + ": does not exist for robot '" + c.nominal.robot.name() +
                           "' (a mass scale applies to the paper's planar arm only)");
    if (u.quantity == UncertainQuantity::kNoiseSeed && !c.nominal.scenario.noise.enabled())
      return invalid_input(fmt::format("{}: scenario '{}' has no observation noise (use a noisy "
                                       "scenario, e.g. paper-noise)", field,
                                       c.nominal.scenario.name));
    if (u.quantity == UncertainQuantity::kTorqueLimitScale)
      for (double l : c.nominal.torque_limits())
        if (!std::isfinite(l))
          return invalid_input(field + ": robot '" + c.nominal.robot.name() +
                               "' has a joint without a torque limit (give scenario.torque_limits)");
  }
  return Status::Ok();
}

// Builds the loops at the extremes of every distribution so a bad range fails before any work.
Status validate_extremes(const CampaignSpec& spec) {
  for (int side = 0; side < 2; ++side) {
    SampleValues v;
    for (const Uncertainty& u : spec.uncertainties) {
      const double x = side ? u.distribution.max_value() : u.distribution.min_value();
      if (u.quantity == UncertainQuantity::kPayload) v.payload = x;
      if (u.quantity == UncertainQuantity::kMassScale) v.mass_scale = x;
      if (u.quantity == UncertainQuantity::kTorqueLimitScale) v.torque_limit_scale = x;
      if (u.quantity == UncertainQuantity::kNoiseSeed) v.noise_seed = u.first_seed;
    }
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
  std::set<UncertainQuantity> seen;
  for (const Uncertainty& u : uncertainties) {
    const std::string field = "campaign.uncertainty." + to_string(u.quantity);
    if (!seen.insert(u.quantity).second) return invalid_input(field + ": given twice");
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

Expected<ClosedLoopSpec> perturbed_loop(const ClosedLoopSpec& nominal, bool paper_arm,
                                        const SampleValues& v) {
  ClosedLoopSpec s = nominal;
  if (v.torque_limit_scale) {
    std::vector<double> limits = nominal.torque_limits();
    for (double& l : limits) l *= *v.torque_limit_scale;
    s.scenario.torque_limits = limits;
  }
  if (paper_arm && (v.payload || v.mass_scale)) {
    ArmParameters& arm = s.scenario.arm;
    if (v.payload) arm.payload = *v.payload;
    if (v.mass_scale)
      for (int i = 0; i < arm.dof(); ++i) {
        arm.mass[i] *= *v.mass_scale;
        arm.inertia[i] *= *v.mass_scale;
      }
    auto robot = make_planar_robot(arm);  // as paper_closed_loop builds it
    if (!robot) return robot.error();
    s.robot = *robot;
  } else if (v.mass_scale) {
    return invalid_input("campaign.uncertainty.mass_scale: does not exist for robot '" +
                         nominal.robot.name() + "' (the paper's planar arm only)");
  } else if (v.payload) {
    s.scenario.payload = *v.payload;
  }
  if (v.noise_seed) {
    if (!s.scenario.noise.enabled())
      return invalid_input("campaign.uncertainty.noise_seed: scenario '" + s.scenario.name +
                           "' has no observation noise");
    s.scenario.noise.seed = *v.noise_seed;
  }
  ERMCSI_RETURN_IF_ERROR(s.Validate());
  return s;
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
