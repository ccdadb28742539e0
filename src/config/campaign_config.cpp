// load_campaign_config(): the [campaign] table, the simulate part of the file and the command
// line's flags -> one simulate config per controller and the CampaignSpec.
#include "ermcsi/config/campaign_config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <tuple>

#include "campaign_toml.h"
#include "ermcsi/config/scenario_config.h"
#include "ermcsi/config/toml_reader.h"
#include "ermcsi/config/tuned_controller_file.h"
#include "ermcsi/core/checks.h"
#include "ermcsi/core/file_io.h"
#include "ermcsi/core/limits.h"

namespace ermcsi {

namespace {

namespace fs = std::filesystem;

// What [campaign] says; the flags override it.
struct CampaignFile {
  long long samples = 64;
  long long seed = 1;
  std::string sampling = "sobol";
  std::vector<toml::table> controllers;  // [controller] tables, with "name"
  std::vector<std::pair<std::string, double>> requirements;
  std::optional<std::vector<Uncertainty>> uncertainties;
};

Status read_distribution(const TableReader& t, Distribution* d) {
  std::string kind = "uniform";
  ERMCSI_RETURN_IF_ERROR(t.get_string("distribution", &kind));
  const std::vector<std::string> keys = kind == "uniform" ? std::vector<std::string>{"lower", "upper"}
                                        : kind == "normal" ? std::vector<std::string>{"mean", "sd"}
                                        : kind == "choice" ? std::vector<std::string>{"values"}
                                                           : std::vector<std::string>{};
  if (keys.empty())
    return t.error_at("distribution", "unknown distribution '" + kind + "' (uniform, normal, choice)");
  for (const char* k : {"lower", "upper", "mean", "sd", "values"})
    if (t.has(k) && std::find(keys.begin(), keys.end(), k) == keys.end())
      return t.error_at(k, "is not a parameter of a " + kind + " distribution");
  for (const std::string& k : keys)
    if (!t.has(k)) return invalid_input(t.field(k) + ": is required for a " + kind + " distribution");
  d->kind = kind == "uniform" ? Distribution::Kind::kUniform
            : kind == "normal" ? Distribution::Kind::kNormal
                               : Distribution::Kind::kChoice;
  ERMCSI_RETURN_IF_ERROR(t.get_number("lower", &d->lower));
  ERMCSI_RETURN_IF_ERROR(t.get_number("upper", &d->upper));
  ERMCSI_RETURN_IF_ERROR(t.get_number("mean", &d->mean));
  ERMCSI_RETURN_IF_ERROR(t.get_number("sd", &d->sd));
  return t.get_number_list("values", &d->values);
}

// One uncertainty from its table: the index key of a per-link / per-joint quantity, then the
// distribution (or, for the noise seed, the first seed).
Status read_uncertainty(const TableReader& t, UncertainQuantity q, const std::string& field,
                        std::vector<Uncertainty>* out) {
  Uncertainty u;
  u.quantity = q;
  const std::string key = uncertainty_index_key(q);
  if (!key.empty()) {
    if (!t.has(key))
      return invalid_input(t.field(key) + ": is required (the 1-based " + key + " the value is for)");
    ERMCSI_RETURN_IF_ERROR(t.get_int(key, &u.index));
    if (u.index < 1 || u.index > limits::kMaxDof)
      return t.error_at(key, fmt::format("{} is out of range [1, {}] (1-based, base to tip)",
                                         u.index, limits::kMaxDof));
  }
  if (q == UncertainQuantity::kNoiseSeed) {
    long long first = 1;
    ERMCSI_RETURN_IF_ERROR(t.get_int("first", &first));
    if (first < 0) return t.error_at("first", "must be >= 0");
    u.first_seed = static_cast<std::uint64_t>(first);
  } else {
    ERMCSI_RETURN_IF_ERROR(read_distribution(t, &u.distribution));
  }
  ERMCSI_RETURN_IF_ERROR(u.Validate(key.empty() ? field : fmt::format("{}[{}]", field, u.index)));
  out->push_back(u);
  return Status::Ok();
}

// [campaign.uncertainty.NAME] tables; a per-link or per-joint quantity may also be an array of
// tables ([[campaign.uncertainty.link_mass_scale]], one per link), each naming its index.
Status read_uncertainties(const TableReader& t, const toml::table& raw, std::vector<Uncertainty>* out) {
  for (const auto& [key, node] : raw) {
    const std::string name(key.str());
    auto q = parse_uncertain_quantity(name, t.field(name));
    if (!q) return q.error();
    if (node.is_array() && !uncertainty_index_key(*q).empty()) {
      std::vector<TableReader> subs;
      ERMCSI_RETURN_IF_ERROR(t.get_table_array(name, &subs));
      for (const TableReader& sub : subs)
        ERMCSI_RETURN_IF_ERROR(read_uncertainty(sub, *q, t.field(name), out));
      continue;
    }
    std::optional<TableReader> sub;
    ERMCSI_RETURN_IF_ERROR(t.get_table(name, &sub));
    if (!sub) return t.error_at(name, "must be a table ([campaign.uncertainty." + name + "])");
    ERMCSI_RETURN_IF_ERROR(read_uncertainty(*sub, *q, t.field(name), out));
  }
  return Status::Ok();
}

Status read_controllers(const TableReader& t, const toml::table& raw, CampaignFile* f) {
  std::vector<std::string> kinds;
  ERMCSI_RETURN_IF_ERROR(t.get_string_list("controllers", &kinds));
  std::vector<TableReader> tables;
  ERMCSI_RETURN_IF_ERROR(t.get_table_array("controller", &tables));
  if (!kinds.empty() && !tables.empty())
    return t.error_at("controller", "give either controllers = [..] or [[campaign.controller]]");
  for (const std::string& k : kinds) f->controllers.push_back(toml::table{{"kind", k}});
  for (size_t i = 0; i < tables.size(); ++i) {
    const toml::table& tab = *(*raw["controller"].as_array())[i].as_table();
    for (const auto& [key, node] : tab) tables[i].has(std::string(key.str()));  // keys are read
    f->controllers.push_back(tab);  // by the simulate reader of the controller's config
  }
  return Status::Ok();
}

Status read_campaign(const TableReader& t, const toml::table& raw, CampaignFile* f) {
  ERMCSI_RETURN_IF_ERROR(t.get_int("samples", &f->samples));
  ERMCSI_RETURN_IF_ERROR(t.get_int("seed", &f->seed));
  if (f->seed < 0) return t.error_at("seed", "must be >= 0");
  ERMCSI_RETURN_IF_ERROR(t.get_string("sampling", &f->sampling));
  ERMCSI_RETURN_IF_ERROR(read_controllers(t, raw, f));
  std::optional<TableReader> req, unc;
  ERMCSI_RETURN_IF_ERROR(t.get_table("requirements", &req));
  if (req)
    for (const auto& [key, node] : *raw["requirements"].as_table()) {
      double v = 0;
      ERMCSI_RETURN_IF_ERROR(req->get_number(std::string(key.str()), &v));
      f->requirements.emplace_back(std::string(key.str()), v);
    }
  ERMCSI_RETURN_IF_ERROR(t.get_table("uncertainty", &unc));
  if (unc) {
    f->uncertainties.emplace();
    ERMCSI_RETURN_IF_ERROR(read_uncertainties(*unc, *raw["uncertainty"].as_table(), &*f->uncertainties));
  }
  return Status::Ok();
}

std::string absolute(const std::string& base_file, const std::string& path) {
  fs::path p(path);
  if (p.is_relative() && !base_file.empty()) p = fs::path(base_file).parent_path() / p;
  return fs::absolute(p).lexically_normal().string();
}

// Paths in the file become absolute (the replay files live elsewhere); flags go on top.
Status edit_simulation_table(const CampaignInputs& in, toml::table* sim) {
  const std::pair<const char*, const char*> paths[] = {
      {"robot", "urdf"}, {"design", "file"}, {"scenario", "reference_csv"}};
  for (auto [table, key] : paths)
    if (auto* t = (*sim)[table].as_table(); t && (*t)[key].is_string())
      t->insert_or_assign(key, absolute(in.config_path, **(*t)[key].as_string()));
  if (in.robot) detail::subtable(*sim, "robot").insert_or_assign("urdf", absolute("", *in.robot));
  for (auto [flag, key, value] : {std::tuple{"--base", "base", &in.base}, {"--tip", "tip", &in.tip}}) {
    if (!*value) continue;
    if (!(*sim)["robot"].is_table())
      return invalid_input(fmt::format("{}: needs --robot FILE.urdf (it selects the URDF chain)", flag));
    detail::subtable(*sim, "robot").insert_or_assign(key, **value);
  }
  if (in.design) detail::subtable(*sim, "design").insert_or_assign("file", absolute("", *in.design));
  if (in.scenario) {
    auto names = builtin_scenario_names();
    for (const auto& n : builtin_robot_scenario_names()) names.push_back(n);
    if (std::find(names.begin(), names.end(), *in.scenario) == names.end())
      return invalid_input(fmt::format("--scenario: unknown scenario '{}' ({})", *in.scenario,
                                       fmt::format("{}", fmt::join(names, ", "))));
    detail::subtable(*sim, "scenario").insert_or_assign("base", *in.scenario);
  }
  if (in.duration) ERMCSI_RETURN_IF_ERROR(require_in_range("--duration", *in.duration, 0.0, 1e6, true));
  if (in.duration) detail::subtable(*sim, "scenario").insert_or_assign("duration", *in.duration);
  return Status::Ok();
}

// The controller tables of the campaign: flags, then [campaign], then the file's [controller].
std::vector<toml::table> controller_tables(const CampaignInputs& in, const CampaignFile& f,
                                           const toml::table& sim) {
  toml::table base;
  if (const auto* c = sim["controller"].as_table()) base = *c;
  std::vector<toml::table> out;
  for (const std::string& kind : in.controllers) {
    toml::table t = base;
    t.insert_or_assign("kind", kind);
    out.push_back(t);
  }
  if (out.empty()) out = f.controllers;
  if (out.empty()) out.push_back(base);
  return out;
}

// The PID tuned for the scenario's torque-limit regime (--pid-normal / --pid-strict, files of
// `ermcsi-tune run --controller pid --json`), as the paper re-tuned its PID per regime: the
// regime is the one whose built-in limits (paper-normal, paper-strict) the scenario has.
Status apply_tuned_pid(const CampaignInputs& in, const std::vector<double>& limits,
                       toml::table* ctrl, std::string* name) {
  if (!in.pid_normal && !in.pid_strict) return Status::Ok();
  auto normal = builtin_scenario("paper-normal"), strict = builtin_scenario("paper-strict");
  const bool is_normal = normal && limits == normal->torque_limits;
  const bool is_strict = strict && limits == strict->torque_limits;
  const char* flag = is_normal ? "--pid-normal" : "--pid-strict";
  const std::optional<std::string>& file = is_normal ? in.pid_normal : in.pid_strict;
  if (!is_normal && !is_strict)
    return invalid_input(fmt::format(
        "{}: the scenario's torque limits [{}] are neither the paper's normal [{}] nor its strict "
        "[{}] regime, so no tuned PID applies", in.pid_normal ? "--pid-normal" : "--pid-strict",
        fmt::join(limits, ", "), fmt::join(normal->torque_limits, ", "),
        fmt::join(strict->torque_limits, ", ")));
  if (!file)
    return invalid_input(fmt::format("{}: is needed for this scenario's torque limits [{}] (the "
                                     "other regime's file was given)", flag,
                                     fmt::join(limits, ", ")));
  auto tuned = load_tuned_controller(*file);
  if (!tuned) return tuned.error();
  if (tuned->kind != ControllerKind::kPid)
    return invalid_input(fmt::format("{}: '{}' tunes '{}', not a PID", flag, *file,
                                     to_string(tuned->kind)));
  for (auto [key, gains] : {std::pair{"kp", &tuned->kp}, {"ki", &tuned->ki}, {"kd", &tuned->kd}}) {
    toml::array a;
    for (double g : *gains) a.push_back(g);
    ctrl->insert_or_assign(key, a);
  }
  if (name->empty()) *name = "pid-tuned";
  return Status::Ok();
}

// One controller: its name and its simulate config, built and validated.
Status add_controller(const CampaignInputs& in, const toml::table& sim, toml::table ctrl,
                      const std::string& source, CampaignConfig* cfg, SimulatorOptions* simulator,
                      bool* paper_arm) {
  std::string name;
  if (auto n = ctrl["name"].value<std::string>()) name = *n;
  ctrl.erase("name");
  toml::table t = sim;
  t.insert_or_assign("controller", ctrl);
  SimulationConfig c;
  ERMCSI_RETURN_IF_ERROR(apply_simulation_toml(
      detail::to_toml_text(t), fmt::format("{} (as rebuilt for controller '{}')", source, name), &c));
  if (c.controller.kind == ControllerKind::kPid && !ctrl.contains("kp")) {
    ERMCSI_RETURN_IF_ERROR(apply_tuned_pid(in, c.scenario.torque_limits, &ctrl, &name));
    t.insert_or_assign("controller", ctrl);
    c = SimulationConfig();
    ERMCSI_RETURN_IF_ERROR(apply_simulation_toml(
        detail::to_toml_text(t), fmt::format("{} (with the tuned PID of '{}')", source, name), &c));
  }
  if (name.empty()) name = ctrl["kind"].value<std::string>().value_or("type2");
  const std::string text = detail::to_toml_text(t);
  auto loop = closed_loop_spec(c);
  if (!loop) return loop.error();
  cfg->spec.controllers.push_back({name, *loop, text});
  cfg->controller_toml.push_back(text);
  *simulator = c.simulator;
  *paper_arm = !c.robot;
  return Status::Ok();
}

Status build_spec(const CampaignInputs& in, const CampaignFile& f, CampaignConfig* cfg) {
  CampaignSpec& s = cfg->spec;
  const long long samples = in.samples.value_or(f.samples);
  ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit(
      in.samples ? "--samples" : "campaign.samples", samples, 1, limits::kMaxCampaignSamples,
      "kMaxCampaignSamples"));
  s.samples = samples;
  s.seed = in.seed.value_or(static_cast<unsigned long long>(f.seed));
  auto m = parse_sampling_method(in.sampling.value_or(f.sampling),
                                 in.sampling ? "--sampling" : "campaign.sampling");
  if (!m) return m.error();
  s.sampling = *m;
  s.uncertainties = f.uncertainties ? *f.uncertainties
                                    : campaign_default_uncertainties(s.controllers[0].nominal,
                                                                     s.paper_arm);
  std::vector<std::pair<std::string, double>> req = f.requirements;
  for (const auto& r : in.requirements) {
    auto it = std::find_if(req.begin(), req.end(), [&](const auto& q) { return q.first == r.first; });
    if (it != req.end()) it->second = r.second;
    else req.push_back(r);
  }
  for (const auto& [metric, threshold] : req) s.requirements.push_back({metric, threshold});
  return s.Validate();
}

}  // namespace

