// `ermcsi-tune simulate`: one closed-loop run (scenario + controller + solver options from
// built-ins, --config TOML, then flags), printed as text or JSON, with optional CSV and Markdown
// report; or `--paper-report PATH`, the runs behind the paper's Figs. 5–9.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>
#include <iostream>
#include <optional>

#include "cli_common.h"
#include "ermcsi/config/tuned_controller_file.h"
#include "ermcsi/config/design_file.h"
#include "ermcsi/config/scenario_config.h"
#include "ermcsi/core/checks.h"
#include "ermcsi/core/file_io.h"
#include "ermcsi/core/parse.h"
#include "ermcsi/report/mat_export.h"
#include "ermcsi/report/simulation_report.h"
#include "ermcsi/sim/step_info.h"
#include "ermcsi/studies/paper_reproduction.h"
#include "tune_commands.h"

namespace {

using namespace ermcsi;
constexpr const char* kTool = "ermcsi-tune";

struct SimFlags {
  std::string config, scenario, controller, kp, ki, kd, csv, report, paper_report;
  std::string pid_normal, pid_strict;
  std::string robot, base, tip, design, q0, reference_csv, mat;
  std::string mrac_posture;
  double payload = 0;
  double mrac_alpha = 0, mrac_beta = 0, mrac_model_scale = 0;
  double alpha = 0, beta = 0, eps = 0, eps0 = 0, gamma = 0, tau = 0, d = 0, duration = 0,
         rtol = 0, sample_rate = 0, max_wall = 0, csv_period = 0;
  unsigned long long seed = 1;
  int threads = 2;
  bool check = false, check_sensitivity = false, json = false, anti_windup = false,
       no_convergence = false;
};

// --robot, --design, --scenario, --reference-csv, --q0: what is simulated.
Status apply_model_flags(const SimFlags& f, const CLI::App& sub, SimulationConfig* c) {
  for (const char* flag : {"--base", "--tip", "--payload"})
    if (sub.count(flag) && !sub.count("--robot"))
      return invalid_input(fmt::format("{}: needs --robot FILE.urdf (it selects the URDF chain)",
                                       flag));
  if (sub.count("--robot")) {
    ChainOptions chain;
    chain.base = f.base;
    chain.tip = f.tip;
    if (sub.count("--payload")) chain.payload = f.payload;
    ERMCSI_RETURN_IF_ERROR(set_robot(f.robot, chain, false, c));
  }
  if (sub.count("--design")) {
    auto d = load_design_file(f.design);
    if (!d) return d.error();
    c->design = std::move(*d);
    c->design_file = f.design;
  }
  const RobotModel* robot = c->robot ? &*c->robot : nullptr;
  if (sub.count("--scenario")) {
    auto s = robot ? builtin_robot_scenario(f.scenario, *robot, "--scenario")
                   : builtin_scenario(f.scenario, "--scenario");
    if (!s) return s.error();
    c->scenario = *s;
  }
  const int m = robot ? robot->dof() : c->scenario.dof();
  if (sub.count("--reference-csv")) {
    auto r = load_reference_csv(f.reference_csv, m);
    if (!r) return r.error();
    c->scenario.reference = *r;
  }
  if (sub.count("--q0")) {
    auto q = parse_coefficient_list(f.q0, "--q0");
    if (!q) return q.error();
    if (static_cast<int>(q->size()) != m)
      return invalid_input(fmt::format("--q0: has {} values, expected {} (one per joint)",
                                       q->size(), m));
    c->scenario.initial_theta = *q;
  }
  return Status::Ok();
}

// A flag for a controller kind other than the chosen one is refused, not ignored.
Status check_controller_flags(const CLI::App& sub, ControllerKind kind) {
  const std::string name = to_string(kind);
  const std::string why = "does not apply to --controller " + name;
  using K = ControllerKind;
  if (kind != K::kPid)
    ERMCSI_RETURN_IF_ERROR(cli::reject_flags(sub, {"--kp", "--ki", "--kd", "--anti-windup"},
                                             why + " (PID gains; use --controller pid)"));
  if (kind == K::kPid || kind == K::kOff)
    ERMCSI_RETURN_IF_ERROR(cli::reject_flags(
        sub, {"--alpha", "--beta", "--eps", "--eps0", "--gamma", "--tau", "--d"},
        why + " (adaptive-gain and compensator parameters)"));
  if (kind == K::kErMcsi || kind == K::kMcs)
    ERMCSI_RETURN_IF_ERROR(cli::reject_flags(sub, {"--eps", "--eps0", "--gamma", "--tau"},
                                             why + " (its PI laws use only --alpha, --beta)"));
  if (kind != K::kMrac)
    ERMCSI_RETURN_IF_ERROR(cli::reject_flags(
        sub, {"--mrac-alpha", "--mrac-beta", "--mrac-posture", "--mrac-model-scale"},
        why + " (MRAC parameters of eq. (3); use --controller mrac)"));
  if (kind == K::kMrac)
    ERMCSI_RETURN_IF_ERROR(cli::reject_flags(
        sub, {"--alpha", "--beta", "--eps", "--eps0", "--gamma", "--tau"},
        why + " (its δ laws take --mrac-alpha, --mrac-beta)"));
  if (kind == K::kType1)
    ERMCSI_RETURN_IF_ERROR(cli::reject_flags(sub, {"--gamma", "--tau"},
                                             why + " (γ, τ are type 2's G_P, eq. 22)"));
  if (kind == K::kGeneralized)
    ERMCSI_RETURN_IF_ERROR(cli::reject_flags(
        sub, {"--alpha", "--beta", "--eps", "--gamma", "--tau"},
        why + " (G_P, G_F come from [controller] g_p_num/g_p_den/g_f_num/g_f_den)"));
  return Status::Ok();
}

Status apply_flags(const SimFlags& f, const CLI::App& sub, SimulationConfig* c) {
  ERMCSI_RETURN_IF_ERROR(apply_model_flags(f, sub, c));
  if (sub.count("--controller")) {
    auto k = parse_controller_kind(f.controller, "--controller");
    if (!k) return k.error();
    c->controller.kind = *k;
  }
  FilterParameters& p = c->controller.filters;
  if (sub.count("--alpha")) p.alpha = f.alpha;
  if (sub.count("--beta")) p.beta = f.beta;
  if (sub.count("--eps")) p.eps = f.eps;
  if (sub.count("--eps0")) p.eps0 = f.eps0;
  if (sub.count("--gamma")) p.gamma = f.gamma;
  if (sub.count("--tau")) p.tau = f.tau;
  if (sub.count("--d")) {
    if (c->design)
      return invalid_input("--d: the design file fixes C_E; set d when designing (ermcsi-design "
                           "synthesize --d)");
    c->controller.d = f.d;
  }
  if (sub.count("--anti-windup")) c->controller.anti_windup = true;
  MracParameters& mrac = c->controller.mrac;
  if (sub.count("--mrac-alpha")) mrac.alpha = f.mrac_alpha;
  if (sub.count("--mrac-beta")) mrac.beta = f.mrac_beta;
  if (sub.count("--mrac-model-scale")) mrac.model_scale = f.mrac_model_scale;
  if (sub.count("--mrac-posture")) {
    auto q = parse_coefficient_list(f.mrac_posture, "--mrac-posture");
    if (!q) return q.error();
    mrac.posture = *q;
  }
  const auto gains = [&](const char* flag, const std::string& text, std::vector<double>* out) -> Status {
    if (!sub.count(flag)) return Status::Ok();
    auto v = parse_coefficient_list(text, flag);
    if (!v) return v.error();
    *out = *v;
    return Status::Ok();
  };
  ERMCSI_RETURN_IF_ERROR(gains("--kp", f.kp, &c->controller.kp));
  ERMCSI_RETURN_IF_ERROR(gains("--ki", f.ki, &c->controller.ki));
  ERMCSI_RETURN_IF_ERROR(gains("--kd", f.kd, &c->controller.kd));
  ERMCSI_RETURN_IF_ERROR(check_controller_flags(sub, c->controller.kind));
  if (sub.count("--duration")) c->scenario.duration = f.duration;
  if (sub.count("--seed")) {
    if (!c->scenario.noise.velocity && !c->scenario.noise.position)
      return invalid_input(fmt::format(
          "--seed: scenario '{}' has no observation noise, so the seed would change nothing (use "
          "a noise scenario, e.g. --scenario paper-noise, or [scenario.noise] in --config)",
          c->scenario.name));
    c->scenario.noise.seed = f.seed;
  }
  if (sub.count("--rtol")) c->simulator.rtol = f.rtol;
  if (sub.count("--sample-rate")) c->simulator.sample_rate = f.sample_rate;
  if (sub.count("--max-wall-seconds")) c->simulator.max_wall_seconds = f.max_wall;
  if (f.check) c->simulator.check_convergence = true;
  if (f.check_sensitivity) c->simulator.check_sensitivity = true;
  // Validate everything before any work (the kinds' unused fields are still checked for NaN).
  if (!c->robot) ERMCSI_RETURN_IF_ERROR(c->scenario.Validate());
  ERMCSI_RETURN_IF_ERROR(c->controller.filters.Validate());
  if (c->controller.kind == ControllerKind::kMrac) {
    const int m = c->robot ? c->robot->dof() : c->scenario.dof();
    if (const Status v = mrac.Validate(m); !v.ok()) {
      // Name the flag the value came from ("--mrac-alpha: ...") when a flag set it.
      std::string msg = v.message();
      for (const char* key : {"alpha", "beta", "posture", "model_scale"}) {
        const std::string field = std::string("mrac.") + key, flag = "--mrac-" + std::string(key);
        std::string dashed = flag;
        std::replace(dashed.begin(), dashed.end(), '_', '-');
        if (msg.rfind(field, 0) == 0 && sub.count(dashed))
          return invalid_input(dashed + msg.substr(field.size()));
      }
      return v;
    }
  }
  ERMCSI_RETURN_IF_ERROR(c->simulator.Validate());
  return Status::Ok();
}

// --paper-report runs the paper's fixed runs: only --seed, --threads, --no-convergence-check,
// --pid-normal, --pid-strict apply; the other flags (and only they) are refused without it.
Status check_mode_flags(const CLI::App& sub, bool paper) {
  const std::vector<std::string> paper_only = {"--threads", "--no-convergence-check",
                                               "--pid-normal", "--pid-strict"};
  for (const CLI::Option* o : sub.get_options()) {
    if (o->count() == 0 || o->get_lnames().empty()) continue;
    const std::string flag = "--" + o->get_lnames().front();
    const bool only_paper =
        std::find(paper_only.begin(), paper_only.end(), flag) != paper_only.end();
    if (paper && !only_paper && flag != "--paper-report" && flag != "--seed")
      return invalid_input(fmt::format("{}: does not apply with --paper-report (it runs the "
                                       "paper's fixed scenarios; only --seed, --threads, "
                                       "--no-convergence-check, --pid-normal and --pid-strict go "
                                       "with it)",
                                       flag));
    if (!paper && only_paper)
      return invalid_input(fmt::format("{}: only applies with --paper-report PATH", flag));
  }
  return Status::Ok();
}

int run_paper(const SimFlags& f, const std::string& command) {
  if (const Status w = check_writable(f.paper_report); !w.ok())
    return cli::report_error(kTool, w.error());
  PaperReproductionOptions o;
  for (auto [path, spec, source] : {std::tuple{&f.pid_normal, &o.pid_normal, &o.pid_normal_source},
                                    std::tuple{&f.pid_strict, &o.pid_strict, &o.pid_strict_source}}) {
    if (path->empty()) continue;
    auto tuned = load_tuned_controller(*path);
    if (!tuned) return cli::report_error(kTool, tuned.error());
    *spec = *tuned;
    *source = std::filesystem::path(*path).filename().string();
  }
  if (const Status v = o.Validate(); !v.ok()) return cli::report_error(kTool, v.error());
  o.threads = f.threads;
  o.check_convergence = !f.no_convergence;
  o.seed = f.seed;
  auto paper = reproduce_paper(o);
  if (!paper) return cli::report_error(kTool, paper.error());
  const Status st =
      write_report_bundle(paper_simulation_report_files(*paper, f.paper_report, command));
  if (!st.ok()) return cli::report_error(kTool, st.error());
  for (const ClaimVerdict& c : paper->claims)
    std::cout << fmt::format("{}: {}{}\n  {}\n", to_string(c.verdict), c.claim,
                             c.controller.empty() ? "" : " [" + c.controller + "]", c.measured);
  std::cout << fmt::format("wrote {} ({:.1f} s)\n", f.paper_report, paper->wall_seconds);
  return cli::kExitOk;
}

// The stepinfo characteristics of every joint; nullopt (with a note on stderr) if not measurable.
std::optional<nlohmann::json> step_response(const SimulationResult& r, const ClosedLoopSpec& spec) {
  const StepInfoOptions options;
  auto steps = trajectory_step_response(r.trajectory, spec.scenario.reference, options);
  if (!steps) {
    std::fprintf(stderr, "%s: warning: no step response: %s\n", kTool, steps.message().c_str());
    return std::nullopt;
  }
  return step_response_json(*steps, options);
}

// One line per joint: the worst case over its reference steps.
std::string step_response_text(const nlohmann::json& steps) {
  const auto num = [](const nlohmann::json& v, const char* unit) {
    return v.is_number() ? fmt::format("{:.4g}{}", v.get<double>(), unit) : std::string("n/a");
  };
  std::string out = "step response (theta vs r; rise 10-90 %, settling 2 %, worst step):\n";
  for (const auto& joint : steps["joints"]) {
    const auto& s = joint["summary"];
    out += fmt::format("  joint {}: {} steps, {} settled, rise {}, settling {}, overshoot {}, "
                       "|e_ss| {}\n",
                       joint["joint"].get<int>(), s["steps"].get<int>(), s["settled"].get<int>(),
                       num(s["max_rise_time"], " s"), num(s["max_settling_time"], " s"),
                       num(s["max_overshoot_percent"], " %"),
                       num(s["max_abs_steady_state_error"], " rad"));
  }
  return out;
}

// --csv-period: the CSV keeps every k-th recorded sample, so the period must be k output
// intervals (k = 1, 2, ...); anything else would need interpolation the recording does not do.
Expected<int> csv_stride(const SimFlags& f, const CLI::App& sub, double output_interval) {
  if (!sub.count("--csv-period")) return 1;
  if (f.csv.empty())
    return invalid_input("--csv-period: needs --csv FILE (it sets that file's sample period)");
  const double ratio = f.csv_period / output_interval;
  const double k = std::round(ratio);
  if (!std::isfinite(f.csv_period) || !(f.csv_period > 0.0) || k < 1.0 || k > 1e9 ||
      std::abs(ratio - k) > 1e-9 * k)
    return invalid_input(fmt::format(
        "--csv-period: {} s is not a positive multiple of the output interval {} s (allowed: "
        "k × {} s, k = 1, 2, ...)",
        f.csv_period, output_interval, output_interval));
  return static_cast<int>(k);
}

int run_simulate(const SimFlags& f, const CLI::App& sub, const std::string& command) {
  if (const Status s = check_mode_flags(sub, sub.count("--paper-report") > 0); !s.ok())
    return cli::report_error(kTool, s.error());
  if (!f.paper_report.empty() && !f.mat.empty())
    return cli::report_error(kTool, invalid_input("--mat: writes one run; not with --paper-report"));
  if (!f.paper_report.empty()) return run_paper(f, command);
  SimulationConfig c;
  if (!f.config.empty()) {
    if (const Status s = load_simulation_config(f.config, &c); !s.ok())
      return cli::report_error(kTool, s.error());
  }
  if (const Status s = apply_flags(f, sub, &c); !s.ok()) return cli::report_error(kTool, s.error());
  const Expected<int> stride = csv_stride(f, sub, c.simulator.output_interval);
  if (!stride) return cli::report_error(kTool, stride.error());
  for (const std::string* p : {&f.csv, &f.report, &f.mat})
    if (!p->empty())
      if (const Status w = check_writable(*p); !w.ok()) return cli::report_error(kTool, w.error());
  // Recorded always: the step-response characteristics are measured on it (recording only
  // samples CVODE's interpolant; the integration is the same).
  c.simulator.record_trajectory = true;
  auto spec = closed_loop_spec(c);
  if (!spec) return cli::report_error(kTool, spec.error());
  auto r = simulate(*spec, c.simulator);
  if (!r) return cli::report_error(kTool, r.error());
  if (!r->completed()) {
    if (f.json) std::cout << simulation_json(*r).dump(2) << "\n";
    return cli::report_error(kTool, r->outcome().error());
  }
  if (!f.csv.empty())
    if (const Status s = write_simulation_csv(f.csv, *r, *stride); !s.ok())
      return cli::report_error(kTool, s.error());
  if (!f.mat.empty()) {
    auto vars = simulation_mat_variables(*r);
    const Status s = vars ? write_mat_file(f.mat, *vars) : vars.status();
    if (!s.ok()) return cli::report_error(kTool, s.error());
  }
  if (!f.report.empty())
    if (const Status s = write_report_bundle(simulation_report_files(
            *r, c.scenario, c.controller, c.simulator, f.report, command));
        !s.ok())
      return cli::report_error(kTool, s.error());
  const std::optional<nlohmann::json> steps = step_response(*r, *spec);
  if (f.json) {
    nlohmann::json j = simulation_json(*r);
    if (steps) j["step_response"] = *steps;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << r->FullReport();
    if (steps) std::cout << step_response_text(*steps);
  }
  return cli::kExitOk;
}

}  // namespace

