#include "ermcsi/tune/tuning_problem.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"
#include "ermcsi/sim/step_info.h"
#include "ermcsi/tune/thread_pool.h"
#include "ermcsi/verify/paper_filters.h"
#include "ermcsi/verify/passivity.h"

namespace ermcsi {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool is_er_mcsi_generalized(ControllerKind k) {
  return k == ControllerKind::kType1 || k == ControllerKind::kType2 ||
         k == ControllerKind::kGeneralized;
}
}  // namespace

Expected<Aggregation> parse_aggregation(const std::string& text, const std::string& field) {
  if (text == "mean") return Aggregation::kMean;
  if (text == "worst") return Aggregation::kWorst;
  return invalid_input(
      fmt::format("{}: value '{}' is not one of the allowed values mean, worst", field, text));
}
std::string to_string(Aggregation a) { return a == Aggregation::kWorst ? "worst" : "mean"; }

std::string TuningScenario::label() const {
  return duration ? fmt::format("{} ({} s)", scenario, format_number(*duration)) : scenario;
}

Expected<IaeForm> parse_iae_form(const std::string& text, const std::string& field) {
  if (text == "sum") return IaeForm::kSum;
  if (text == "mean_joint_ratio") return IaeForm::kMeanJointRatio;
  return invalid_input(fmt::format(
      "{}: value '{}' is not one of the allowed values sum, mean_joint_ratio", field, text));
}
std::string to_string(IaeForm f) { return f == IaeForm::kSum ? "sum" : "mean_joint_ratio"; }

