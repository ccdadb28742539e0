// ermcsi-verify: exact frequency-domain verdicts for the two conditions of section III-D.
//   filter: output strict passivity of adaptive gain filters (Proposition, eqs. 18-19, 21-22)
//   spr:    strict positive realness of the design's triple {Ā, B_E, C_E} (eqs. 14-15)
// Thin main: parse flags, validate everything, call the library, print, map to exit codes.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "cli_common.h"
#include "ermcsi/core/checks.h"
#include "ermcsi/core/file_io.h"
#include "ermcsi/core/mat_file.h"
#include "ermcsi/core/parse.h"
#include "ermcsi/design/compensator.h"
#include "ermcsi/report/filter_report.h"
#include "ermcsi/sim/scenario.h"
#include "ermcsi/verify/osp_conditions.h"
#include "ermcsi/verify/paper_filters.h"
#include "ermcsi/verify/passivity.h"
#include "ermcsi/verify/spr.h"
#include <nlohmann/json.hpp>

namespace {

using namespace ermcsi;
constexpr const char* kTool = "ermcsi-verify";

struct FilterFlags {
  std::string num, den, name = "G", type, band, report;
  FilterParameters params;
  bool json = false;
};

// "wmin,wmax" in rad/s; the upper edge may be "inf".
Expected<std::pair<double, double>> parse_band(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos)
    return invalid_input(fmt::format("--band: '{}' is not 'wmin,wmax' (rad/s)", text));
  auto lo = parse_number(text.substr(0, comma), "--band wmin");
  if (!lo) return lo.error();
  const std::string hi_text = text.substr(comma + 1);
  double hi = std::numeric_limits<double>::infinity();
  if (hi_text != "inf") {
    auto h = parse_number(hi_text, "--band wmax");
    if (!h) return h.error();
    hi = *h;
  }
  if (!(*lo >= 0.0))
    return invalid_input(fmt::format("--band wmin: value {} is outside the allowed range [0, wmax)",
                                     format_number(*lo)));
  if (!(hi > *lo))
    return invalid_input(fmt::format("--band wmax: value {} must be greater than wmin = {}",
                                     format_number(hi), format_number(*lo)));
  return std::make_pair(*lo, hi);
}

int run_filter(const FilterFlags& f, const CLI::App& sub, const std::string& command) {
  // Validate all input before any work; nothing is written on bad input.
  const bool by_type = sub.count("--type") > 0;
  const bool by_coeffs = sub.count("--num") > 0 || sub.count("--den") > 0;
  if (by_type == by_coeffs)
    return cli::report_error(kTool, invalid_input("filter: give either --type 1|2|pi or both --num and --den"));
  if (!by_type) {
    for (const char* flag : {"--alpha", "--beta", "--eps", "--eps0", "--gamma", "--tau"})
      if (sub.count(flag) > 0)
        return cli::report_error(kTool, invalid_input(fmt::format("filter: {} needs --type", flag)));
  } else {
    // Parameters the chosen filter pair does not contain are refused, not ignored.
    const auto type = parse_filter_type(f.type, "--type");
    if (!type) return cli::report_error(kTool, type.error());
    Status unused = cli::reject_flags(sub, {"--name"}, "names a --num/--den filter only");
    if (unused.ok() && *type != FilterType::kType2)
      unused = cli::reject_flags(sub, {"--gamma", "--tau"},
                                 "does not apply to --type " + f.type +
                                     " (γ, τ are type 2's G_P, eq. 22)");
    if (unused.ok() && *type == FilterType::kPi)
      unused = cli::reject_flags(sub, {"--eps"},
                                 "does not apply to --type pi (its PI law has no leak ε)");
    if (!unused.ok()) return cli::report_error(kTool, unused.error());
  }
  FilterCheckOptions options;
  if (!f.band.empty()) {
    auto b = parse_band(f.band);
    if (!b) return cli::report_error(kTool, b.error());
    options.band = *b;
  }
  if (!f.report.empty())
    if (auto st = check_writable(f.report); !st.ok()) return cli::report_error(kTool, st.error());

  FilterRun run;
  run.command = command;
  std::vector<TransferFunction> filters;
  if (by_type) {
    auto type = parse_filter_type(f.type, "--type");
    if (!type) return cli::report_error(kTool, type.error());
    auto pair = paper_filter_pair(*type, f.params);
    if (!pair) return cli::report_error(kTool, pair.error());
    auto closed = closed_form_osp(*type, f.params);
    if (!closed) return cli::report_error(kTool, closed.error());
    run.type = *type;
    run.parameters = f.params;
    run.closed_form = *closed;
    filters = {pair->G_P, kf_path(pair->G_F, f.params.eps0)};
    if (options.band) {
      // The band is judged against the paper's noisy runs (Fig. 8): their reference model and
      // their zero-order-held velocity noise.
      auto sc = builtin_scenario("paper-noise");
      if (!sc) return cli::report_error(kTool, sc.error());
      auto e = band_evidence(options.band->second, 4.0 / sc->settling_time, sc->zeta,
                             sc->noise.hold);
      if (!e) return cli::report_error(kTool, e.error());
      run.band_evidence = *e;
      run.band_evidence_source = "scenario paper-noise (Fig. 8)";
    }
  } else {
    if (sub.count("--num") == 0 || sub.count("--den") == 0)
      return cli::report_error(kTool, invalid_input("filter: --num and --den go together"));
    auto num = read_coefficient_argument(f.num, "--num");
    if (!num) return cli::report_error(kTool, num.error());
    auto den = read_coefficient_argument(f.den, "--den");
    if (!den) return cli::report_error(kTool, den.error());
    auto g = make_transfer_function(*num, *den, f.name, "--num/--den");
    if (!g) return cli::report_error(kTool, g.error());
    filters = {*g};
  }
  for (const auto& g : filters) {
    auto v = check_filter(g, options);
    if (!v) return cli::report_error(kTool, v.error());
    run.verdicts.push_back(*v);
  }
  if (!f.report.empty())
    if (auto st = write_report_bundle(render_filter_report(run, f.report)); !st.ok())
      return cli::report_error(kTool, st.error());
  std::cout << (f.json ? render_filter_json(run) : render_filter_text(run));
  if (!f.report.empty() && !f.json) std::cout << "report: " << f.report << "\n";
  return run.all_osp() ? cli::kExitOk : cli::kExitVerificationFailed;
}

