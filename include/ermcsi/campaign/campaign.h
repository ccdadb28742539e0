// A robustness campaign: the same closed loops (one per controller) simulated over N samples of
// what the engineer does not know (payload, link masses, motor torque, noise realisation), with
// per-metric distributions, requirement-violation probabilities and paired differences between
// controllers. Every sample runs every controller (paired samples), so differences are tight.
//
// Deterministic: the design, every simulation and every statistic depend only on the spec and
// the seeds, never on the thread count, the order samples finish in, or MPI ranks.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ermcsi/campaign/sample_metrics.h"
#include "ermcsi/campaign/sampling.h"
#include "ermcsi/campaign/statistics.h"
#include "ermcsi/campaign/uncertainty.h"
#include "ermcsi/core/status.h"
#include "ermcsi/sim/closed_loop_spec.h"
#include "ermcsi/sim/simulator.h"

namespace ermcsi {

/// One controller of the campaign with its nominal closed loop.
struct CampaignController {
  std::string name;          ///< label in results ("type1", "tuned-pid"), unique, [A-Za-z0-9_.-]+
  ClosedLoopSpec nominal;    ///< robot, design, controller and scenario before perturbation
  /// Canonical text of how the loop was configured (the caller's config); part of the
  /// fingerprint --resume checks.
  std::string description;
};

/// A requirement on one metric: the sample violates it when metric > threshold (or the run did
/// not complete).
struct MetricThreshold {
  std::string metric;        ///< a name of sample_metric_names()
  double threshold = 0.0;    ///< finite, in the metric's unit
};

struct CampaignSpec {
  std::vector<CampaignController> controllers;  ///< 1..16, same robot joint count
  /// The robot of every nominal loop is the planar arm built from scenario.arm (the paper's arm;
  /// inertial, damping and payload values then rebuild it from the perturbed ArmParameters).
  /// False: a URDF (or other) robot, perturbed through RobotModel::with_inertial_scales,
  /// with_damping and the scenario's payload.
  bool paper_arm = true;
  std::vector<Uncertainty> uncertainties;  ///< at most one per quantity
  std::vector<MetricThreshold> requirements;
  SimulatorOptions simulator;              ///< record_trajectory is forced off
  SamplingMethod sampling = SamplingMethod::kSobol;
  long samples = 64;                       ///< N, [1, limits::kMaxCampaignSamples]
  std::uint64_t seed = 1;                  ///< design and bootstrap seed

  /// Everything a run needs, with messages naming the field.
  Status Validate() const;
};

struct CampaignOptions {
  int threads = 1;                 ///< concurrent simulations on this process, [1, kMaxThreads]
  /// JSON-lines results file: a header line with the campaign's fingerprint, then one line per
  /// (sample, controller) as it finishes. Empty = none. It is the checkpoint `resume` reads.
  std::string results_path;
  bool resume = false;             ///< reuse the finished lines of results_path (same fingerprint)
  double max_time = 0.0;           ///< wall-time limit of the campaign, s, [0, 1e9]; 0 = none
  BootstrapOptions bootstrap;      ///< seed is replaced by CampaignSpec::seed
  /// Called (from any thread, serialized) after each finished task with done and total counts.
  std::function<void(long done, long total)> progress;
  /// Rank 0 of an MPI world of more than one rank (mpi.h): its `threads` threads and the other
  /// ranks (each running run_campaign_worker) share the tasks.
  bool distributed = false;

  Status Validate() const;
};

/// One simulated (sample, controller) pair.
struct SampleRecord {
  long sample = 0;
  int controller = 0;
  SampleValues values;
  Termination termination = Termination::kCompleted;
  std::string detail;        ///< termination_detail of the run
  double final_time = 0.0;
  std::vector<double> metrics;  ///< in the order of sample_metric_names()
  double wall_seconds = 0.0;    ///< not part of any comparable output
  double cpu_seconds = 0.0;     ///< CPU time of the simulating thread; not comparable either
};

struct RequirementResult {
  MetricThreshold requirement;
  long violations = 0, n = 0;
  Interval probability;  ///< Wilson 95 % interval of violations / n
};

struct MetricResult {
  std::string metric;
  DistributionSummary summary;  ///< over the completed samples
  long worst_sample = -1;       ///< index of the completed sample with the largest value
  double worst_value = 0.0;
};

struct ControllerResult {
  std::string name;
  long completed = 0, diverged = 0, too_slow = 0;  ///< too slow: step or wall-time limit
  Interval failure_probability;                    ///< Wilson interval of (n − completed) / n
  std::vector<MetricResult> metrics;               ///< the controller's applicable metrics
  std::vector<RequirementResult> requirements;
};

/// Controller `other` minus controller 0 on the samples both completed.
struct PairedDifference {
  std::string controller, baseline, metric;
  long n = 0;
  Interval mean_difference, median_difference;  ///< bootstrap over the paired samples
  Interval probability_better;  ///< P(other < baseline), Wilson interval
};

struct CampaignResult {
  long samples = 0;               ///< N asked for
  long finished = 0;              ///< samples with every controller done (= samples unless partial)
  bool partial = false;           ///< stopped by Ctrl-C or max_time
  std::string stop_reason;        ///< "interrupted", "time limit"; empty when complete
  std::vector<SampleRecord> records;       ///< sample-major, controller-minor, finished samples
  std::vector<ControllerResult> controllers;
  std::vector<PairedDifference> differences;
  long resumed = 0;               ///< tasks read back from the results file
  double wall_seconds = 0.0;
};

/// Builds sample `values`' closed loop from a nominal one: payload, link masses, centres of
/// mass, inertias and joint damping (paper arm: in scenario.arm, the robot rebuilt from it; other
/// robots: RobotModel::with_inertial_scales / with_damping), torque limits, noise seed and σ,
/// initial angles (nominal θ(0) + offset). Errors: kInvalidInput when a value does not fit the
/// model (a link the robot does not have, noise the scenario does not have).
Expected<ClosedLoopSpec> perturbed_loop(const ClosedLoopSpec& nominal, bool paper_arm,
                                        const SampleValues& values);
/// The simulator options of sample `values` (its controller sample rate, if varied).
SimulatorOptions sample_simulator_options(const SimulatorOptions& base,
                                          const SampleValues& values);

/// The design rows and every sample's values.
Expected<std::vector<SampleValues>> campaign_samples(const CampaignSpec& spec);

/// The fingerprint fields --resume compares (name → canonical text).
std::map<std::string, std::string> campaign_fingerprint(const CampaignSpec& spec);

/// Runs (or, with options.resume, finishes) the campaign and computes its statistics.
/// Errors: kInvalidInput (bad spec or options, a resume against a changed campaign naming the
/// field), kIoError (results file). A run that is interrupted or hits max_time is a partial
/// result with statistics over the samples finished so far.
Expected<CampaignResult> run_campaign(const CampaignSpec& spec, const CampaignOptions& options);

/// Statistics of finished records (sample-major) as run_campaign computes them.
void compute_statistics(const CampaignSpec& spec, const BootstrapOptions& bootstrap,
                        CampaignResult* result);

}  // namespace ermcsi