Status CostWeights::Validate(int dof) const {
  ERMCSI_RETURN_IF_ERROR(require_in_range("cost.iae", iae, 0.0, 1e6));
  if (!joint_weights.empty()) {
    if (static_cast<int>(joint_weights.size()) != dof)
      return invalid_input(fmt::format("cost.joint_weights: {} values, but the robot has {} joints",
                                       joint_weights.size(), dof));
    double total = 0;
    for (std::size_t j = 0; j < joint_weights.size(); ++j) {
      ERMCSI_RETURN_IF_ERROR(require_in_range(fmt::format("cost.joint_weights[{}]", j + 1),
                                              joint_weights[j], 0.0, 1e6));
      total += joint_weights[j];
    }
    if (total <= 0.0) return invalid_input("cost.joint_weights: every weight is 0");
  }
  ERMCSI_RETURN_IF_ERROR(require_in_range("cost.sink", sink, 0.0, 1e6));
  ERMCSI_RETURN_IF_ERROR(require_in_range("cost.windup", windup, 0.0, 1e6));
  ERMCSI_RETURN_IF_ERROR(require_in_range("cost.effort", effort, 0.0, 1e6));
  ERMCSI_RETURN_IF_ERROR(require_greater("cost.sink_floor", sink_floor, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("cost.windup_floor", windup_floor, 0.0));
  if (iae + sink + windup + effort <= 0.0)
    return invalid_input("cost: every weight is 0 (set at least one of iae, sink, windup, effort)");
  return Status::Ok();
}

namespace {
/// kp1..kpm, ki1..kim, kd1..kdm.
std::vector<std::string> pid_parameter_names(int dof) {
  std::vector<std::string> names;
  for (const char* gain : {"kp", "ki", "kd"})
    for (int j = 1; j <= dof; ++j) names.push_back(fmt::format("{}{}", gain, j));
  return names;
}
}  // namespace

std::vector<std::string> parameter_names(ControllerKind kind, int dof) {
  switch (kind) {
    case ControllerKind::kType1: return {"alpha", "beta", "eps", "eps0", "d"};
    case ControllerKind::kType2: return {"alpha", "beta", "eps", "eps0", "gamma", "tau", "d"};
    case ControllerKind::kGeneralized: return {"eps0", "d"};
    case ControllerKind::kErMcsi:
    case ControllerKind::kMcs: return {"alpha", "beta", "d"};
    case ControllerKind::kPid: return pid_parameter_names(dof);
    case ControllerKind::kMrac:  // not tunable here (TuningProblem::Validate refuses it)
    case ControllerKind::kOff: return {};
  }
  return {};
}

namespace {
/// Joint of "kp2", "kd12" etc. for `prefix`: the 1-based number N in [1, limits::kMaxDof]
/// (decimal, no leading zero) → 0-based, or −1.
int pid_joint(const std::string& name, const char* prefix) {
  const std::string p = prefix;
  if (name.size() <= p.size() || name.size() > p.size() + 2 || name.compare(0, p.size(), p) != 0)
    return -1;
  const std::string digits = name.substr(p.size());
  if (digits.front() == '0' ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  const int n = std::stoi(digits);
  return n <= limits::kMaxDof ? n - 1 : -1;
}

/// The joint a PID parameter name addresses (any of kp, ki, kd), or −1.
int pid_parameter_joint(const std::string& name) {
  for (const char* prefix : {"kp", "ki", "kd"})
    if (const int j = pid_joint(name, prefix); j >= 0) return j;
  return -1;
}

/// Today's per-gain box [lower, upper] widened to hold [start/10, 10 start] (log scale).
ParameterSpec pid_gain_spec(const std::string& name, double lower, double upper, double start) {
  if (start > 0) {
    lower = std::min(lower, start / 10.0);
    upper = std::max(upper, start * 10.0);
  }
  return ParameterSpec{name, lower, upper, start, ParameterScale::kLog};
}

std::string join(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}
}  // namespace

Status apply_parameter(ControllerSpec* spec, const std::string& name, double value) {
  FilterParameters& f = spec->filters;
  if (name == "alpha") f.alpha = value;
  else if (name == "beta") f.beta = value;
  else if (name == "eps") f.eps = value;
  else if (name == "eps0") f.eps0 = value;
  else if (name == "gamma") f.gamma = value;
  else if (name == "tau") f.tau = value;
  else if (name == "d") spec->d = value;
  else {
    for (auto [prefix, gains] : {std::pair<const char*, std::vector<double>*>{"kp", &spec->kp},
                                 {"ki", &spec->ki}, {"kd", &spec->kd}}) {
      const int j = pid_joint(name, prefix);
      if (j >= 0) {
        if (j >= static_cast<int>(gains->size()))
          return invalid_input(fmt::format("parameters: '{}' names joint {} of a {}-joint PID",
                                           name, j + 1, gains->size()));
        (*gains)[static_cast<std::size_t>(j)] = value;
        return Status::Ok();
      }
    }
    return invalid_input(fmt::format("parameters: unknown parameter '{}'", name));
  }
  return Status::Ok();
}

Expected<ParameterSpec> default_parameter(ControllerKind kind, const std::string& name,
                                          const ControllerSpec& base) {
  const int pid_dof = static_cast<int>(base.kp.size());
  const auto names = parameter_names(kind, pid_dof);
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    if (kind == ControllerKind::kPid && pid_parameter_joint(name) >= 0)
      return invalid_input(fmt::format(
          "--params: parameter '{}' names joint {}, but the PID has {} joints (allowed: {})", name,
          pid_parameter_joint(name) + 1, pid_dof, join(names)));
    return invalid_input(fmt::format(
        "--params: unknown parameter '{}' for controller {} (allowed: {})", name, to_string(kind),
        join(names)));
  }
  const FilterParameters& f = base.filters;
  using S = ParameterScale;
  // Bounds: α, β over the decades the paper calls tunable (IV-E(5)) around 1e7/1e9; γ below
  // t_s/10 = 0.03 s and beyond; d, τ in the paper's 0.5-2.0 (d > 0.5 strictly, section IV-C).
  if (name == "alpha") return ParameterSpec{name, 1e3, 1e9, f.alpha, S::kLog};
  if (name == "beta") return ParameterSpec{name, 1e5, 1e11, f.beta, S::kLog};
  if (name == "eps") return ParameterSpec{name, 1e-3, 10.0, f.eps, S::kLog};
  if (name == "eps0") return ParameterSpec{name, 1e-3, 10.0, f.eps0, S::kLog};
  if (name == "gamma") return ParameterSpec{name, 1e-3, 0.1, f.gamma, S::kLog};
  if (name == "tau") return ParameterSpec{name, 0.5, 2.0, f.tau, S::kLinear};
  if (name == "d") return ParameterSpec{name, 0.55, 2.0, base.d, S::kLinear};
  const auto gain = [&](const std::vector<double>& g, int j) {
    return j < static_cast<int>(g.size()) ? g[static_cast<std::size_t>(j)] : 1.0;
  };
  // PID gains, N m/rad, N m/(rad s), N m s/rad: the paper arm's decades, widened for a robot.
  if (int j = pid_joint(name, "kp"); j >= 0) return pid_gain_spec(name, 1, 1e5, gain(base.kp, j));
  if (int j = pid_joint(name, "ki"); j >= 0) return pid_gain_spec(name, 1, 1e6, gain(base.ki, j));
  if (int j = pid_joint(name, "kd"); j >= 0)
    return pid_gain_spec(name, 0.01, 1e4, gain(base.kd, j));
  return invalid_input("--params: unknown parameter '" + name + "'");
}

StabilityVerdict check_stability(const ControllerSpec& spec, bool waive_osp) {
  StabilityVerdict v;
  if (spec.kind == ControllerKind::kPid) {
    v.applicable = false;
    v.ok = true;
    v.reason = "PID: no adaptive law, no passivity condition";
    return v;
  }
  if (!(spec.d > 0.5)) {
    v.reason = fmt::format("d = {} violates d > 0.5 (Q positive definite, section IV-C)",
                           format_number(spec.d));
    return v;
  }
  const FilterParameters& f = spec.filters;
  TransferFunction gp, kf;
  if (is_er_mcsi_generalized(spec.kind)) {
    if (!(f.eps0 > 0)) {
      v.reason = fmt::format("eps0 = {} violates eps0 > 0 (eq. (19))", format_number(f.eps0));
      return v;
    }
    if (spec.kind != ControllerKind::kGeneralized && !(f.eps > 0)) {
      v.reason = fmt::format("eps = {} violates eps > 0 (eq. (21))", format_number(f.eps));
      return v;
    }
    if (spec.kind == ControllerKind::kGeneralized) {
      if (!spec.g_p || !spec.g_f) {
        v.reason = "generalized controller without G_P/G_F";
        return v;
      }
      gp = *spec.g_p;
      kf = kf_path(*spec.g_f, f.eps0);
    } else {
      auto pair = paper_filter_pair(
          spec.kind == ControllerKind::kType1 ? FilterType::kType1 : FilterType::kType2, f);
      if (!pair) {
        v.reason = pair.message();
        return v;
      }
      gp = pair->G_P;
      kf = kf_path(pair->G_F, f.eps0);
    }
  } else {
    // Standard Er-MCSI and MCS use the PI law β + α/q (Remark 1): a pole at 0 and ρ* = 0, so
    // the Proposition's OSP condition cannot hold; there is no x_FE path.
    auto pair = paper_filter_pair(FilterType::kPi, f);
    if (!pair) {
      v.reason = pair.message();
      return v;
    }
    gp = pair->G_P;
  }
  auto gv = check_filter(gp);
  if (!gv) {
    v.reason = gv.message();
    return v;
  }
  v.gp_osp = gv->osp;
  v.gp_rho = gv->output_index.value;
  // Relative degree >= 2 (type 2's G_P) makes Re[1/G(jω)] → −∞: never OSP for any parameters.
  v.gp_structurally_impossible =
      static_cast<int>(gp.den.size()) - static_cast<int>(gp.num.size()) >= 2 ||
      !is_er_mcsi_generalized(spec.kind);
  if (is_er_mcsi_generalized(spec.kind)) {
    auto kv = check_filter(kf);
    if (!kv) {
      v.reason = kv.message();
      return v;
    }
    v.kf_path_osp = kv->osp;
    v.kf_path_rho = kv->output_index.value;
  } else {
    v.kf_path_osp = false;
  }
  // The x_FE path condition is never waived: type 1 and type 2 share it and it can hold.
  if (is_er_mcsi_generalized(spec.kind) && !v.kf_path_osp) {
    v.reason = fmt::format("(1/(q+eps0)) G_F is not OSP (rho* = {:.6g}; eq. (19))", v.kf_path_rho);
    return v;
  }
  if (!v.gp_osp) {
    if (!waive_osp) {
      v.reason = fmt::format("G_P is not OSP (rho* = {:.6g}; eq. (18)){}", v.gp_rho,
                             v.gp_structurally_impossible ? ", for any parameter values" : "");
      return v;
    }
    v.waived = true;
  }
  v.ok = true;
  v.reason = v.waived ? "OSP of G_P waived (--waive-osp); other conditions hold"
                      : "all conditions hold (d > 0.5, eps, eps0 > 0, G_P and G_F path OSP)";
  return v;
}

Status TuningProblem::Validate() const {
  if (controller == ControllerKind::kOff)
    return invalid_input("controller: 'off' has nothing to tune");
  if (controller == ControllerKind::kGeneralized)
    return invalid_input("controller: 'generalized' cannot be tuned here (use type1, type2, "
                         "ermcsi, mcs or pid)");
  if (controller == ControllerKind::kMrac)
    return invalid_input("controller: 'mrac' cannot be tuned here (its a-priori gains come from "
                         "the robot model; set mrac.alpha, mrac.beta by hand)");
  if (base.kind != controller)
    return invalid_input("controller: the base specification is of another kind");
  const int dof = robot ? robot->dof() : 2;
  ERMCSI_RETURN_IF_ERROR(base.Validate(dof));
  const int design_dof = fixed_design ? fixed_design->model.dof : design.model.dof;
  if (robot && design_dof != dof)
    return invalid_input(fmt::format("design.dof: {} joints, but the robot '{}' has {}",
                                     design_dof, robot->name(), dof));
  if (fixed_design)
    for (const auto& p : parameters)
      if (p.name == "d")
        return invalid_input("d: not free with a design file (its C_E fixes d); drop it from "
                             "the parameters");
  auto space = ParameterSpace::make(parameters);
  if (!space) return space.error();
  const auto names = parameter_names(controller, dof);
  for (const auto& p : parameters)
    if (std::find(names.begin(), names.end(), p.name) == names.end())
      return default_parameter(controller, p.name, base).error();
  for (const auto& p : parameters) {
    if (p.name == "d" && !(p.lower > 0.5))
      return invalid_input(fmt::format(
          "d.lower: value {} is outside the allowed range (0.5, inf) (Q positive definite)",
          format_number(p.lower)));
    if ((p.name == "eps" || p.name == "eps0" || p.name == "alpha" || p.name == "beta" ||
         p.name == "gamma" || p.name == "tau") &&
        !(p.lower > 0))
      return invalid_input(fmt::format("{}.lower: value {} is outside the allowed range (0, inf)",
                                       p.name, format_number(p.lower)));
  }
  if (scenarios.empty()) return invalid_input("scenarios: the scenario set is empty");
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const auto& ts = scenarios[s];
    const std::string f = fmt::format("scenarios[{}]", s + 1);
    auto sc = robot ? builtin_robot_scenario(ts.scenario, *robot, f + ".name")
                    : builtin_scenario(ts.scenario, f + ".name");
    if (!sc) return sc.error();
    if (ts.duration)
      ERMCSI_RETURN_IF_ERROR(require_in_range(f + ".duration", *ts.duration, 0.0, 1e4, true));
    ERMCSI_RETURN_IF_ERROR(require_in_range(f + ".weight", ts.weight, 0.0, 1e6, true));
    for (std::size_t v = 0; v < ts.variants.size(); ++v) {
      const auto& var = ts.variants[v];
      const std::string g = fmt::format("{}.variants[{}]", f, v + 1);
      if (var.payload) ERMCSI_RETURN_IF_ERROR(require_in_range(g + ".payload", *var.payload, 0.0, 100.0));
      if (var.torque_scale)
        ERMCSI_RETURN_IF_ERROR(require_in_range(g + ".torque_scale", *var.torque_scale, 0.0, 10.0, true));
    }
  }
  ERMCSI_RETURN_IF_ERROR(weights.Validate(dof));
  std::vector<std::string> scenario_names;
  for (const auto& ts : scenarios) scenario_names.push_back(ts.scenario);
  for (std::size_t r = 0; r < requirements.size(); ++r)
    ERMCSI_RETURN_IF_ERROR(
        requirements[r].Validate(dof, scenario_names, fmt::format("requirements[{}]", r + 1)));
  ERMCSI_RETURN_IF_ERROR(require_in_range("residual_interval", residual_interval, 0.0, 1.0, true));
  ERMCSI_RETURN_IF_ERROR(require_in_range("max_steps_factor", max_steps_factor, 1.5, 1e4));
  ERMCSI_RETURN_IF_ERROR(require_in_range("max_sim_seconds", max_sim_seconds, 0.0, kInf, false, true));
  ERMCSI_RETURN_IF_ERROR(sim.Validate());
  return Status::Ok();
}

