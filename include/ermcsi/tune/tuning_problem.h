// The Er-MCSI tuning problem of `ermcsi-tune run` (section IV-E(5)): which controller, which of
// its parameters are free (bounds and scales), the scenario set with variants, the cost, and the
// stability conditions every candidate must meet before it is simulated (the Proposition of
// section III-D: G_P and (1/(q+ε0)) G_F OSP, eqs. (18)–(19); d > 0.5 so Q ≻ 0, section IV-C;
// ε, ε0 > 0, eq. (19)).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/sim/simulator.h"
#include "ermcsi/tune/objective.h"
#include "ermcsi/tune/parameter_space.h"
#include "ermcsi/tune/requirements.h"
#include "ermcsi/tune/thread_pool.h"

namespace ermcsi {

enum class Aggregation {
  kMean,   ///< mean over the variants
  kWorst,  ///< largest (worst) variant cost
};
Expected<Aggregation> parse_aggregation(const std::string& text, const std::string& field);
std::string to_string(Aggregation a);

/// A modification of a scenario. Unset fields keep the scenario's value.
struct ScenarioVariant {
  std::string name;                        ///< label in reports, e.g. "payload 1.5 kg"
  std::optional<double> payload;           ///< tip mass, kg, [0, 100]
  std::optional<double> torque_scale;      ///< multiplies every torque limit, (0, 10]
  std::optional<std::uint64_t> noise_seed; ///< noise seed (only meaningful with noise on)
};

/// One scenario of the tuning set.
struct TuningScenario {
  std::string scenario = "paper-normal";  ///< a built-in scenario name (sim/scenario.h)
  /// Simulated time, s, (0, 1e4]; unset = the scenario's. Shorter windows are the honest speed
  /// lever (issue 5): the first periods of the square wave hold the adaptation transient.
  std::optional<double> duration;
  std::vector<ScenarioVariant> variants;  ///< empty = the scenario itself
  Aggregation aggregation = Aggregation::kMean;  ///< over the variants
  double weight = 1.0;  ///< weight in the weighted mean over scenarios, (0, 1e6]

  std::string label() const;  ///< "paper-strict (8 s)"
};

/// How the model-following IAE of one variant enters its cost.
enum class IaeForm {
  /// Σ_i w_i IAE_i / Σ_i w_i IAE_i^ref: the joints' errors added in rad s (weighted per joint by
  /// CostWeights::joint_weights), over the reference's sum. A joint's share of the cost is its
  /// share of the error.
  kSum,
  /// (1/m) Σ_i IAE_i / IAE_i^ref: every joint weighs the same whatever its error, so a joint
  /// with a tiny IAE (the paper arm's θ_2) can pay for a large loss on another.
  kMeanJointRatio,
};
/// "sum" | "mean_joint_ratio".
Expected<IaeForm> parse_iae_form(const std::string& text, const std::string& field);
std::string to_string(IaeForm f);

/// Weights of the per-variant cost
///   c = w_iae · I + w_sink · sink / max(sink^ref, sink_floor)
///     + w_windup · |slope| / max(|slope^ref|, windup_floor) + w_effort · Σ_i E_i / Σ_i E_i^ref,
/// where I is the IAE term of IaeForm and ^ref is the same variant simulated with the reference
/// controller at its paper parameters. The scenario cost aggregates c over variants, J is the
/// weighted mean over scenarios. With only w_iae = 1 the reference parameters score exactly 1.
struct CostWeights {
  double iae = 1.0;     ///< model-following IAE (metrics.iae), [0, 1e6]
  IaeForm iae_form = IaeForm::kSum;
  /// Per-joint weights w_i of IaeForm::kSum, each [0, 1e6], not all 0; empty = 1 for every
  /// joint; otherwise one per joint of the robot.
  std::vector<double> joint_weights;
  double sink = 0.0;    ///< largest θ_1 sink while r_1 = 0 (Figs. 6–8), [0, 1e6]
  double windup = 0.0;  ///< ‖K_F‖_F slope over the last third (Fig. 9), [0, 1e6]
  double effort = 0.0;  ///< control effort ∫sat(u)², [0, 1e6]
  double sink_floor = 0.01;   ///< rad, (0, inf): normaliser when the reference does not sink
  double windup_floor = 1.0;  ///< gain units/s, (0, inf)
  /// `dof`: the robot's joint count (joint_weights must match it when given).
  Status Validate(int dof) const;
};

struct TuningProblem {
  ControllerKind controller = ControllerKind::kType1;
  /// Fixed values of every parameter that is not free (the paper's by default).
  ControllerSpec base = ControllerSpec::paper(ControllerKind::kType1);
  /// Free parameters. Names: alpha, beta, eps, eps0, gamma, tau, d (Er-MCSI kinds; ermcsi and
  /// mcs use alpha, beta, d), kp1..kpm, ki1..kim, kd1..kdm (pid, one per joint of m; the paper's
  /// arm: kp1, kp2, ki1, ki2, kd1, kd2).
  std::vector<ParameterSpec> parameters;
  std::vector<TuningScenario> scenarios;
  CostWeights weights;
  /// Bounds every candidate must meet on every variant; a violation makes it infeasible
  /// (requirements.h). Relative bounds compare with the reference controller at its paper
  /// parameters on the same variant, for every controller tuned (a PID baseline included).
  /// Default: the θ_1 sink no worse than the paper's type 1.
  std::vector<Requirement> requirements = default_requirements();
  /// The controller whose paper parameters normalise the cost (so a tuned PID and a tuned
  /// type 1 are scored on one scale). Default type 1.
  ControllerKind reference_controller = ControllerKind::kType1;
  /// Simulator settings (record_trajectory is turned off and residual_interval set below).
  SimulatorOptions sim;
  /// Spacing of the sampled model-following errors θ̄ − θ that form the residuals of the Ceres
  /// refinement, s, (0, 1].
  double residual_interval = 0.01;
  /// A candidate may take at most this many times the integrator steps the reference controller
  /// needed on the same variant, [1.5, 1e4]; more makes it infeasible ("too slow"). Some corners
  /// of the box (e.g. α = 1e5, β = 1e9, d <= 1 on paper-strict) chatter into millions of steps.
  /// A step count, unlike a wall-time limit, gives the same verdict on every machine.
  double max_steps_factor = 5.0;
  /// Per-simulation wall-time safety net, s, [0, inf); 0 = none. Only reached on a machine far
  /// slower than the step limit assumes; then determinism is lost and the report says so.
  double max_sim_seconds = 120.0;
  /// The robot to tune for; unset = the paper's arm of each scenario (paper_closed_loop()).
  std::optional<RobotModel> robot;
  /// With `robot`: the design every candidate's C_E is synthesized from, with the candidate's d
  /// (section IV-C); its dof must be the robot's.
  DesignOptions design;
  /// With `robot`: a finished design (e.g. a design file) used as it is; d is then not free.
  std::optional<DesignResult> fixed_design;
  /// Tune although the Proposition's OSP condition cannot hold for this controller (type 2's
  /// G_P, the PI law of ermcsi/mcs); every output then carries a warning.
  bool waive_osp = false;

