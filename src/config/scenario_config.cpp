#include "ermcsi/config/scenario_config.h"

#include <fmt/format.h>

#include <filesystem>

#include "controller_keys.h"
#include "ermcsi/config/design_file.h"
#include "ermcsi/config/toml_reader.h"
#include "ermcsi/core/file_io.h"

namespace ermcsi {
namespace {

// A path in a config file is relative to that file.
std::string relative_to(const std::string& source, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(source).parent_path() / p).string();
}

Status read_scenario(const TableReader& t, const std::string& source, const RobotModel* robot,
                     Scenario* s) {
  std::string base, csv;
  ERMCSI_RETURN_IF_ERROR(t.get_string("base", &base));
  if (!base.empty()) {
    auto b = robot ? builtin_robot_scenario(base, *robot, t.field("base"))
                   : builtin_scenario(base, t.field("base"));
    if (!b) return b.error();
    *s = *b;
  }
  ERMCSI_RETURN_IF_ERROR(t.get_string("reference_csv", &csv));
  if (!csv.empty()) {
    auto r = load_reference_csv(relative_to(source, csv), robot ? robot->dof() : s->dof());
    if (!r) return r.error();
    s->reference = *r;
  }
  ERMCSI_RETURN_IF_ERROR(t.get_string("name", &s->name));
  ERMCSI_RETURN_IF_ERROR(t.get_number("duration", &s->duration));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("torque_limits", &s->torque_limits));
  ERMCSI_RETURN_IF_ERROR(t.get_number("settling_time", &s->settling_time));
  ERMCSI_RETURN_IF_ERROR(t.get_number("zeta", &s->zeta));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("initial_theta", &s->initial_theta));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("initial_dtheta", &s->initial_dtheta));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("q0", &s->initial_theta));
  std::optional<TableReader> arm, noise;
  ERMCSI_RETURN_IF_ERROR(t.get_table("arm", &arm));
  if (arm) {
    ERMCSI_RETURN_IF_ERROR(arm->get_number_list("length", &s->arm.length));
    ERMCSI_RETURN_IF_ERROR(arm->get_number_list("com", &s->arm.com));
    ERMCSI_RETURN_IF_ERROR(arm->get_number_list("mass", &s->arm.mass));
    ERMCSI_RETURN_IF_ERROR(arm->get_number_list("inertia", &s->arm.inertia));
    ERMCSI_RETURN_IF_ERROR(arm->get_number_list("friction", &s->arm.viscous_friction));
    ERMCSI_RETURN_IF_ERROR(arm->get_number("payload", &s->arm.payload));
    ERMCSI_RETURN_IF_ERROR(arm->get_number("gravity", &s->arm.gravity));
  }
  ERMCSI_RETURN_IF_ERROR(t.get_table("noise", &noise));
  if (noise) {
    NoiseOptions& n = s->noise;
    ERMCSI_RETURN_IF_ERROR(noise->get_bool("velocity", &n.velocity));
    ERMCSI_RETURN_IF_ERROR(noise->get_bool("position", &n.position));
    ERMCSI_RETURN_IF_ERROR(noise->get_number("hold", &n.hold));
    ERMCSI_RETURN_IF_ERROR(noise->get_number("velocity_sigma", &n.velocity_sigma));
    ERMCSI_RETURN_IF_ERROR(noise->get_number("velocity_clip", &n.velocity_clip));
    ERMCSI_RETURN_IF_ERROR(noise->get_number("position_sigma", &n.position_sigma));
    ERMCSI_RETURN_IF_ERROR(noise->get_number("position_clip", &n.position_clip));
    long long seed = static_cast<long long>(n.seed);
    ERMCSI_RETURN_IF_ERROR(noise->get_int("seed", &seed));
    if (seed < 0) return noise->error_at("seed", "must be >= 0");
    n.seed = static_cast<std::uint64_t>(seed);
  }
  std::vector<TableReader> refs;
  ERMCSI_RETURN_IF_ERROR(t.get_table_array("reference", &refs));
  if (!refs.empty() && !csv.empty())
    return t.error_at("reference_csv", "give either reference_csv or [[scenario.reference]]");
  if (!refs.empty()) {
    s->reference.joints.clear();
    for (const TableReader& r : refs) {
      JointReference j;
      std::string kind = to_string(j.kind);
      ERMCSI_RETURN_IF_ERROR(r.get_string("kind", &kind));
      auto k = parse_signal_kind(kind, r.field("kind"));
      if (!k) return k.error();
      j.kind = *k;
      ERMCSI_RETURN_IF_ERROR(r.get_number("amplitude", &j.amplitude));
      ERMCSI_RETURN_IF_ERROR(r.get_number("offset", &j.offset));
      ERMCSI_RETURN_IF_ERROR(r.get_number("period", &j.period));
      ERMCSI_RETURN_IF_ERROR(r.get_number("delay", &j.delay));
      ERMCSI_RETURN_IF_ERROR(r.get_number("duty", &j.duty));
      ERMCSI_RETURN_IF_ERROR(r.get_number_list("waypoint_times", &j.waypoint_times));
      ERMCSI_RETURN_IF_ERROR(r.get_number_list("waypoint_values", &j.waypoint_values));
      s->reference.joints.push_back(j);
    }
  }
  return Status::Ok();
}