TuningProblem TuningProblem::paper_default(ControllerKind kind) {
  TuningProblem p;
  p.controller = kind;
  p.base = ControllerSpec::paper(kind);
  std::vector<std::string> free;
  switch (kind) {
    case ControllerKind::kType1: free = {"alpha", "beta", "d"}; break;
    case ControllerKind::kType2: free = {"alpha", "beta", "gamma", "d"}; break;
    case ControllerKind::kPid: free = parameter_names(kind); break;
    default: free = {"alpha", "beta", "d"}; break;
  }
  for (const auto& n : free) p.parameters.push_back(*default_parameter(kind, n, p.base));
  // Full length: the paper's claims, the sink and the held-out runs are all over 20 s, and
  // the adaptation keeps changing the error after the first periods.
  TuningScenario normal{"paper-normal", std::nullopt, {}, Aggregation::kMean, 1.0};
  normal.variants = {ScenarioVariant{"nominal", std::nullopt, std::nullopt, std::nullopt},
                     ScenarioVariant{"payload 1.5 kg", 1.5, std::nullopt, std::nullopt}};
  p.scenarios = {normal,
                 TuningScenario{"paper-strict", std::nullopt, {}, Aggregation::kMean, 1.0},
                 TuningScenario{"paper-strict-slow", std::nullopt, {}, Aggregation::kMean, 1.0}};
  return p;
}

