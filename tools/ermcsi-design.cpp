// ermcsi-design synthesize: the reference model, the Lyapunov solve (eq. 14) and the
// compensator C_E (eqs. 15, 20), with every check. Defaults reproduce the paper (section IV).
// ermcsi-design lyap: a plain Lyapunov solve Aᵀ P + P A = −Q (MATLAB's lyap(A', Q)).
#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "cli_common.h"
#include "ermcsi/robot/urdf_robot.h"
#include "ermcsi/config/design_config.h"
#include "ermcsi/core/file_io.h"
#include "ermcsi/core/parse.h"
#include "ermcsi/design/compensator.h"
#include "ermcsi/design/lyapunov.h"
#include "ermcsi/report/design_report.h"
#include "ermcsi/report/mat_export.h"

namespace {

using namespace ermcsi;

constexpr const char* kTool = "ermcsi-design";

struct Flags {
  std::string config, abar, q, report, robot, base, tip, mat;
  int dof = 0, order = 0;
  std::string settling_time, wn, zeta, coeffs, d;
  double condition_warning = 0.0;
  bool json = false;
};

Status list_flag(const CLI::App& app, const char* name, const std::string& text,
                 std::optional<std::vector<double>>* out) {
  if (app.count(name) == 0) return Status::Ok();
  auto v = parse_coefficient_list(text, name);
  if (!v) return v.error();
  *out = std::move(*v);
  return Status::Ok();
}

Expected<DesignOverrides> flag_layer(const CLI::App& app, const Flags& f) {
  DesignOverrides layer;
  layer.field_prefix = "--";
  if (app.count("--dof")) layer.dof = f.dof;
  if (app.count("--robot")) {
    ChainOptions chain;
    chain.base = f.base;
    chain.tip = f.tip;
    auto robot = load_urdf(f.robot, chain);
    if (!robot) return robot.error();
    if (app.count("--dof") && f.dof != robot->dof())
      return invalid_input(fmt::format("--dof: {} differs from the {} joints of the robot '{}' "
                                       "(--robot gives m; leave --dof out)",
                                       f.dof, robot->dof(), robot->name()));
    layer.dof = robot->dof();
  }
  for (const char* flag : {"--base", "--tip"})
    if (app.count(flag) && !app.count("--robot"))
      return invalid_input(fmt::format("{}: needs --robot FILE.urdf", flag));
  if (app.count("--order")) layer.order = f.order;
  ERMCSI_RETURN_IF_ERROR(list_flag(app, "--settling-time", f.settling_time, &layer.settling_time));
  ERMCSI_RETURN_IF_ERROR(list_flag(app, "--wn", f.wn, &layer.wn));
  ERMCSI_RETURN_IF_ERROR(list_flag(app, "--zeta", f.zeta, &layer.zeta));
  ERMCSI_RETURN_IF_ERROR(list_flag(app, "--coeffs", f.coeffs, &layer.coeffs));
  ERMCSI_RETURN_IF_ERROR(list_flag(app, "--d", f.d, &layer.d));
  if (app.count("--abar")) layer.abar_path = f.abar;
  if (app.count("--q")) layer.q = f.q;
  if (app.count("--condition-warning")) layer.condition_warning = f.condition_warning;
  return layer;
}

int synthesize_command(const CLI::App& app, const Flags& f, const std::string& command) {
  // Refuse an unwritable report path before any work.
  if (!f.report.empty())
    for (const std::string& path : {f.report, design_report_svg_path(f.report)}) {
      const Status writable = check_writable(path);
      if (!writable) return cli::report_error(kTool, writable.error());
    }
  if (!f.mat.empty())
    if (const Status w = check_writable(f.mat); !w) return cli::report_error(kTool, w.error());
  DesignOptions options = DesignOptions::paper();
  bool d_given = app.count("--d") > 0;
  std::optional<DesignOverrides> file;
  if (!f.config.empty()) {
    auto read = read_design_overrides(f.config);
    if (!read) return cli::report_error(kTool, read.error());
    file = std::move(*read);
    d_given = d_given || file->d.has_value();
    const Status s = apply_design_overrides(*file, &options);
    if (!s) return cli::report_error(kTool, s.error());
  }
  auto flags = flag_layer(app, f);
  if (!flags) return cli::report_error(kTool, flags.error());
  const Status s = apply_design_overrides(*flags, &options);
  if (!s) return cli::report_error(kTool, s.error());
  std::vector<const DesignOverrides*> layers{&*flags};
  if (file) layers.insert(layers.begin(), &*file);
  std::vector<std::string> notes;
  if (const Status d = resolve_design_defaults(layers, &options, &notes); !d)
    return cli::report_error(kTool, d.error());
  if (d_given && options.q != QChoice::kPaper)
    return cli::report_error(
        kTool, invalid_input(fmt::format("--d: d is only used with --q paper (Q is '{}' here)",
                                         to_string(options.q))));

  auto result = synthesize(options);
  if (!result) return cli::report_error(kTool, locate_design_error(result.error(), layers));
  result->notes = notes;

  // The report first: if it cannot be written, the run is an error and prints no result.
  if (!f.report.empty()) {
    const Status w = write_report_bundle(design_report_files(*result, f.report, command));
    if (!w) return cli::report_error(kTool, w.error());
  }
  if (!f.mat.empty())
    if (const Status w = write_mat_file(f.mat, design_mat_variables(*result)); !w)
      return cli::report_error(kTool, w.error());
  if (f.json)
    std::cout << design_result_json(*result).dump(2) << "\n";
  else
    std::cout << result->FullReport();
  if (!result->spr || !result->all_passed()) {
    std::string reason;
    for (const auto& c : result->checks)
      if (!c.passed && !c.warning_only) reason += (reason.empty() ? "" : ", ") + c.name;
    std::fprintf(stderr, "%s: verification failed: {Ā, B_E, C_E} is %s (failed: %s)\n", kTool,
                 result->spr ? "SPR but a check failed" : "not SPR",
                 reason.empty() ? result->spr_verdict.reason.c_str() : reason.c_str());
    return cli::kExitVerificationFailed;
  }
  return cli::kExitOk;
}

struct LyapFlags {
  std::string a, q;
  double residual_tolerance = 1e-12;
  bool json = false;
};

// Exit 0: A Hurwitz and the residual within tolerance; 1: A not Hurwitz, the residual too large,
// or the equation singular (λ_i + λ_j ≈ 0); 2: bad input (unreadable or malformed matrix, sizes,
// non-finite entries, Q not symmetric).
int lyap_command(const CLI::App& sub, const LyapFlags& f) {
  auto A = read_matrix_argument(f.a, "--A");
  if (!A) return cli::report_error(kTool, A.error());
  auto Q = read_matrix_argument(f.q, "--Q");
  if (!Q) return cli::report_error(kTool, Q.error());
  LyapOptions options;
  if (sub.count("--residual-tolerance")) options.residual_tolerance = f.residual_tolerance;
  auto r = lyap(*A, *Q, options);
  if (!r) return cli::report_error(kTool, r.error());
  if (f.json)
    std::cout << lyap_result_json(*r, *A, *Q).dump(2) << "\n";
  else
    std::cout << r->FullReport();
  if (!r->passed()) {
    std::fprintf(stderr, "%s: verification failed: %s\n", kTool, r->reason.c_str());
    return cli::kExitVerificationFailed;
  }
  return cli::kExitOk;
}

CLI::App* add_lyap(CLI::App& app, LyapFlags& f) {
  CLI::App* sub = app.add_subcommand(
      "lyap",
      "Solve Aᵀ P + P A = −Q for P (Bartels–Stewart): MATLAB's P = lyap(A', Q), python-control's "
      "lyap(A.T, Q). Prints P, the residual, a condition estimate and a forward-error bound. "
      "Exit 0: A Hurwitz and residual within tolerance; 1: A not Hurwitz, residual too large, or "
      "λ_i + λ_j ≈ 0 (singular); 2: bad input (incl. Q not symmetric).");
  sub->add_option("--A", f.a, "n x n matrix: a file, or MATLAB brackets \"[0 1; -4 -4]\"")
      ->required();
  sub->add_option("--Q", f.q, "n x n symmetric matrix: a file, or \"[1 0; 0 1]\"")->required();
  sub->add_option("--residual-tolerance", f.residual_tolerance,
                  "pass threshold of the relative residual, (0, 1e-3] (default 1e-12)");
  sub->add_flag("--json", f.json, "print one JSON object on stdout instead of the text summary");
  return sub;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ermcsi-design: synthesize the output error compensator C_E of the generalized "
               "Er-MCSI controller (Lyapunov equation, eqs. 14, 15, 20) and prove {Ā, B_E, C_E} "
               "SPR (synthesize), or solve a plain Lyapunov equation (lyap). Exit 0: SPR / "
               "Hurwitz and every check passed; 1: a check failed; 2: bad input."};
  app.require_subcommand(1);
  CLI::App* syn = app.add_subcommand(
      "synthesize", "Build the reference model, solve Āᵀ P + P Ā = −Q and form C_E = B_Eᵀ P. "
                    "Defaults reproduce the paper: m = 2, n = 2, t_s = 0.3 s, ζ = 1, Q = paper, d = 1.");
  Flags f;
  syn->add_option("--config", f.config, "TOML file with a [design] table; flags override it")
      ->check(CLI::ExistingFile);
  syn->add_option("--dof", f.dof, "m, number of joints [1, 64] (default 2)");
  syn->add_option("--order", f.order, "n, order of each joint block [1, 16] (default 2)");
  syn->add_option("--settling-time", f.settling_time,
                  "t_s [s] > 0, one for all joints or 'a,b,...' per joint; ω_n = 4/t_s (n = 2)");
  syn->add_option("--wn", f.wn, "ω_n [rad/s] > 0 instead of --settling-time (n = 2), or per joint");
  syn->add_option("--zeta", f.zeta, "damping ratio ζ > 0 (default 1), or per joint");
  syn->add_option("--coeffs", f.coeffs,
                  "\"1,a_n,...,a_1\" or \"[1 a_n ... a_1]\": characteristic polynomial "
                  "sⁿ + a_n sⁿ⁻¹ + … + a_1 of every joint in descending powers of s, leading 1 "
                  "included, as MATLAB writes it (\"1,2,100\" is s² + 2s + 100); n = entries − 1; "
                  "a leading coefficient other than 1 is refused");
  syn->add_option("--abar", f.abar,
                  "matrix file or FILE.mat:VARIABLE with a full Hurwitz mn x mn Ā (coupled model)");
  syn->add_option("--q", f.q,
                  "paper | identity | FILE | FILE.mat:VARIABLE (symmetric positive definite); "
                  "default paper for n = 2 joint blocks, identity for other orders and for --abar");
  syn->add_option("--robot", f.robot,
                  "URDF file of the arm: m = its number of actuated joints (base to tip)");
  syn->add_option("--base", f.base, "--robot: first link of the chain (default: the root)");
  syn->add_option("--tip", f.tip, "--robot: last link of the chain (default: the single leaf)");
  syn->add_option("--d", f.d, "d of section IV-C, > 0.5 (default 1), or per joint; --q paper only");
  syn->add_option("--condition-warning", f.condition_warning,
                  "warn when the condition estimate exceeds this (default 1e8)");
  syn->add_flag("--json", f.json, "print one JSON object on stdout instead of the text summary");
  syn->add_option("--report", f.report, "write a Markdown report (and its SVG figure) to PATH");
  syn->add_option("--mat", f.mat,
                  "write Abar, Bbar, B_E, Q, P, C_E to this MATLAB MAT-file (v5)");
  LyapFlags lf;
  CLI::App* ly = add_lyap(app, lf);
  const std::string command = cli::command_line(argc, argv);
  return cli::run_main(kTool, app, argc, argv, [&] {
    if (ly->parsed()) return lyap_command(*ly, lf);
    return synthesize_command(*syn, f, command);
  });
}