Status read_controller(const TableReader& t, ControllerSpec* c) {
  std::string kind;
  ERMCSI_RETURN_IF_ERROR(t.get_string("kind", &kind));
  if (!kind.empty()) {
    auto k = parse_controller_kind(kind, t.field("kind"));
    if (!k) return k.error();
    c->kind = *k;
  }
  ERMCSI_RETURN_IF_ERROR(read_filter_keys(t, c));
  std::optional<TableReader> mrac;
  ERMCSI_RETURN_IF_ERROR(t.get_table("mrac", &mrac));
  if (mrac) ERMCSI_RETURN_IF_ERROR(read_mrac_keys(*mrac, &c->mrac));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("kp", &c->kp));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("ki", &c->ki));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("kd", &c->kd));
  ERMCSI_RETURN_IF_ERROR(t.get_bool("anti_windup", &c->anti_windup));
  for (const char* which : {"g_p", "g_f"}) {
    std::vector<double> num, den;
    ERMCSI_RETURN_IF_ERROR(t.get_number_list(std::string(which) + "_num", &num));
    ERMCSI_RETURN_IF_ERROR(t.get_number_list(std::string(which) + "_den", &den));
    if (num.empty() && den.empty()) continue;
    auto g = make_transfer_function(num, den, which == std::string("g_p") ? "G_P" : "G_F",
                                    t.field(std::string(which) + "_num/_den"));
    if (!g) return g.error();
    (which == std::string("g_p") ? c->g_p : c->g_f) = *g;
  }
  return Status::Ok();
}

Status read_simulator(const TableReader& t, SimulatorOptions* o) {
  ERMCSI_RETURN_IF_ERROR(t.get_number("rtol", &o->rtol));
  ERMCSI_RETURN_IF_ERROR(t.get_number("atol_angle", &o->atol_angle));
  ERMCSI_RETURN_IF_ERROR(t.get_number("atol_velocity", &o->atol_velocity));
  ERMCSI_RETURN_IF_ERROR(t.get_number("atol_error_state", &o->atol_error_state));
  ERMCSI_RETURN_IF_ERROR(t.get_number("atol_gain", &o->atol_gain));
  ERMCSI_RETURN_IF_ERROR(t.get_number("sample_rate", &o->sample_rate));
  ERMCSI_RETURN_IF_ERROR(t.get_number("max_wall_seconds", &o->max_wall_seconds));
  ERMCSI_RETURN_IF_ERROR(t.get_number("output_interval", &o->output_interval));
  ERMCSI_RETURN_IF_ERROR(t.get_bool("check_convergence", &o->check_convergence));
  ERMCSI_RETURN_IF_ERROR(t.get_bool("check_sensitivity", &o->check_sensitivity));
  ERMCSI_RETURN_IF_ERROR(t.get_bool("saturation_events", &o->saturation_events));
  ERMCSI_RETURN_IF_ERROR(t.get_number("newton_convergence_coefficient",
                                      &o->newton_convergence_coefficient));
  ERMCSI_RETURN_IF_ERROR(t.get_number("sensitivity_perturbation", &o->sensitivity_perturbation));
  return Status::Ok();
}


Status read_robot(const TableReader& t, const std::string& source, SimulationConfig* c) {
  std::string urdf;
  ChainOptions chain;
  ERMCSI_RETURN_IF_ERROR(t.get_string("urdf", &urdf));
  ERMCSI_RETURN_IF_ERROR(t.get_string("base", &chain.base));
  ERMCSI_RETURN_IF_ERROR(t.get_string("tip", &chain.tip));
  ERMCSI_RETURN_IF_ERROR(t.get_number("payload", &chain.payload));
  std::vector<double> g;
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("gravity", &g));
  if (!g.empty()) {
    if (g.size() != 3) return t.error_at("gravity", "must have 3 entries [x, y, z] (m/s^2)");
    chain.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
  }
  if (urdf.empty()) return t.error_at("urdf", "is required in [robot] (the URDF file)");
  InertialScales scales;
  std::vector<double> damping;
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("mass_scale", &scales.mass));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("com_scale", &scales.com));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("inertia_scale", &scales.inertia));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("damping", &damping));
  ERMCSI_RETURN_IF_ERROR(set_robot(relative_to(source, urdf), chain, false, c));
  // The URDF's links scaled, then its damping replaced (the order a campaign sample uses).
  auto scaled = c->robot->with_inertial_scales(scales);
  if (!scaled) return t.locate(scaled.error());
  if (!damping.empty()) {
    scaled = scaled->with_damping(damping);
    if (!scaled) return t.locate(scaled.error());
  }
  c->robot = *scaled;
  return Status::Ok();
}

