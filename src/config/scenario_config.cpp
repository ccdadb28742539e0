#include "ermcsi/config/scenario_config.h"

#include <fmt/format.h>

#include "controller_keys.h"
#include "ermcsi/config/toml_reader.h"
#include "ermcsi/core/file_io.h"

namespace ermcsi {
namespace {

Status read_scenario(const TableReader& t, Scenario* s) {
  std::string base;
  ERMCSI_RETURN_IF_ERROR(t.get_string("base", &base));
  if (!base.empty()) {
    auto b = builtin_scenario(base, t.field("base"));
    if (!b) return b.error();
    *s = *b;
  }
  ERMCSI_RETURN_IF_ERROR(t.get_string("name", &s->name));
  ERMCSI_RETURN_IF_ERROR(t.get_number("duration", &s->duration));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("torque_limits", &s->torque_limits));
  ERMCSI_RETURN_IF_ERROR(t.get_number("settling_time", &s->settling_time));
  ERMCSI_RETURN_IF_ERROR(t.get_number("zeta", &s->zeta));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("initial_theta", &s->initial_theta));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("initial_dtheta", &s->initial_dtheta));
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
  ERMCSI_RETURN_IF_ERROR(t.get_number("sensitivity_perturbation", &o->sensitivity_perturbation));
  return Status::Ok();
}

}  // namespace

Status apply_simulation_toml(const std::string& text, const std::string& source,
                             SimulationConfig* config) {
  auto doc = TomlDocument::parse(text, source);
  if (!doc) return doc.error();
  TableReader root(*doc);
  std::optional<TableReader> sc, ctrl, sim;
  ERMCSI_RETURN_IF_ERROR(root.get_table("scenario", &sc));
  ERMCSI_RETURN_IF_ERROR(root.get_table("controller", &ctrl));
  ERMCSI_RETURN_IF_ERROR(root.get_table("simulator", &sim));
  if (sc) ERMCSI_RETURN_IF_ERROR(read_scenario(*sc, &config->scenario));
  if (ctrl) ERMCSI_RETURN_IF_ERROR(read_controller(*ctrl, &config->controller));
  if (sim) ERMCSI_RETURN_IF_ERROR(read_simulator(*sim, &config->simulator));
  return root.finish();
}

Status load_simulation_config(const std::string& path, SimulationConfig* config) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  return apply_simulation_toml(*text, path, config);
}

}  // namespace ermcsi