  Status Validate() const;
  /// The default problem: `kind` with its default free parameters (type 1: α, β, d) on the
  /// paper's full-length (20 s) runs paper-normal (nominal and a 1.5 kg payload), paper-strict
  /// and paper-strict-slow; Σ IAE cost; the default requirements. The noise runs (10 times the
  /// cost of the others) are held out for validation.
  static TuningProblem paper_default(ControllerKind kind = ControllerKind::kType1);
};

/// Default bounds/scale/start of a parameter name for `kind` (start = the value in `base`). A
/// PID has m = base.kp.size() joints and accepts kpN, kiN, kdN for N in 1..m; their bounds are
/// kp [1, 1e5] N m/rad, ki [1, 1e6] N m/(rad s), kd [0.01, 1e4] N m s/rad on a log scale, widened
/// where needed to hold a decade either side of the start (a robot's wrist gains, scaled by its
/// inertia, lie far below the paper arm's). kpN with N > m is refused, naming it.
Expected<ParameterSpec> default_parameter(ControllerKind kind, const std::string& name,
                                          const ControllerSpec& base);
/// The parameter names `kind` accepts; a PID's for `dof` joints, [1, limits::kMaxDof]:
/// kp1..kpm, ki1..kim, kd1..kdm (other kinds ignore `dof`).
std::vector<std::string> parameter_names(ControllerKind kind, int dof = 2);
/// Sets parameter `name` of `spec` to `value` (kpN etc. must name one of the PID's joints).
Status apply_parameter(ControllerSpec* spec, const std::string& name, double value);

/// The stability conditions of one candidate.
struct StabilityVerdict {
  bool applicable = true;  ///< false for PID (no adaptive law)
  bool ok = false;         ///< every enforced condition holds
  bool gp_osp = false, kf_path_osp = false;
  double gp_rho = 0, kf_path_rho = 0;  ///< output passivity indices ρ* (−inf if unbounded)
  bool gp_structurally_impossible = false;  ///< G_P can never be OSP for this kind
  bool waived = false;     ///< waive_osp was needed for `ok`
  std::string reason;      ///< the first violated condition, or "all conditions hold"
};
/// Checks d > 0.5, ε, ε0 > 0 and, via the exact OSP check (verify/passivity.h), G_P and
/// (1/(q+ε0)) G_F (eqs. (18)–(19)). With waive_osp the OSP conditions are reported, not enforced.
StabilityVerdict check_stability(const ControllerSpec& spec, bool waive_osp);

/// One simulated variant: what the report tabulates.
struct VariantOutcome {
  std::string scenario, variant;
  bool ok = false;
  std::string failure;
  Metrics metrics;
  double cost = 0;  ///< c of CostWeights (normalised by the reference)
  std::vector<RequirementCheck> checks;  ///< every requirement that applies to this variant
  bool requirements_met() const;
};

/// The expanded task list and the reference metrics; an Objective over the free parameters.
class TuningObjective : public Objective {
 public:
  /// Validates `problem`, expands scenarios × variants and simulates the reference controller
  /// at its paper parameters on every task (on `threads` threads) for the normalisers.
  static Expected<std::shared_ptr<TuningObjective>> create(const TuningProblem& problem,
                                                           ThreadPool& pool);
  static Expected<std::shared_ptr<TuningObjective>> create(const TuningProblem& problem,
                                                           int threads);

