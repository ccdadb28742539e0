#include "ermcsi/config/tuning_config.h"

#include <fmt/format.h>

#include <algorithm>

#include "controller_keys.h"
#include "ermcsi/config/toml_reader.h"
#include "ermcsi/tune/pid_defaults.h"
#include "ermcsi/tune/thread_pool.h"

namespace ermcsi {

TuningProblem default_problem_for(ControllerKind kind) { return TuningProblem::paper_default(kind); }

TuningProblem default_problem_for(ControllerKind kind, const TuningProblem& context) {
  TuningProblem p = default_problem_for(kind);
  p.scenarios = context.scenarios;
  p.weights = context.weights;
  p.reference_controller = context.reference_controller;
  p.sim = context.sim;
  p.residual_interval = context.residual_interval;
  p.max_steps_factor = context.max_steps_factor;
  p.max_sim_seconds = context.max_sim_seconds;
  p.waive_osp = context.waive_osp;
  p.robot = context.robot;
  p.design = context.design;
  p.fixed_design = context.fixed_design;
  if (kind == ControllerKind::kPid && p.robot) set_pid_defaults(&p);
  if (p.fixed_design)
    p.parameters.erase(std::remove_if(p.parameters.begin(), p.parameters.end(),
                                      [](const ParameterSpec& s) { return s.name == "d"; }),
                       p.parameters.end());
  return p;
}

TuningConfig default_tuning_config() {
  TuningConfig c;
  c.problem = TuningProblem::paper_default(ControllerKind::kType1);
  c.run.optimizer.max_evals = 100;
  c.run.optimizer.threads = ThreadPool::hardware_threads();
  return c;
}

namespace {

Status read_base(const TableReader& t, ControllerSpec* spec) {
  ERMCSI_RETURN_IF_ERROR(read_filter_keys(t, spec));
  ERMCSI_RETURN_IF_ERROR(t.get_number_or_list("kp", &spec->kp));
  ERMCSI_RETURN_IF_ERROR(t.get_number_or_list("ki", &spec->ki));
  ERMCSI_RETURN_IF_ERROR(t.get_number_or_list("kd", &spec->kd));
  return Status::Ok();
}

Status read_optimizer(const TableReader& t, OptimizerOptions* o) {
  std::string s;
  if (t.has("global")) {
    ERMCSI_RETURN_IF_ERROR(t.get_string("global", &s));
    auto a = parse_global_algorithm(s, t.field("global"));
    if (!a) return a.error();
    o->global = *a;
  }
  if (t.has("local")) {
    ERMCSI_RETURN_IF_ERROR(t.get_string("local", &s));
    auto a = parse_local_algorithm(s, t.field("local"));
    if (!a) return a.error();
    o->local = *a;
  }
  if (t.has("refine")) {
    ERMCSI_RETURN_IF_ERROR(t.get_string("refine", &s));
    auto a = parse_refine_method(s, t.field("refine"));
    if (!a) return a.error();
    o->refine = *a;
  }
  long long n = o->max_evals;
  ERMCSI_RETURN_IF_ERROR(t.get_int("max_evals", &n));
  o->max_evals = static_cast<long>(n);
  ERMCSI_RETURN_IF_ERROR(t.get_number("global_fraction", &o->global_fraction));
  ERMCSI_RETURN_IF_ERROR(t.get_number("local_fraction", &o->local_fraction));
  ERMCSI_RETURN_IF_ERROR(t.get_number("max_time", &o->max_time));
  long long seed = static_cast<long long>(o->seed);
  ERMCSI_RETURN_IF_ERROR(t.get_int("seed", &seed));
  if (seed < 0) return t.error_at("seed", fmt::format("value {} is outside the allowed range [0, 2^63)", seed));
  o->seed = static_cast<unsigned long>(seed);
  ERMCSI_RETURN_IF_ERROR(t.get_int("threads", &o->threads));
  ERMCSI_RETURN_IF_ERROR(t.get_number("local_xtol", &o->local_xtol));
  ERMCSI_RETURN_IF_ERROR(t.get_number("local_initial_step", &o->local_initial_step));
  ERMCSI_RETURN_IF_ERROR(t.get_number("refine_step", &o->refine_step));
  ERMCSI_RETURN_IF_ERROR(t.get_int("refine_max_iterations", &o->refine_max_iterations));
  return Status::Ok();
}

Status read_scenario(const TableReader& t, TuningScenario* ts) {
  ERMCSI_RETURN_IF_ERROR(t.get_string("name", &ts->scenario));
  std::optional<double> duration;
  ERMCSI_RETURN_IF_ERROR(t.get_number("duration", &duration));
  ts->duration = duration;
  if (t.has("aggregation")) {
    std::string s;
    ERMCSI_RETURN_IF_ERROR(t.get_string("aggregation", &s));
    auto a = parse_aggregation(s, t.field("aggregation"));
    if (!a) return a.error();
    ts->aggregation = *a;
  }
  ERMCSI_RETURN_IF_ERROR(t.get_number("weight", &ts->weight));
  std::vector<TableReader> variants;
  ERMCSI_RETURN_IF_ERROR(t.get_table_array("variant", &variants));
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const TableReader& v = variants[i];
    ScenarioVariant sv;
    sv.name = fmt::format("variant {}", i + 1);
    ERMCSI_RETURN_IF_ERROR(v.get_string("name", &sv.name));
    std::optional<double> payload, scale;
    ERMCSI_RETURN_IF_ERROR(v.get_number("payload", &payload));
    ERMCSI_RETURN_IF_ERROR(v.get_number("torque_scale", &scale));
    sv.payload = payload;
    sv.torque_scale = scale;
    if (v.has("noise_seed")) {
      long long seed = 0;
      ERMCSI_RETURN_IF_ERROR(v.get_int("noise_seed", &seed));
      if (seed < 0)
        return v.error_at("noise_seed", fmt::format("value {} is outside the allowed range [0, 2^63)", seed));
      sv.noise_seed = static_cast<std::uint64_t>(seed);
    }
    ts->variants.push_back(sv);
  }
  return Status::Ok();
}

/// One [[tune.requirement]]: kind, joint, bound (a number or "reference"), floor, slack,
/// settling_band, scenario.
Status read_requirement(const TableReader& t, Requirement* r) {
  std::string kind;
  ERMCSI_RETURN_IF_ERROR(t.get_string("kind", &kind));
  if (kind.empty()) return t.error_at("kind", "every [[tune.requirement]] needs a kind");
  auto k = parse_requirement_kind(kind, t.field("kind"));
  if (!k) return k.error();
  r->kind = *k;
  if (r->kind == RequirementKind::kSink) r->floor = 0.005;
  ERMCSI_RETURN_IF_ERROR(t.get_int("joint", &r->joint));
  if (t.has("bound")) {
    std::string word;
    if (t.get_string("bound", &word).ok()) {
      if (word != "reference")
        return t.error_at("bound", "value '" + word + "' is not a number in [0, inf) or 'reference'");
    } else {
      double b = 0;
      ERMCSI_RETURN_IF_ERROR(t.get_number("bound", &b));
      r->bound = b;
    }
  }
  ERMCSI_RETURN_IF_ERROR(t.get_number("floor", &r->floor));
  ERMCSI_RETURN_IF_ERROR(t.get_number("slack", &r->slack));
  ERMCSI_RETURN_IF_ERROR(t.get_number("settling_band", &r->settling_band));
  ERMCSI_RETURN_IF_ERROR(t.get_string("scenario", &r->scenario));
  return Status::Ok();
}

Status read_cost(const TableReader& t, CostWeights* w) {
  ERMCSI_RETURN_IF_ERROR(t.get_number("iae", &w->iae));
  if (t.has("iae_form")) {
    std::string s;
    ERMCSI_RETURN_IF_ERROR(t.get_string("iae_form", &s));
    auto f = parse_iae_form(s, t.field("iae_form"));
    if (!f) return f.error();
    w->iae_form = *f;
  }
  ERMCSI_RETURN_IF_ERROR(t.get_number_or_list("joint_weights", &w->joint_weights));
  ERMCSI_RETURN_IF_ERROR(t.get_number("sink", &w->sink));
  ERMCSI_RETURN_IF_ERROR(t.get_number("windup", &w->windup));
  ERMCSI_RETURN_IF_ERROR(t.get_number("effort", &w->effort));
  ERMCSI_RETURN_IF_ERROR(t.get_number("sink_floor", &w->sink_floor));
  ERMCSI_RETURN_IF_ERROR(t.get_number("windup_floor", &w->windup_floor));
  return Status::Ok();
}

/// A validation error of the loaded problem placed at its value in the file: the library's field
/// names ("requirements[2].joint", "scenarios[1].duration", "d.lower", "max_evals") are mapped
/// to the TOML keys under [tune] ("requirement[2].joint", "scenario[1].duration",
/// "parameter[k].lower", "optimizer.max_evals"); otherwise the error is prefixed by the file.
Error locate_tuning_error(const Error& e, const std::optional<TableReader>& tune,
                          const std::string& path, const std::vector<std::string>& params) {
  const Error unlocated = make_error(e.code, path + ": " + e.message);  // a file name
  if (!tune) return unlocated;
  std::string m = e.message;
  const auto swap_prefix = [&](const std::string& from, const std::string& to) {
    if (m.rfind(from, 0) == 0) m = to + m.substr(from.size());
  };
  swap_prefix("requirements[", "requirement[");
  swap_prefix("scenarios[", "scenario[");
  std::string named;  // a parameter is named by its name in the library's message: keep it
  for (std::size_t i = 0; i < params.size() && named.empty(); ++i)
    if (m.rfind(params[i] + ".", 0) == 0) {
      named = m.substr(0, m.find(':'));
      swap_prefix(params[i] + ".", fmt::format("parameter[{}].", i + 1));
    }
  for (const char* key : {"max_evals", "global_fraction", "local_fraction", "max_time", "threads",
                          "local_xtol", "local_initial_step", "refine_step",
                          "refine_max_iterations"})
    swap_prefix(std::string(key) + ":", std::string("optimizer.") + key + ":");
  const Error located = tune->locate(Error{e.code, m});
  if (located.message == m) return unlocated;
  return named.empty() ? located
                       : make_error(e.code, located.message + " (" + named + ")");
}

}  // namespace