std::vector<Uncertainty> campaign_default_uncertainties(const ClosedLoopSpec& nominal,
                                                        bool paper_arm) {
  std::vector<Uncertainty> u;
  const auto uniform = [&](UncertainQuantity q, double lo, double hi) {
    Uncertainty x;
    x.quantity = q;
    x.distribution.lower = lo;
    x.distribution.upper = hi;
    u.push_back(x);
  };
  const double p = paper_arm ? nominal.scenario.arm.payload
                             : nominal.scenario.payload.value_or(nominal.robot.payload());
  uniform(UncertainQuantity::kPayload, 0.0, p > 0 ? 2.0 * p : 1.0);
  if (paper_arm) uniform(UncertainQuantity::kMassScale, 0.9, 1.1);
  const auto limits = nominal.torque_limits();
  if (std::all_of(limits.begin(), limits.end(), [](double l) { return std::isfinite(l); }))
    uniform(UncertainQuantity::kTorqueLimitScale, 0.8, 1.0);
  if (nominal.scenario.noise.enabled()) {
    Uncertainty seed;
    seed.quantity = UncertainQuantity::kNoiseSeed;
    u.push_back(seed);
  }
  return u;
}

Expected<CampaignConfig> load_campaign_config(const CampaignInputs& in) {
  std::string campaign_text, sim_text;
  const std::string source = in.config_path.empty() ? "command line" : in.config_path;
  if (!in.config_path.empty()) {
    auto text = read_text_file(in.config_path);
    if (!text) return text.error();
    std::tie(campaign_text, sim_text) = detail::split_campaign_sections(*text);
    SimulationConfig probe;  // the simulate part as written, for messages with its lines
    ERMCSI_RETURN_IF_ERROR(apply_simulation_toml(sim_text, source, &probe));
  }
  auto cdoc = TomlDocument::parse(campaign_text, source);
  if (!cdoc) return cdoc.error();
  CampaignFile file;
  TableReader root(*cdoc);
  std::optional<TableReader> camp;
  ERMCSI_RETURN_IF_ERROR(root.get_table("campaign", &camp));
  if (camp) ERMCSI_RETURN_IF_ERROR(read_campaign(*camp, *cdoc->table()["campaign"].as_table(), &file));
  ERMCSI_RETURN_IF_ERROR(root.finish());
  auto sdoc = TomlDocument::parse(sim_text, source);
  if (!sdoc) return sdoc.error();
  toml::table sim = sdoc->table();
  ERMCSI_RETURN_IF_ERROR(edit_simulation_table(in, &sim));
  CampaignConfig cfg;
  for (const toml::table& c : controller_tables(in, file, sim))
    ERMCSI_RETURN_IF_ERROR(add_controller(in, sim, c, source, &cfg, &cfg.spec.simulator,
                                          &cfg.spec.paper_arm));
  ERMCSI_RETURN_IF_ERROR(build_spec(in, file, &cfg));
  return cfg;
}