Expected<Scenario> build_variant_scenario(const TuningScenario& ts, const ScenarioVariant* variant,
                                          const RobotModel* robot) {
  auto sc = robot ? builtin_robot_scenario(ts.scenario, *robot, "scenario")
                  : builtin_scenario(ts.scenario, "scenario");
  if (!sc) return sc.error();
  Scenario s = *sc;
  if (ts.duration) s.duration = *ts.duration;
  if (variant) {
    if (variant->payload) s.payload = *variant->payload;
    if (variant->torque_scale)
      for (double& u : s.torque_limits) u *= *variant->torque_scale;
    if (variant->noise_seed) s.noise.seed = *variant->noise_seed;
    s.name += " [" + variant->name + "]";
  }
  ERMCSI_RETURN_IF_ERROR(robot ? s.ValidateExperiment(robot->dof()) : s.Validate());
  return s;
}

Expected<SimulationResult> TuningObjective::simulate_on(const Scenario& scenario,
                                                        const ControllerSpec& spec,
                                                        const SimulatorOptions& options) const {
  Expected<SimulationResult> run = Error{};
  if (!problem_.robot) {
    run = simulate_paper(scenario, spec, options);
  } else {
    Expected<DesignResult> design = Error{};
    if (problem_.fixed_design) {
      design = *problem_.fixed_design;
    } else {
      DesignOptions d = problem_.design;
      d.d = {compensator_d(spec)};
      design = synthesize(d);
    }
    if (!design) return design.error();
    run = simulate(ClosedLoopSpec{*problem_.robot, std::move(*design), spec, scenario}, options);
  }
  if (!run) return run.error();
  ERMCSI_RETURN_IF_ERROR(run->outcome());
  return run;
}