namespace ermcsi::cli {

std::function<int()> add_simulate_command(CLI::App& app, const std::string& command) {
  auto f = std::make_shared<SimFlags>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Simulate the closed loop (arm, reference model, controller) with CVODE");
  sub->add_option("--config", f->config, "TOML file ([scenario], [controller], [simulator])");
  sub->add_option("--robot", f->robot,
                  "URDF file of the arm (default: the paper's two-link arm, closed form)");
  sub->add_option("--base", f->base, "--robot: first link of the chain (default: the root)");
  sub->add_option("--tip", f->tip, "--robot: last link of the chain (default: the single leaf)");
  sub->add_option("--payload", f->payload, "--robot: point mass at the tip in kg, [0, inf)");
  sub->add_option("--design", f->design,
                  "design JSON of 'ermcsi-design synthesize --json' (default: the paper design "
                  "for the robot's joints)");
  sub->add_option("--scenario", f->scenario,
                  "paper-normal | paper-strict | paper-strict-slow | paper-noise | paper-windup; "
                  "with --robot: point-to-point (default) | point-to-point-noise | hold");
  sub->add_option("--reference-csv", f->reference_csv,
                  "reference r(t) from a CSV file with header t,r1..rm (PCHIP interpolation)");
  sub->add_option("--q0", f->q0, "initial joint angles in rad, one per joint (q1,...,qm)");
  sub->add_option("--controller", f->controller, "type1 | type2 | ermcsi | mcs | mrac | pid | off");
  sub->add_option("--alpha", f->alpha, "α of eq. (21), > 0 (default 1e7)");
  sub->add_option("--beta", f->beta, "β of eq. (21), > 0 (default 1e9)");
  sub->add_option("--eps", f->eps, "ε of eq. (21), >= 0 (default 0.1)");
  sub->add_option("--eps0", f->eps0, "ε0 of eq. (8), >= 0 (default 0.1)");
  sub->add_option("--gamma", f->gamma, "γ of eq. (22) in s, > 0 (default 0.01)");
  sub->add_option("--tau", f->tau, "τ of eq. (22), > 0 (default √2)");
  sub->add_option("--d", f->d, "d of the compensator, eq. (20), > 0.5 (default 1)");
  sub->add_option("--kp", f->kp, "PID proportional gains, one per joint (K1,K2); --controller pid");
  sub->add_option("--ki", f->ki, "PID integral gains, one per joint; --controller pid");
  sub->add_option("--kd", f->kd, "PID derivative gains, one per joint; --controller pid");
  sub->add_flag("--anti-windup", f->anti_windup, "PID: conditional integration; --controller pid");
  sub->add_option("--mrac-alpha", f->mrac_alpha,
                  "MRAC: α of the δK, δK_r laws of eq. (3), (0, 1e12] (default 1000)");
  sub->add_option("--mrac-beta", f->mrac_beta,
                  "MRAC: β of the δK, δK_r laws of eq. (3), (0, 1e12] (default 100)");
  sub->add_option("--mrac-posture", f->mrac_posture,
                  "MRAC: posture q* in rad where the a-priori inertia M(q*) is taken, one per joint "
                  "(default: θ(0))");
  sub->add_option("--mrac-model-scale", f->mrac_model_scale,
                  "MRAC: a-priori model = s times the robot's inertia and damping, (0, 1e3] "
                  "(default 1)");
  sub->add_option("--duration", f->duration, "simulated time in s, (0, 1e6]");
  sub->add_option("--seed", f->seed, "noise seed, [0, 2^64 - 1] (default 1); noise scenarios only")
      ->check(cli::unsigned_integer());
  sub->add_option("--rtol", f->rtol, "CVODE relative tolerance, (0, 1e-2] (default 1e-12)");
  sub->add_option("--sample-rate", f->sample_rate,
                  "controller rate in Hz with zero-order hold (default 0 = continuous)");
  sub->add_option("--max-wall-seconds", f->max_wall, "wall-time limit in s (0 = none)");
  sub->add_flag("--check-convergence", f->check,
                "rerun 100x tighter and report the largest θ difference");
  sub->add_flag("--check-sensitivity", f->check_sensitivity,
                "rerun with θ1(0) moved by 1e-10 rad and report the largest θ difference (with "
                "--check-convergence: between the two tighter runs)");
  sub->add_flag("--json", f->json,
                "print metrics, solver statistics and the per-joint step-response "
                "characteristics (stepinfo: rise, settling, overshoot, peak, e_ss) as JSON");
  sub->add_option("--csv", f->csv,
                  "write the 1 ms time series as CSV; the header carries units, "
                  "\"t [s],r1 [rad],...,u1 [N m],...\"; values in the shortest form that "
                  "reads back to the same double");
  sub->add_option("--csv-period", f->csv_period,
                  "sample period of the --csv file in s: a positive multiple of the output "
                  "interval (default: the output interval, 1 ms)");
  sub->add_option("--report", f->report, "write a Markdown report with SVG plots");
  sub->add_option("--mat", f->mat,
                  "write the 1 ms time series to a MATLAB MAT-file (v5): trajectory (the CSV's "
                  "columns), columns and units (cell arrays of names and units)");
  sub->add_option("--paper-report", f->paper_report,
                  "run the paper's Figs. 5-9 and write this Markdown report (only --seed, "
                  "--threads, --no-convergence-check go with it; other flags are refused)");
  sub->add_option("--threads", f->threads, "concurrent runs for --paper-report (default 2)");
  sub->add_option("--pid-normal", f->pid_normal,
                  "--paper-report: the PID of Fig. 5 from 'ermcsi-tune run --controller pid --json' "
                  "(default: our hand-picked gains)");
  sub->add_option("--pid-strict", f->pid_strict,
                  "--paper-report: the PID of Fig. 6 (strict limits), likewise");
  sub->add_flag("--no-convergence-check", f->no_convergence,
                "--paper-report without the 100x tighter reruns");
  return [f, sub, command]() { return run_simulate(*f, *sub, command); };
}

}  // namespace ermcsi::cli