namespace {

toml::array number_array(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(x);
  return a;
}

// A URDF robot's sample: its link scale factors and damping as [robot] keys, the factors
// exactly as perturbed_loop composed them.
void write_robot_values(const SampleValues& v, const RobotModel& robot, toml::table* t) {
  toml::table& r = detail::subtable(*t, "robot");
  const size_t m = static_cast<size_t>(robot.dof());
  const double all = v.mass_scale.value_or(1.0);
  const auto factors = [&](const std::map<int, double>& link, double base) {
    std::vector<double> f(m, base);
    for (const auto& [k, x] : link) f[static_cast<size_t>(k - 1)] *= x;
    return f;
  };
  if (v.mass_scale || !v.link_mass_scale.empty())
    r.insert_or_assign("mass_scale", number_array(factors(v.link_mass_scale, all)));
  if (v.mass_scale || !v.link_inertia_scale.empty())
    r.insert_or_assign("inertia_scale", number_array(factors(v.link_inertia_scale, all)));
  if (!v.link_com_scale.empty())
    r.insert_or_assign("com_scale", number_array(factors(v.link_com_scale, 1.0)));
  if (!v.joint_damping.empty()) r.insert_or_assign("damping", number_array(robot.damping()));
  if (v.payload) r.insert_or_assign("payload", *v.payload);
}

}  // namespace