struct SprFlags {
  int dof = 2;
  double settling_time = 0.3, zeta = 1.0, d = 1.0;
  std::string a_file, b_file, c_file;
  bool json = false;
};

nlohmann::ordered_json finite_or_text(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return nullptr;
  return v > 0 ? "inf" : "-inf";
}

int run_spr(const SprFlags& f, const CLI::App& sub) {
  const int files = static_cast<int>(sub.count("--A") + sub.count("--B") + sub.count("--C"));
  const bool design_flags =
      sub.count("--dof") + sub.count("--settling-time") + sub.count("--zeta") + sub.count("--d") > 0;
  if (files != 0 && files != 3)
    return cli::report_error(kTool, invalid_input("spr: --A, --B and --C go together"));
  if (files == 3 && design_flags)
    return cli::report_error(kTool, invalid_input("spr: give either --A/--B/--C or the design flags "
                                                  "--dof/--settling-time/--zeta/--d, not both"));
  Eigen::MatrixXd A, B, C;
  std::string source;
  if (files == 3) {
    auto a = read_matrix_file(f.a_file);
    if (!a) return cli::report_error(kTool, a.error());
    auto b = read_matrix_file(f.b_file);
    if (!b) return cli::report_error(kTool, b.error());
    auto c = read_matrix_file(f.c_file);
    if (!c) return cli::report_error(kTool, c.error());
    A = *a;
    B = *b;
    C = *c;
    source = fmt::format("matrices from {}, {}, {}", f.a_file, f.b_file, f.c_file);
  } else {
    // The design's triple {Ā, B_E, C_E} (eqs. 14, 15, 20), exactly as ermcsi-design builds it.
    auto design = synthesize(DesignOptions::paper(f.dof, f.settling_time, f.zeta, f.d));
    if (!design) return cli::report_error(kTool, design.error());
    A = design->model.Abar;
    B = design->model.B_E;
    C = design->C_E;
    source = fmt::format("design: dof {}, t_s {} s, zeta {}, d {}", f.dof, format_number(f.settling_time),
                         format_number(f.zeta), format_number(f.d));
  }
  auto matrix = check_spr(A, B, C);
  if (!matrix) return cli::report_error(kTool, matrix.error());
  auto channels = check_spr_channels(A, B, C);
  if (!channels) return cli::report_error(kTool, channels.error());
  // The exact per-channel verdict (decoupled G only) must agree with the matrix check.
  const bool agree = !channels->decoupled || channels->spr() == matrix->spr;
  const bool spr = matrix->spr && agree;

  if (f.json) {
    nlohmann::ordered_json j;
    j["spr"] = spr;
    j["source"] = source;
    j["matrix_check"] = {{"spr", matrix->spr},
                         {"hurwitz", matrix->hurwitz},
                         {"frequency_ok", matrix->frequency_ok},
                         {"limit_ok", matrix->limit_ok},
                         {"grid_points", matrix->grid_points},
                         {"min_eig", finite_or_text(matrix->min_eig)},
                         {"min_eig_omega", finite_or_text(matrix->min_eig_omega)},
                         {"limit_min_eig", finite_or_text(matrix->limit_min_eig)},
                         {"reason", matrix->reason}};
    j["decoupled"] = channels->decoupled;
    j["channels"] = nlohmann::ordered_json::array();
    for (size_t i = 0; i < channels->verdicts.size(); ++i) {
      const auto& v = channels->verdicts[i];
      j["channels"].push_back({{"name", channels->channels[i].name},
                               {"num", channels->channels[i].num},
                               {"den", channels->channels[i].den},
                               {"spr", v.spr},
                               {"relative_degree", v.relative_degree},
                               {"weighted_index", finite_or_text(v.weighted_index.value)},
                               {"weighted_index_frequency", finite_or_text(v.weighted_index.frequency)},
                               {"reason", v.reason}});
    }
    j["agree"] = agree;
    // "source" names the matrix files, and a Linux file name need not be UTF-8, which JSON must
    // be: such bytes are written as U+FFFD instead of failing the dump (a type_error, exit 1).
    std::cout << j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  } else {
    std::cout << "triple {A, B_E, C_E} from " << source << "\n";
    std::cout << "matrix check (spr.h): " << matrix->BriefReport() << "\n";
    if (!channels->decoupled) {
      std::cout << fmt::format("exact per-channel check: not applicable, G is coupled (off-diagonal/diagonal "
                               "numerator ratio {})\n",
                               format_number(channels->coupling));
    } else {
      for (size_t i = 0; i < channels->verdicts.size(); ++i)
        std::cout << fmt::format("exact {}: {}\n", channels->channels[i].name, channels->verdicts[i].reason);
      std::cout << (agree ? "matrix and exact per-channel verdicts agree\n"
                          : "matrix and exact per-channel verdicts DISAGREE\n");
    }
    std::cout << (spr ? "result: SPR\n" : "result: NOT SPR\n");
  }
  return spr ? cli::kExitOk : cli::kExitVerificationFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ermcsi-verify: exact OSP verdicts for adaptive gain filters (section III-D) and "
               "the SPR check of the design triple"};
  app.require_subcommand(1);
  const std::string command = cli::command_line(argc, argv);

  FilterFlags f;
  CLI::App* filter = app.add_subcommand(
      "filter", "Output strict passivity of G(s) (--num/--den) or of the paper's filter pair (--type)");
  filter->add_option("--num", f.num, "numerator coefficients, descending powers of s: \"b_k,...,b_0\" or "
                     "FILE.mat:VARIABLE (a vector)");
  filter->add_option("--den", f.den, "denominator coefficients, descending powers of s: \"a_k,...,a_0\" or "
                     "FILE.mat:VARIABLE (a vector)");
  filter->add_option("--name", f.name, "name of the filter in the output")->capture_default_str();
  filter->add_option("--type", f.type, "the paper's filters: 1 (eq. 21), 2 (eq. 22), pi (Remark 1)");
  filter->add_option("--alpha", f.params.alpha, "alpha of eqs. 21-22, (0, inf)")->capture_default_str();
  filter->add_option("--beta", f.params.beta, "beta of eqs. 21-22, (0, inf)")->capture_default_str();
  filter->add_option("--eps", f.params.eps, "eps of G_F (and type-1 G_P), 1/s, [0, inf)")->capture_default_str();
  filter->add_option("--eps0", f.params.eps0, "eps0 of the x_FE filter, eq. (8), 1/s, [0, inf)")->capture_default_str();
  filter->add_option("--gamma", f.params.gamma, "gamma of type-2 G_P, s, (0, inf)")->capture_default_str();
  filter->add_option("--tau", f.params.tau, "tau of type-2 G_P, (0, inf)")->capture_default_str();
  filter->add_option("--band", f.band, "also give the verdict restricted to wmin,wmax rad/s (wmax may be inf)");
  filter->add_flag("--json", f.json, "print one JSON object instead of text");
  filter->add_option("--report", f.report, "write a Markdown report (and SVG figures beside it) here");

  SprFlags sf;
  CLI::App* spr = app.add_subcommand(
      "spr", "Strict positive realness of the design triple {Abar, B_E, C_E} (section III-D, eqs. 14-15)");
  spr->add_option("--dof", sf.dof, "number of joints m of the paper's design")->capture_default_str();
  spr->add_option("--settling-time", sf.settling_time, "t_s of the reference model, s (omega_n = 4/t_s)")
      ->capture_default_str();
  spr->add_option("--zeta", sf.zeta, "damping ratio of the reference model")->capture_default_str();
  spr->add_option("--d", sf.d, "free parameter d_i of section IV-C, (0.5, inf)")->capture_default_str();
  spr->add_option("--A", sf.a_file, "matrix file or FILE.mat:VARIABLE for A (instead of the design flags)");
  spr->add_option("--B", sf.b_file, "matrix file or FILE.mat:VARIABLE for B");
  spr->add_option("--C", sf.c_file, "matrix file or FILE.mat:VARIABLE for C");
  spr->add_flag("--json", sf.json, "print one JSON object instead of text");

  return cli::run_main(kTool, app, argc, argv, [&]() -> int {
    if (filter->parsed()) return run_filter(f, *filter, command);
    if (spr->parsed()) return run_spr(sf, *spr);
    return cli::kExitBadInput;
  });
}