bool VariantOutcome::requirements_met() const {
  return std::all_of(checks.begin(), checks.end(), [](const RequirementCheck& c) { return c.met(); });
}

namespace {
/// The IAE term of the variant cost (IaeForm).
double iae_term(const CostWeights& w, const Metrics& m, const Metrics& ref) {
  const std::size_t n = m.iae.size();
  double s = 0;
  if (w.iae_form == IaeForm::kMeanJointRatio) {
    for (std::size_t i = 0; i < n; ++i) s += m.iae[i] / std::max(ref.iae[i], 1e-300);
    return s / static_cast<double>(n);
  }
  double sr = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double wi = w.joint_weights.empty() ? 1.0 : w.joint_weights[i];
    s += wi * m.iae[i];
    sr += wi * ref.iae[i];
  }
  return s / std::max(sr, 1e-300);
}
}  // namespace

double TuningObjective::variant_cost(const Metrics& m, const Metrics& ref) const {
  const CostWeights& w = problem_.weights;
  double c = 0;
  if (w.iae > 0) c += w.iae * iae_term(w, m, ref);
  if (w.sink > 0) c += w.sink * m.max_sink_theta1 / std::max(ref.max_sink_theta1, w.sink_floor);
  if (w.windup > 0)
    c += w.windup * std::abs(m.kf_norm_slope_last_third) /
         std::max(std::abs(ref.kf_norm_slope_last_third), w.windup_floor);
  if (w.effort > 0) {
    double e = 0, er = 0;
    for (std::size_t i = 0; i < m.control_effort.size(); ++i) {
      e += m.control_effort[i];
      er += ref.control_effort[i];
    }
    c += w.effort * e / std::max(er, 1e-300);
  }
  return c;
}

