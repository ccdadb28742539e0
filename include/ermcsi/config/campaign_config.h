// TOML input of `ermcsi-tune campaign --config`: a simulate config (the [robot], [design],
// [scenario], [controller] and [simulator] tables of scenario_config.h) plus a [campaign] table:
//
//   [campaign]
//   samples = 64                 # N, [1, limits::kMaxCampaignSamples]
//   seed = 1                     # design and bootstrap seed, >= 0
//   sampling = "sobol"           # sobol | latin-hypercube | monte-carlo
//   controllers = ["type1", "pid"]   # kinds with their defaults; or [[campaign.controller]]
//   [[campaign.controller]]      # name = "tuned", then any key of [controller]
//   [campaign.requirements]      # metric = threshold: violated when metric > threshold
//   [campaign.uncertainty.payload]             # distribution = "uniform", lower, upper (kg)
//   [campaign.uncertainty.mass_scale]          # distribution = "normal", mean, sd
//   [campaign.uncertainty.torque_limit_scale]  # distribution = "choice", values = [..]
//   [campaign.uncertainty.noise_seed]          # first = 1: sample i gets seed first + i
//   [[campaign.uncertainty.link_mass_scale]]   # link = 2, then a distribution (also link_com_scale,
//                                              # link_inertia_scale; joint = k for joint_damping,
//                                              # initial_theta_offset); one table per index
//   [campaign.uncertainty.velocity_noise_sigma]  # rad/s (position_noise_sigma: rad)
//   [campaign.uncertainty.sample_rate]         # distribution = "choice", values = [Hz, ...]
//
// Without [campaign.uncertainty] the defaults apply (campaign_default_uncertainties). Each
// controller's closed loop is the simulate config with its [controller] table; every sample's
// loop is that config with the sample's values, so replay_toml() writes a file that
// `ermcsi-tune simulate --config` runs to the same numbers.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ermcsi/campaign/campaign.h"
#include "ermcsi/core/status.h"

namespace ermcsi {

/// What the command line sets on top of the file (unset / empty = the file's or the default).
struct CampaignInputs {
  std::string config_path;  ///< TOML file; empty = built-ins only
  std::optional<std::string> scenario, robot, base, tip, design, sampling;
  std::optional<double> duration;
  std::vector<std::string> controllers;  ///< controller kinds, each with its defaults
  std::optional<long long> samples;
  std::optional<unsigned long long> seed;
  std::vector<std::pair<std::string, double>> requirements;  ///< metric, threshold
  /// Tuned PID gains (`ermcsi-tune run --controller pid --json` files) per torque-limit regime:
  /// every PID controller without its own kp/ki/kd takes the gains of the scenario's regime
  /// (its limits those of paper-normal or paper-strict) and is named "pid-tuned" unless named.
  std::optional<std::string> pid_normal, pid_strict;
};

struct CampaignConfig {
  CampaignSpec spec;
  /// Per controller, the simulate TOML of its nominal loop (absolute paths).
  std::vector<std::string> controller_toml;
};

/// Defaults when no [campaign.uncertainty] is given, for the first controller's nominal loop:
/// payload uniform [0, 2 p] kg around the nominal p (p = 0: [0, 1] kg); mass_scale uniform
/// [0.9, 1.1] (paper arm only); torque_limit_scale uniform [0.8, 1] (when every joint has a
/// limit); noise_seed from 1 (noisy scenarios only).
std::vector<Uncertainty> campaign_default_uncertainties(const ClosedLoopSpec& nominal,
                                                        bool paper_arm);

/// Reads the file (if any), applies the inputs and builds the campaign. Messages name the field.
Expected<CampaignConfig> load_campaign_config(const CampaignInputs& inputs);

/// The simulate config of sample `values` with controller `controller`: the controller's TOML
/// with the perturbed torque limits, arm (paper arm) or [robot] payload (URDF), and noise seed;
/// `comment` lines go on top.
Expected<std::string> replay_toml(const CampaignConfig& config, int controller,
                                  const SampleValues& values, const std::string& comment);

}  // namespace ermcsi