Expected<std::string> replay_toml(const CampaignConfig& cfg, int controller,
                                  const SampleValues& values, const std::string& comment) {
  const CampaignController& c = cfg.spec.controllers.at(controller);
  auto loop = perturbed_loop(c.nominal, cfg.spec.paper_arm, values);
  if (!loop) return loop.error();
  auto doc = TomlDocument::parse(cfg.controller_toml.at(controller), c.name);
  if (!doc) return doc.error();
  toml::table t = doc->table();
  const Scenario& sc = loop->scenario;  // the values exactly as the campaign simulated them
  toml::table& scenario = detail::subtable(t, "scenario");
  if (values.torque_limit_scale)
    scenario.insert_or_assign("torque_limits", number_array(sc.torque_limits));
  const bool links = values.mass_scale || !values.link_mass_scale.empty() ||
                     !values.link_com_scale.empty() || !values.link_inertia_scale.empty() ||
                     !values.joint_damping.empty();
  if (cfg.spec.paper_arm && (values.payload || links)) {
    toml::table& arm = detail::subtable(scenario, "arm");
    arm.insert_or_assign("payload", sc.arm.payload);
    arm.insert_or_assign("mass", number_array(sc.arm.mass));
    arm.insert_or_assign("com", number_array(sc.arm.com));
    arm.insert_or_assign("inertia", number_array(sc.arm.inertia));
    if (!sc.arm.viscous_friction.empty())
      arm.insert_or_assign("friction", number_array(sc.arm.viscous_friction));
  } else if (values.payload || links) {
    write_robot_values(values, loop->robot, &t);
  }
  if (!values.initial_theta_offset.empty())
    scenario.insert_or_assign("initial_theta", number_array(sc.initial_theta));
  toml::table* noise = nullptr;
  if (values.noise_seed || values.velocity_noise_sigma || values.position_noise_sigma)
    noise = &detail::subtable(scenario, "noise");
  if (values.noise_seed)
    noise->insert_or_assign("seed", static_cast<std::int64_t>(*values.noise_seed));
  if (values.velocity_noise_sigma)
    noise->insert_or_assign("velocity_sigma", sc.noise.velocity_sigma);
  if (values.position_noise_sigma)
    noise->insert_or_assign("position_sigma", sc.noise.position_sigma);
  if (values.sample_rate)
    detail::subtable(t, "simulator").insert_or_assign("sample_rate", *values.sample_rate);
  std::string out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
  return out + detail::to_toml_text(t);
}

}  // namespace ermcsi