Status read_design(const TableReader& t, const std::string& source, SimulationConfig* c) {
  std::string file;
  ERMCSI_RETURN_IF_ERROR(t.get_string("file", &file));
  if (file.empty()) return t.error_at("file", "is required in [design] (a design JSON file)");
  c->design_file = relative_to(source, file);
  auto d = load_design_file(c->design_file);
  if (!d) return d.error();
  c->design = std::move(*d);
  return Status::Ok();
}

}  // namespace

Status set_robot(const std::string& path, const ChainOptions& chain, bool keep_scenario,
                 SimulationConfig* config) {
  auto robot = load_urdf(path, chain);
  if (!robot) return robot.error();
  config->robot = *robot;
  config->robot_file = path;
  if (!keep_scenario) {
    auto sc = builtin_robot_scenario("point-to-point", *robot);
    if (!sc) return sc.error();
    config->scenario = *sc;
  }
  return Status::Ok();
}

Expected<ClosedLoopSpec> closed_loop_spec(const SimulationConfig& c) {
  if (!c.robot && !c.design) return paper_closed_loop(c.scenario, c.controller);
  ClosedLoopSpec spec;
  if (c.robot) {
    spec.robot = *c.robot;
  } else {
    ERMCSI_RETURN_IF_ERROR(c.scenario.Validate());
    auto arm = make_planar_robot(c.scenario.arm);
    if (!arm) return arm.error();
    spec.robot = *arm;
  }
  if (c.design) {
    spec.design = *c.design;
  } else {
    auto design = synthesize(DesignOptions::paper(spec.robot.dof(), c.scenario.settling_time,
                                                  c.scenario.zeta,
                                                  compensator_d(c.controller)));
    if (!design) return design.error();
    spec.design = std::move(*design);
  }
  spec.controller = c.controller;
  spec.scenario = c.scenario;
  ERMCSI_RETURN_IF_ERROR(spec.Validate());
  return spec;
}

Status apply_simulation_toml(const std::string& text, const std::string& source,
                             SimulationConfig* config) {
  auto doc = TomlDocument::parse(text, source);
  if (!doc) return doc.error();
  TableReader root(*doc);
  std::optional<TableReader> sc, ctrl, sim, robot, design;
  ERMCSI_RETURN_IF_ERROR(root.get_table("robot", &robot));
  ERMCSI_RETURN_IF_ERROR(root.get_table("design", &design));
  ERMCSI_RETURN_IF_ERROR(root.get_table("scenario", &sc));
  ERMCSI_RETURN_IF_ERROR(root.get_table("controller", &ctrl));
  ERMCSI_RETURN_IF_ERROR(root.get_table("simulator", &sim));
  if (robot) ERMCSI_RETURN_IF_ERROR(read_robot(*robot, source, config));
  if (design) ERMCSI_RETURN_IF_ERROR(read_design(*design, source, config));
  const RobotModel* r = config->robot ? &*config->robot : nullptr;
  if (sc) ERMCSI_RETURN_IF_ERROR(read_scenario(*sc, source, r, &config->scenario));
  if (ctrl) ERMCSI_RETURN_IF_ERROR(read_controller(*ctrl, &config->controller));
  if (sim) ERMCSI_RETURN_IF_ERROR(read_simulator(*sim, &config->simulator));
  ERMCSI_RETURN_IF_ERROR(root.finish());
  // Range checks of what the file set, located at the offending value (file:line:col and
  // table.key); flags applied later are checked again by the caller.
  if (sc) {
    const Scenario& s = config->scenario;
    const Status v = r ? s.ValidateExperiment(r->dof()) : s.Validate();
    if (!v) return sc->locate(v.error());
  }
  if (ctrl)
    if (const Status v = config->controller.filters.Validate(); !v) return ctrl->locate(v.error());
  if (ctrl && ctrl->has("mrac")) {
    const int dof = r ? r->dof() : config->scenario.dof();
    if (const Status v = config->controller.mrac.Validate(dof); !v) return ctrl->locate(v.error());
  }
  if (sim)
    if (const Status v = config->simulator.Validate(); !v) return sim->locate(v.error());
  return Status::Ok();
}

Status load_simulation_config(const std::string& path, SimulationConfig* config) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  return apply_simulation_toml(*text, path, config);
}

}  // namespace ermcsi