Expected<std::vector<std::vector<StepEnvelope>>> TuningObjective::step_envelopes(
    const SimulationResult& run, const Scenario& scenario) const {
  std::vector<std::vector<StepEnvelope>> out(problem_.requirements.size());
  for (std::size_t r = 0; r < problem_.requirements.size(); ++r) {
    const Requirement& req = problem_.requirements[r];
    if (!requirement_needs_steps(req.kind)) continue;
    StepInfoOptions o;
    o.settling_band = req.settling_band;
    auto joints = trajectory_step_response(run.trajectory, scenario.reference, o);
    if (!joints) return joints.error();
    for (const JointStepResponse& j : *joints) {
      StepEnvelope e;
      e.overshoot_percent = j.summary.max_overshoot_percent;
      // A step that never settles counts as settling over its whole window.
      double longest = 0;
      for (const auto& s : j.steps) longest = std::max(longest, s.step.end_time - s.step.start_time);
      e.settling_time = j.summary.settled == j.summary.steps && j.summary.max_settling_time
                            ? *j.summary.max_settling_time
                            : longest;
      out[r].push_back(e);
    }
  }
  return out;
}

Expected<std::vector<RequirementCheck>> TuningObjective::check_requirements(
    int task, const SimulationResult& run) const {
  const Task& t = tasks_[static_cast<std::size_t>(task)];
  std::vector<std::vector<StepEnvelope>> steps;
  if (needs_steps_) {
    auto e = step_envelopes(run, t.sim_scenario);
    if (!e) return e.error();
    steps = std::move(*e);
  }
  std::vector<RequirementCheck> out;
  const std::string& name = problem_.scenarios[static_cast<std::size_t>(t.scenario)].scenario;
  for (std::size_t r = 0; r < problem_.requirements.size(); ++r) {
    const Requirement& req = problem_.requirements[r];
    if (!req.scenario.empty() && req.scenario != name) continue;
    const bool s = requirement_needs_steps(req.kind);
    auto c = check_requirement(req, run.metrics, t.reference, s ? &steps[r] : nullptr,
                               s ? &t.reference_steps_info[r] : nullptr);
    out.insert(out.end(), c.begin(), c.end());
  }
  return out;
}

double TuningObjective::aggregate(const std::vector<double>& variant_costs) const {
  double num = 0, den = 0;
  for (std::size_t s = 0; s < problem_.scenarios.size(); ++s) {
    const auto& ts = problem_.scenarios[s];
    double agg = ts.aggregation == Aggregation::kWorst ? -kInf : 0.0;
    int count = 0;
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      if (tasks_[t].scenario != static_cast<int>(s)) continue;
      const double c = variant_costs[t];
      if (!std::isfinite(c)) return kInf;
      agg = ts.aggregation == Aggregation::kWorst ? std::max(agg, c) : agg + c;
      ++count;
    }
    if (ts.aggregation == Aggregation::kMean) agg /= std::max(1, count);
    num += ts.weight * agg;
    den += ts.weight;
  }
  return num / den;
}


Expected<std::shared_ptr<TuningObjective>> TuningObjective::create(const TuningProblem& problem,
                                                                   int threads) {
  ThreadPool pool(threads);
  return create(problem, pool);
}