Expected<TuningConfig> load_tuning_config(const std::string& path) {
  auto doc = TomlDocument::parse_file(path);
  if (!doc) return doc.error();
  TableReader root(*doc);
  std::optional<TableReader> tune;
  std::vector<std::string> param_names;  ///< of [[tune.parameter]], in file order
  ERMCSI_RETURN_IF_ERROR(root.get_table("tune", &tune));
  TuningConfig c = default_tuning_config();
  if (tune) {
    const TableReader& t = *tune;
    if (t.has("controller")) {
      std::string s;
      ERMCSI_RETURN_IF_ERROR(t.get_string("controller", &s));
      auto k = parse_controller_kind(s, t.field("controller"));
      if (!k) return k.error();
      const auto scenarios = c.problem.scenarios;
      c.problem = default_problem_for(*k);
      c.problem.scenarios = scenarios;
    }
    if (t.has("reference_controller")) {
      std::string s;
      ERMCSI_RETURN_IF_ERROR(t.get_string("reference_controller", &s));
      auto k = parse_controller_kind(s, t.field("reference_controller"));
      if (!k) return k.error();
      c.problem.reference_controller = *k;
    }
    ERMCSI_RETURN_IF_ERROR(t.get_bool("waive_osp", &c.problem.waive_osp));
    ERMCSI_RETURN_IF_ERROR(t.get_number("residual_interval", &c.problem.residual_interval));
    ERMCSI_RETURN_IF_ERROR(t.get_number("max_steps_factor", &c.problem.max_steps_factor));
    ERMCSI_RETURN_IF_ERROR(t.get_number("max_sim_seconds", &c.problem.max_sim_seconds));
    ERMCSI_RETURN_IF_ERROR(t.get_bool("pid_baseline", &c.run.pid_baseline));
    bool validation = true, steps = true;
    ERMCSI_RETURN_IF_ERROR(t.get_bool("validation", &validation));
    ERMCSI_RETURN_IF_ERROR(t.get_bool("step_responses", &steps));
    if (!validation) c.run.validation.clear();
    if (!steps) c.run.step_scenarios.clear();
    std::optional<TableReader> base;
    ERMCSI_RETURN_IF_ERROR(t.get_table("base", &base));
    if (base) {
      ERMCSI_RETURN_IF_ERROR(read_base(*base, &c.problem.base));
      // Starts default to the (new) base values.
      for (auto& p : c.problem.parameters) {
        auto d = default_parameter(c.problem.controller, p.name, c.problem.base);
        if (d) p.start = d->start;
      }
    }
    std::vector<TableReader> params;
    ERMCSI_RETURN_IF_ERROR(t.get_table_array("parameter", &params));
    for (const auto& p : params) {
      std::string name;
      if (p.get_string("name", &name).ok()) param_names.push_back(name);
    }
    if (!params.empty()) {
      c.problem.parameters.clear();
      for (const auto& p : params) {
        std::string name;
        ERMCSI_RETURN_IF_ERROR(p.get_string("name", &name));
        if (name.empty()) return p.error_at("name", "every [[tune.parameter]] needs a name");
        auto spec = default_parameter(c.problem.controller, name, c.problem.base);
        if (!spec) return p.error_at("name", spec.message());
        ERMCSI_RETURN_IF_ERROR(p.get_number("lower", &spec->lower));
        ERMCSI_RETURN_IF_ERROR(p.get_number("upper", &spec->upper));
        ERMCSI_RETURN_IF_ERROR(p.get_number("start", &spec->start));
        if (p.has("scale")) {
          std::string s;
          ERMCSI_RETURN_IF_ERROR(p.get_string("scale", &s));
          auto sc = parse_parameter_scale(s, p.field("scale"));
          if (!sc) return sc.error();
          spec->scale = *sc;
        }
        c.problem.parameters.push_back(*spec);
      }
    }
    std::vector<TableReader> scen;
    ERMCSI_RETURN_IF_ERROR(t.get_table_array("scenario", &scen));
    if (!scen.empty()) {
      c.problem.scenarios.clear();
      for (const auto& s : scen) {
        TuningScenario ts;
        ts.duration.reset();
        ERMCSI_RETURN_IF_ERROR(read_scenario(s, &ts));
        c.problem.scenarios.push_back(ts);
      }
    }
    std::optional<TableReader> cost, opt, sim;
    ERMCSI_RETURN_IF_ERROR(t.get_table("cost", &cost));
    if (cost) ERMCSI_RETURN_IF_ERROR(read_cost(*cost, &c.problem.weights));
    std::vector<TableReader> reqs;
    ERMCSI_RETURN_IF_ERROR(t.get_table_array("requirement", &reqs));
    if (t.has("requirement")) {
      c.problem.requirements.clear();
      for (const auto& rt : reqs) {
        Requirement r;
        ERMCSI_RETURN_IF_ERROR(read_requirement(rt, &r));
        c.problem.requirements.push_back(r);
      }
    }
    ERMCSI_RETURN_IF_ERROR(t.get_number("profile_step", &c.run.profile_step));
    ERMCSI_RETURN_IF_ERROR(t.get_number("profile_tolerance", &c.run.profile_tolerance));
    ERMCSI_RETURN_IF_ERROR(t.get_table("optimizer", &opt));
    if (opt) ERMCSI_RETURN_IF_ERROR(read_optimizer(*opt, &c.run.optimizer));
    ERMCSI_RETURN_IF_ERROR(t.get_table("simulator", &sim));
    if (sim) ERMCSI_RETURN_IF_ERROR(sim->get_number("rtol", &c.problem.sim.rtol));
  }
  ERMCSI_RETURN_IF_ERROR(root.finish());
  const Status st = c.problem.Validate();
  if (!st.ok()) return locate_tuning_error(st.error(), tune, path, param_names);
  const Status so = c.run.Validate();
  if (!so.ok()) return locate_tuning_error(so.error(), tune, path, param_names);
  return c;
}

}  // namespace ermcsi