  const TuningProblem& problem() const { return problem_; }
  const ParameterSpace& space() const { return space_; }
  ControllerSpec spec_for(const std::vector<double>& x) const;

  std::string precheck(const std::vector<double>& x) const override;
  int num_tasks() const override { return static_cast<int>(tasks_.size()); }
  TaskOutcome evaluate_task(const std::vector<double>& x, int task) const override;
  Evaluation combine(const std::vector<double>& x,
                     const std::vector<TaskOutcome>& tasks) const override;

  /// Simulates `spec` on every task (threads as given), returning per-variant outcomes and J
  /// (+inf when any variant fails). Used for the paper/tuned/PID comparison.
  std::vector<VariantOutcome> evaluate_spec(const ControllerSpec& spec, ThreadPool& pool,
                                            double* cost) const;
  std::vector<VariantOutcome> evaluate_spec(const ControllerSpec& spec, int threads,
                                            double* cost) const;
  /// Simulates `spec` on `scenario` with the problem's robot and a design synthesized for the
  /// candidate's d, or the paper's closed loop when the problem has no robot. A run that does
  /// not complete is an error (SimulationResult::outcome()).
  Expected<SimulationResult> simulate_on(const Scenario& scenario, const ControllerSpec& spec,
                                         const SimulatorOptions& options) const;
  /// One task: a scenario variant with the reference controller's metrics on it.
  struct Task {
    int scenario = 0;
    std::string variant;
    Scenario sim_scenario;
    Metrics reference;
    long reference_steps = 0;  ///< integrator steps of the reference run
    long reference_rhs = 0;    ///< right-hand-side calls of the reference run (its cost)
    /// Per requirement (empty for kinds that need no step response): the reference run's worst
    /// step-response characteristics per joint.
    std::vector<std::vector<StepEnvelope>> reference_steps_info{};
  };
  const std::vector<Task>& tasks() const { return tasks_; }
  /// Simulator options for a run whose reference needed `reference_steps` steps (the step
  /// limit is max_steps_factor times that; 0 = no step limit beyond the simulator's).
  SimulatorOptions sim_options(long reference_steps) const;
  /// The variant cost c of `m` against reference `ref` (CostWeights).
  double variant_cost(const Metrics& m, const Metrics& ref) const;
  /// The requirements that apply to the scenario of `task`, checked on the run `run` against
  /// the task's reference run (Task::reference, Task::reference_steps_info).
  Expected<std::vector<RequirementCheck>> check_requirements(int task,
                                                             const SimulationResult& run) const;
  /// Per requirement: the worst step-response characteristics of each joint of `run` (which
  /// recorded its trajectory) on `scenario`'s reference steps; empty for the other kinds.
  Expected<std::vector<std::vector<StepEnvelope>>> step_envelopes(const SimulationResult& run,
                                                                  const Scenario& scenario) const;
  /// Task indices, most expensive reference run first (longest-first scheduling).
  const std::vector<int>& task_order() const override { return task_order_; }
  /// J from per-task variant costs (aggregation, then weighted mean).
  double aggregate(const std::vector<double>& variant_costs) const;

 private:
  TuningProblem problem_;
  ParameterSpace space_;
  std::vector<Task> tasks_;
  SimulatorOptions sim_;
  std::vector<double> residual_scale_;  ///< per task and joint: 1/sqrt(ISE_ref) · sqrt(Δt·w)
  std::vector<int> task_order_;
  bool needs_steps_ = false;  ///< a requirement reads the step response (trajectory recorded)
};

/// Builds the scenario of `ts` with `variant` applied, for `robot` (null = the paper's arm).
Expected<Scenario> build_variant_scenario(const TuningScenario& ts, const ScenarioVariant* variant,
                                          const RobotModel* robot = nullptr);

}  // namespace ermcsi