Expected<std::shared_ptr<TuningObjective>> TuningObjective::create(const TuningProblem& problem,
                                                                   ThreadPool& pool) {
  ERMCSI_RETURN_IF_ERROR(problem.Validate());
  auto obj = std::shared_ptr<TuningObjective>(new TuningObjective());
  obj->problem_ = problem;
  obj->space_ = *ParameterSpace::make(problem.parameters);
  obj->sim_ = problem.sim;
  obj->sim_.check_convergence = false;
  obj->sim_.residual_interval = problem.residual_interval;
  obj->sim_.max_wall_seconds = problem.max_sim_seconds;
  for (const auto& r : problem.requirements) obj->needs_steps_ |= requirement_needs_steps(r.kind);
  // Step-response requirements are read off the 1 ms trajectory, so only then is it recorded.
  obj->sim_.record_trajectory = obj->needs_steps_;
  const RobotModel* robot = problem.robot ? &*problem.robot : nullptr;
  for (std::size_t s = 0; s < problem.scenarios.size(); ++s) {
    const auto& ts = problem.scenarios[s];
    if (ts.variants.empty()) {
      auto sc = build_variant_scenario(ts, nullptr, robot);
      if (!sc) return sc.error();
      obj->tasks_.push_back({static_cast<int>(s), "nominal", *sc, {}});
    }
    for (const auto& v : ts.variants) {
      auto sc = build_variant_scenario(ts, &v, robot);
      if (!sc) return sc.error();
      obj->tasks_.push_back({static_cast<int>(s), v.name, *sc, {}});
    }
  }
  // The reference runs: the normalisers of every variant cost and the bounds of the relative
  // requirements (one yardstick for every controller tuned against this reference).
  const ControllerSpec ref = ControllerSpec::paper(problem.reference_controller);
  std::vector<Expected<SimulationResult>> runs(obj->tasks_.size(), Error{});
  pool.run(static_cast<int>(runs.size()), [&](int k) {
    runs[static_cast<std::size_t>(k)] = obj->simulate_on(
        obj->tasks_[static_cast<std::size_t>(k)].sim_scenario, ref, obj->sim_options(0));
  });
  double total_weight = 0;
  for (const auto& ts : problem.scenarios) total_weight += ts.weight;
  for (std::size_t t = 0; t < obj->tasks_.size(); ++t) {
    auto& task = obj->tasks_[t];
    if (!runs[t])
      return numerical_failure(fmt::format(
          "reference controller {} at the paper's parameters failed on {}: {}",
          to_string(problem.reference_controller), task.sim_scenario.name, runs[t].message()));
    task.reference = runs[t]->metrics;
    auto steps = obj->step_envelopes(*runs[t], task.sim_scenario);
    if (!steps) return steps.error();
    task.reference_steps_info = std::move(*steps);
    task.reference_steps = runs[t]->solver.steps;
    task.reference_rhs = runs[t]->solver.rhs_evaluations;
    const auto& ts = problem.scenarios[static_cast<std::size_t>(task.scenario)];
    int variants = std::max<int>(1, static_cast<int>(ts.variants.size()));
    const double w = ts.weight / total_weight / variants * problem.weights.iae /
                     static_cast<double>(task.reference.ise.size());
    for (double ise : task.reference.ise)
      obj->residual_scale_.push_back(std::sqrt(problem.residual_interval * w / std::max(ise, 1e-300)));
  }
  obj->task_order_.resize(obj->tasks_.size());
  for (std::size_t t = 0; t < obj->tasks_.size(); ++t) obj->task_order_[t] = static_cast<int>(t);
  std::stable_sort(obj->task_order_.begin(), obj->task_order_.end(), [&](int a, int b) {
    return obj->tasks_[static_cast<std::size_t>(a)].reference_rhs >
           obj->tasks_[static_cast<std::size_t>(b)].reference_rhs;
  });
  return obj;
}

SimulatorOptions TuningObjective::sim_options(long reference_steps) const {
  SimulatorOptions o = sim_;
  if (reference_steps > 0)
    o.max_steps = std::max(1000L, static_cast<long>(std::ceil(problem_.max_steps_factor *
                                                               static_cast<double>(reference_steps))));
  return o;
}

ControllerSpec TuningObjective::spec_for(const std::vector<double>& x) const {
  ControllerSpec spec = problem_.base;
  for (int i = 0; i < space_.size(); ++i)
    (void)apply_parameter(&spec, space_.specs()[static_cast<std::size_t>(i)].name,
                          x[static_cast<std::size_t>(i)]);
  return spec;
}

std::string TuningObjective::precheck(const std::vector<double>& x) const {
  const ControllerSpec spec = spec_for(x);
  const Status st = spec.Validate(problem_.robot ? problem_.robot->dof()
                                                 : tasks_.front().sim_scenario.dof());
  if (!st.ok()) return st.message();
  const StabilityVerdict v = check_stability(spec, problem_.waive_osp);
  return v.ok ? std::string() : v.reason;
}

TaskOutcome TuningObjective::evaluate_task(const std::vector<double>& x, int task) const {
  const Task& t = tasks_[static_cast<std::size_t>(task)];
  auto run = simulate_on(t.sim_scenario, spec_for(x), sim_options(t.reference_steps));
  if (!run) return TaskOutcome{false, run.message(), {}, {}, 0.0, {}};
  TaskOutcome out;
  const Metrics& m = run->metrics;
  auto checked = check_requirements(task, *run);
  if (!checked) return TaskOutcome{false, checked.message(), {}, {}, 0.0, {}};
  const std::vector<RequirementCheck>& checks = *checked;
  out.violation = total_violation(checks);
  for (const auto& c : checks)
    if (!c.met()) {
      out.violated = fmt::format("{} violated on {}{}: {:.4g} > {:.4g}", c.requirement,
                                 t.sim_scenario.name,
                                 c.joint ? fmt::format(" (joint {})", c.joint) : std::string(),
                                 c.value, c.bound);
      break;
    }
  out.values = {variant_cost(m, t.reference), m.max_sink_theta1};
  for (double v : m.iae) out.values.push_back(v);
  const std::size_t joints = m.iae.size();
  const std::size_t per_joint = joints ? run->residuals.size() / joints : 0;
  out.residuals.resize(run->residuals.size());
  for (std::size_t i = 0; i < joints; ++i)
    for (std::size_t k = 0; k < per_joint; ++k)
      out.residuals[i * per_joint + k] =
          run->residuals[i * per_joint + k] *
          residual_scale_[static_cast<std::size_t>(task) * joints + i];
  return out;
}

Evaluation TuningObjective::combine(const std::vector<double>&,
                                    const std::vector<TaskOutcome>& tasks) const {
  std::vector<double> costs;
  Evaluation e;
  for (const auto& t : tasks) {
    costs.push_back(t.values.empty() ? kInf : t.values[0]);
    e.residuals.insert(e.residuals.end(), t.residuals.begin(), t.residuals.end());
    e.violation += t.violation;
    if (e.reason.empty() && !t.violated.empty()) e.reason = t.violated;
  }
  e.cost = aggregate(costs);
  if (!std::isfinite(e.cost)) {
    e.status = EvalStatus::kInfeasible;
    e.reason = "non-finite cost";
    e.violation = 0.0;
  } else if (e.violation > 0.0) {
    e.status = EvalStatus::kInfeasible;  // a requirement is a constraint, not a penalty
  }
  return e;
}

std::vector<VariantOutcome> TuningObjective::evaluate_spec(const ControllerSpec& spec, int threads,
                                                           double* cost) const {
  ThreadPool pool(threads);
  return evaluate_spec(spec, pool, cost);
}

std::vector<VariantOutcome> TuningObjective::evaluate_spec(const ControllerSpec& spec,
                                                           ThreadPool& pool, double* cost) const {
  std::vector<VariantOutcome> out(tasks_.size());
  pool.run(static_cast<int>(tasks_.size()), [&](int i) {
    const Task& t = tasks_[static_cast<std::size_t>(i)];
    VariantOutcome& o = out[static_cast<std::size_t>(i)];
    o.scenario = problem_.scenarios[static_cast<std::size_t>(t.scenario)].label();
    o.variant = t.variant;
    auto run = simulate_on(t.sim_scenario, spec, sim_options(t.reference_steps));
    if (!run) {
      o.failure = run.message();
      o.cost = kInf;
      return;
    }
    auto checks = check_requirements(i, *run);
    if (!checks) {
      o.failure = checks.message();
      o.cost = kInf;
      return;
    }
    o.ok = true;
    o.metrics = run->metrics;
    o.cost = variant_cost(run->metrics, t.reference);
    o.checks = std::move(*checks);
  }, task_order_);
  if (cost) {
    std::vector<double> costs;
    for (const auto& o : out) costs.push_back(o.cost);
    *cost = aggregate(costs);
  }
  return out;
}

}  // namespace ermcsi
