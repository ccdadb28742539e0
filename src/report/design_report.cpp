#include "ermcsi/report/design_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ermcsi/report/svg_plot.h"
#include "ermcsi/report/json_values.h"

namespace ermcsi {
namespace {


nlohmann::json rows(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(json_number(m(i, j)));
    out.push_back(row);
  }
  return out;
}

nlohmann::json list(const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : v) out.push_back(json_number(x));
  return out;
}

std::string joint_model_text(const JointModelSpec& s) {
  if (s.settling_time)
    return fmt::format("t_s = {} s, ζ = {} (ω_n = 4/t_s)", fmt_sig(*s.settling_time),
                       fmt_sig(s.zeta));
  if (s.wn) return fmt::format("ω_n = {} rad/s, ζ = {}", fmt_sig(*s.wn), fmt_sig(s.zeta));
  std::string c;
  for (std::size_t k = 0; k < s.coeffs.size(); ++k)
    c += (k ? ", " : "") + fmt_sig(s.coeffs[k]);
  return "coeffs [1, ā_n, …, ā_1] (descending powers of s) = [" + c + "]";
}

std::string verdict(const DesignCheck& c) {
  if (c.passed) return "pass";
  return c.warning_only ? "**warning**" : "**FAIL**";
}

// The weighted measure (1 + (ω/ω_c)²) λ_min(He G(jω)) removes the ω⁻² roll-off that every SPR
// strictly proper G has, so its minimiser is the weakest frequency. When it is constant (the
// paper's d = ζ = 1 design: He G_i(jω) = 1/(ω_n (ω_n² + ω²)) exactly) there is no weakest frequency,
// and a grid minimiser would only be rounding noise: say so, with the constant.
std::string weighted_text(const DesignResult& r) {
  const SprVerdict& v = r.spr_verdict;
  if (!v.weighted_constant())
    return fmt::format("min {} at ω = {} rad/s, max {}", fmt_sig(v.min_weighted_eig, 6),
                       fmt_sig(v.min_weighted_omega, 6), fmt_sig(v.max_weighted_eig, 6));
  std::string s = fmt::format(
      "constant: {} at every grid point (relative spread {}), so λ_min(He G(jω)) = {}/(1 + "
      "(ω/ω_c)²) exactly and no frequency is weaker than another",
      fmt_sig(v.min_weighted_eig, 6),
      fmt_sig((v.max_weighted_eig - v.min_weighted_eig) / v.max_weighted_eig, 2),
      fmt_sig(v.min_weighted_eig, 6));
  double wn_max = 0.0;
  for (double w : r.model.wn) wn_max = std::max(wn_max, w);
  // To the 6 digits shown (the measure is itself rounded to ~ε (ω_max/ω_c)², see weighted_constant).
  if (wn_max > 0.0 && std::abs(v.min_weighted_eig * wn_max * wn_max * wn_max - 1.0) < 1e-6)
    s += fmt::format(" (= 1/ω_n³ with ω_n = {} rad/s, as section IV-C's d = ζ = 1 gives)",
                     fmt_sig(wn_max, 6));
  return s;
}

}  // namespace

std::string design_report_svg_path(const std::string& markdown_path) {
  const std::filesystem::path p(markdown_path);
  return (p.parent_path() / (p.stem().string() + "-spr.svg")).string();
}

std::string sliding_surface(const DesignResult& result, int joint, int digits) {
  const int n = result.model.order;
  std::string s = fmt::format("y_E{} =", joint + 1);
  bool first = true;
  for (Eigen::Index j = 0; j < result.C_E.cols(); ++j) {
    const double c = result.C_E(joint, j);
    if (c == 0.0) continue;
    const int owner = static_cast<int>(j) / n, derivative = static_cast<int>(j) % n;
    std::string state = fmt::format("x_PE{}", owner + 1);
    if (derivative == 1) state += "'";
    if (derivative == 2) state += "''";
    if (derivative > 2) state += fmt::format("^({})", derivative);
    const std::string mag = fmt_sig(std::abs(c), digits);
    s += first ? fmt::format(" {}{} {}", c < 0 ? "−" : "", mag, state)
               : fmt::format(" {} {} {}", c < 0 ? "−" : "+", mag, state);
    first = false;
  }
  if (first) s += " 0";
  return s;
}

nlohmann::json design_result_json(const DesignResult& r) {
  nlohmann::json j;
  const DesignOptions& o = r.options;
  nlohmann::json inputs;
  inputs["dof"] = r.model.dof;
  inputs["order"] = r.model.order;
  inputs["q"] = to_string(o.q);
  inputs["d"] = list(o.d);
  inputs["condition_warning"] = json_number(o.condition_warning);
  inputs["abar_given"] = o.model.abar.has_value();
  nlohmann::json joints = nlohmann::json::array();
  if (!o.model.abar)
    for (const auto& s : o.model.joints) {
      nlohmann::json js;
      js["settling_time"] = s.settling_time ? json_number(*s.settling_time) : nlohmann::json(nullptr);
      js["wn"] = s.wn ? json_number(*s.wn) : nlohmann::json(nullptr);
      js["zeta"] = (s.settling_time || s.wn) ? json_number(s.zeta) : nlohmann::json(nullptr);
      js["coeffs"] = list(s.coeffs);
      joints.push_back(js);
    }
  inputs["joints"] = joints;
  j["inputs"] = inputs;
  j["wn"] = list(r.model.wn);
  j["zeta"] = list(r.model.zeta);
  j["Abar"] = rows(r.model.Abar);
  j["Bbar"] = rows(r.model.Bbar);
  j["B_E"] = rows(r.model.B_E);
  j["Q"] = rows(r.Q);
  j["P"] = rows(r.P);
  j["C_E"] = rows(r.C_E);
  j["residual"] = json_number(r.residual);
  j["relative_residual"] = json_number(r.relative_residual);
  j["condition"] = json_number(r.condition);
  j["condition_method"] = r.lyapunov.condition_method;
  j["sep"] = json_number(r.lyapunov.sep);
  j["symmetry_error"] = json_number(r.lyapunov.symmetry_error);
  j["min_eig_P"] = json_number(r.min_eig_P);
  j["min_eig_Q"] = json_number(r.min_eig_Q);
  j["kyp_error"] = json_number(r.kyp_error);
  j["hurwitz"] = r.hurwitz;
  j["spr"] = r.spr;
  j["all_checks_passed"] = r.all_passed();
  const SprVerdict& v = r.spr_verdict;
  j["spr_check"] = {{"spr", v.spr},
                    {"frequency_ok", v.frequency_ok},
                    {"limit_ok", v.limit_ok},
                    {"spectral_abscissa", json_number(v.spectral_abscissa)},
                    {"grid_points", v.grid_points},
                    {"omega_min", json_number(v.omega_min)},
                    {"omega_max", json_number(v.omega_max)},
                    {"min_eig", json_number(v.min_eig)},
                    {"min_eig_omega", json_number(v.min_eig_omega)},
                    {"min_weighted_eig", json_number(v.min_weighted_eig)},
                    {"min_weighted_omega", json_number(v.min_weighted_omega)},
                    {"max_weighted_eig", json_number(v.max_weighted_eig)},
                    {"weighted_constant", v.weighted_constant()},
                    {"omega_scale", json_number(v.omega_scale)},
                    {"dc_min_eig", json_number(v.dc_min_eig)},
                    {"cb_asymmetry", json_number(v.cb_asymmetry)},
                    {"limit_min_eig", json_number(v.limit_min_eig)},
                    {"reason", v.reason}};
  if (r.closed_form)
    j["closed_form"] = {{"P", rows(r.closed_form->P)},
                        {"C_E", rows(r.closed_form->C_E)},
                        {"P_relative_error", json_number(r.closed_form->P_relative_error)},
                        {"C_E_relative_error", json_number(r.closed_form->C_E_relative_error)},
                        {"tolerance", json_number(r.closed_form->tolerance)}};
  else
    j["closed_form"] = nullptr;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : r.checks)
    checks.push_back({{"name", c.name},
                      {"statement", c.statement},
                      {"value", json_number(c.value)},
                      {"threshold", json_number(c.threshold)},
                      {"passed", c.passed},
                      {"warning_only", c.warning_only}});
  j["checks"] = checks;
  j["warnings"] = r.warnings;
  j["notes"] = r.notes;
  return j;
}

nlohmann::json lyap_result_json(const LyapResult& r, const Eigen::MatrixXd& A,
                                const Eigen::MatrixXd& Q) {
  const LyapunovSolution& s = r.solution;
  nlohmann::json eig = nlohmann::json::array();
  for (Eigen::Index i = 0; i < r.eigenvalues.size(); ++i)
    eig.push_back({json_number(r.eigenvalues(i).real()), json_number(r.eigenvalues(i).imag())});
  nlohmann::json j;
  j["equation"] = "A' P + P A = -Q (MATLAB: P = lyap(A', Q))";
  j["n"] = A.rows();
  j["A"] = rows(A);
  j["Q"] = rows(Q);
  j["P"] = rows(s.P);
  j["eigenvalues_A"] = eig;
  j["spectral_abscissa"] = json_number(r.spectral_abscissa);
  j["hurwitz"] = r.hurwitz;
  j["min_eig_P"] = json_number(r.min_eig_P);
  j["residual"] = json_number(s.residual);
  j["relative_residual"] = json_number(s.relative_residual);
  j["residual_tolerance"] = json_number(r.residual_tolerance);
  j["residual_ok"] = r.residual_ok;
  j["symmetry_error"] = json_number(s.symmetry_error);
  j["sep"] = json_number(s.sep);
  j["condition"] = json_number(s.condition);
  j["condition_method"] = s.condition_method;
  j["forward_error_bound"] = json_number(r.forward_error_bound);
  j["forward_error_bound_rigorous"] = r.forward_error_bound_rigorous;
  j["passed"] = r.passed();
  j["reason"] = r.reason;
  return j;
}

std::vector<ReportFile> design_report_files(const DesignResult& r, const std::string& md_path,
                                            const std::string& command) {
  const DesignOptions& o = r.options;
  const int m = r.model.dof, n = r.model.order;
  const std::string svg_path = design_report_svg_path(md_path);
  std::string md;
  md += "# Output error compensator C_E: Lyapunov design (eqs. 14, 15, 20)\n\n";
  md += fmt::format("Regenerate with:\n\n```\n{}\n```\n\n", command);
  md += fmt::format("**Verdict: {{Ā, B_E, C_E}} is {}**; {} of {} checks passed{}.\n\n",
                    r.spr ? "strictly positive real (SPR)" : "NOT shown to be SPR",
                    std::count_if(r.checks.begin(), r.checks.end(),
                                  [](const DesignCheck& c) { return c.passed; }),
                    r.checks.size(),
                    r.warnings.empty() ? "" : fmt::format(", {} warning(s)", r.warnings.size()));

  md += "## Inputs\n\n";
  std::vector<std::vector<std::string>> in_rows = {
      {"joints m (DOF)", std::to_string(m)},
      {"order n of each joint block", std::to_string(n)},
      {"Q", to_string(o.q) + (o.q == QChoice::kPaper ? " (2 diag(ω_n, (2d − 1)/ω_n) per joint, section IV-C)"
                                                    : "")}};
  if (o.q == QChoice::kPaper) {
    std::string d;
    for (std::size_t k = 0; k < o.d.size(); ++k) d += (k ? ", " : "") + fmt_sig(o.d[k]);
    in_rows.push_back({"d (section IV-C)", d + (o.d.size() == 1 ? " (all joints)" : " (per joint)")});
  }
  if (o.model.abar) {
    in_rows.push_back({"model", "full Ā matrix given (coupled model)"});
  } else if (o.model.joints.size() == 1) {
    in_rows.push_back({"model (all joints)", joint_model_text(o.model.joints[0])});
  } else {
    for (std::size_t k = 0; k < o.model.joints.size(); ++k)
      in_rows.push_back({fmt::format("model joint {}", k + 1), joint_model_text(o.model.joints[k])});
  }
  in_rows.push_back({"condition warning level", fmt_sig(o.condition_warning)});
  md += markdown_table({"setting", "value"}, in_rows) + "\n";
  if (!r.model.wn.empty()) {
    std::vector<std::vector<std::string>> jr;
    for (int i = 0; i < m; ++i)
      jr.push_back({std::to_string(i + 1), fmt_sig(r.model.wn[i], 9), fmt_sig(r.model.zeta[i], 9)});
    md += "Per joint:\n\n" + markdown_table({"joint", "ω_n (rad/s)", "ζ"}, jr) + "\n";
  }

  md += "## Reference model (eq. 6)\n\nĀ (mn × mn):\n\n" + fmt_matrix(r.model.Abar, 9) +
        "\nB̄ (unit DC gain from r_i to x̄_i):\n\n" + fmt_matrix(r.model.Bbar, 9) +
        "\nB_E = diag(b0, …, b0), b0 = [0 … 0 1]ᵀ:\n\n" + fmt_matrix(r.model.B_E, 3) + "\n";

  md += "## Lyapunov equation Āᵀ P + P Ā = −Q (eq. 14)\n\nQ:\n\n" + fmt_matrix(r.Q, 12) +
        "\nP (Bartels–Stewart on the real Schur form, " +
        std::to_string(r.lyapunov.refinement_steps) + " refinement step(s)):\n\n" +
        fmt_matrix(r.P, 15) + "\n";
  md += markdown_table(
            {"quantity", "value"},
            {{"residual ‖ĀᵀP + PĀ + Q‖_F", fmt_sig(r.residual, 3)},
             {"relative residual", fmt_sig(r.relative_residual, 3)},
             {"symmetry error of the raw solution", fmt_sig(r.lyapunov.symmetry_error, 3)},
             {"sep(Āᵀ, −Ā) (" + r.lyapunov.condition_method + ")", fmt_sig(r.lyapunov.sep, 6)},
             {"condition estimate κ = (‖Q‖ + 2‖Ā‖‖P‖)/(sep ‖P‖)", fmt_sig(r.condition, 6)},
             {"λ_min(P)", fmt_sig(r.min_eig_P, 9)},
             {"λ_min(Q)", fmt_sig(r.min_eig_Q, 9)}}) +
        "\n";

  md += "## Compensator C_E = B_Eᵀ P (eq. 15)\n\nThe paper writes C_E = B_E P; the dimensions "
        "(m × mn) need the transpose.\n\n" +
        fmt_matrix(r.C_E, 15) +
        "\nSliding-surface reading of y_E = C_E x_PE (eq. 13; section IV-C): each output is a "
        "sliding surface on the joint's own error and its derivatives.\n\n```\n";
  for (int i = 0; i < m; ++i) md += sliding_surface(r, i, 9) + "\n";
  md += "```\n\n";
  if (o.q == QChoice::kPaper && n == 2)
    md += "Section IV-C predicts y_Ei = (1/ω_ni) x_PEi + (d_i/(ζ_i ω_ni²)) x_PEi'.\n\n";

  md += "## Checks\n\n";
  std::vector<std::vector<std::string>> cr;
  for (std::size_t k = 0; k < r.checks.size(); ++k) {
    const DesignCheck& c = r.checks[k];
    cr.push_back({std::to_string(k + 1), c.name, c.statement, fmt_sig(c.value, 6),
                  fmt_sig(c.threshold, 3), verdict(c)});
  }
  md += markdown_table({"#", "check", "statement", "value", "bound", "verdict"}, cr) + "\n";
  for (const auto& w : r.warnings) md += "- Warning: " + w + "\n";
  for (const auto& n : r.notes) md += "- Note: " + n + "\n";
  if (!r.warnings.empty() || !r.notes.empty()) md += "\n";

  if (r.closed_form) {
    const ClosedFormComparison& cf = *r.closed_form;
    md += "## Closed-form comparison (section IV-C)\n\nP_cf = [[d/ζ + 2ζ, 1/ω_n], [1/ω_n, "
          "d/(ζ ω_n²)]] per joint and C_E of eq. (20):\n\n" +
          fmt_matrix(cf.P, 15) + "\n" +
          markdown_table({"quantity", "value", "tolerance", "verdict"},
                         {{"‖P − P_cf‖_F / ‖P_cf‖_F", fmt_sig(cf.P_relative_error, 3),
                           fmt_sig(cf.tolerance, 3),
                           cf.P_relative_error <= cf.tolerance ? "pass" : "**FAIL**"},
                          {"‖C_E − C_E,cf‖_F / ‖C_E,cf‖_F (eq. 20)",
                           fmt_sig(cf.C_E_relative_error, 3), fmt_sig(cf.tolerance, 3),
                           cf.C_E_relative_error <= cf.tolerance ? "pass" : "**FAIL**"}}) +
          "\nTolerance max(1e-13, 10 κ ε): the forward error of a backward-stable solve.\n\n";
  }

  const SprVerdict& v = r.spr_verdict;
  md += "## SPR of {Ā, B_E, C_E} in the frequency domain\n\n"
        "Definition (Khalil, Lemma 6.1): Ā Hurwitz, He[G(jω)] ≻ 0 for all real ω, and, since "
        "D = 0, lim ω² He[G(jω)] ≻ 0 with G(s) = C_E (sI − Ā)⁻¹ B_E. By the KYP identity the "
        "limit equals B_Eᵀ Q B_E / 2.\n\n";
  md += markdown_table(
            {"quantity", "value"},
            {{"max Re λ(Ā)", fmt_sig(v.spectral_abscissa, 9)},
             {"grid", fmt::format("ω = 0 and {} .. {} rad/s, {} points (incl. |λ_i|, |Im λ_i|)",
                                  fmt_sig(v.omega_min, 4), fmt_sig(v.omega_max, 4),
                                  v.grid_points)},
             {"λ_min(He G(0))", fmt_sig(v.dc_min_eig, 9)},
             {"min over grid of λ_min(He G(jω))",
              fmt::format("{} at ω = {} rad/s{}", fmt_sig(v.min_eig, 6), fmt_sig(v.min_eig_omega, 6),
                          v.min_eig_omega == v.omega_max && v.limit_ok
                              ? " (the grid's upper end: λ_min falls as ω⁻², see the limit row)"
                              : "")},
             {"(1 + (ω/ω_c)²) λ_min(He G(jω)), ω_c = " + fmt_sig(v.omega_scale, 6) + " rad/s",
              weighted_text(r)},
             {"‖C_E B_E − (C_E B_E)ᵀ‖ / ‖C_E B_E‖", fmt_sig(v.cb_asymmetry, 3)},
             {"lim ω² λ_min(He G(jω))", fmt_sig(v.limit_min_eig, 9)},
             {"verdict", v.spr ? "SPR" : "not SPR: " + v.reason}}) +
        "\n";
  md += fmt::format("![λ_min of the Hermitian part over frequency]({})\n",
                    relative_link(md_path, svg_path));

  Plot plot;
  plot.title = "Hermitian part of G(jω) = C_E (jωI − Ā)⁻¹ B_E";
  plot.x_label = fmt::format("ω (rad/s)   (grey dotted: ω_c = {} rad/s)", fmt_sig(v.omega_scale, 4));
  plot.y_label = "eigenvalue (1/s)";
  plot.log_x = plot.log_y = true;
  const bool flat = v.weighted_constant();
  PlotSeries raw{"λ_min(He G(jω))", v.sample_omega, v.sample_min_eig, "#1f77b4", false, false, false};
  PlotSeries limit{"asymptote (lim ω² λ_min) / ω²", {}, {}, "#2ca02c", true, false, false};
  PlotSeries weighted{flat ? fmt::format("(1 + (ω/ω_c)²) λ_min = {} (constant)",
                                         fmt_sig(v.min_weighted_eig, 4))
                           : std::string("(1 + (ω/ω_c)²) λ_min(He G(jω))"),
                      {}, {}, "#ff7f0e", flat, false, false};
  double top = 0.0, bottom = INFINITY;
  for (std::size_t k = 0; k < v.sample_omega.size(); ++k) {
    const double w = v.sample_omega[k];
    weighted.x.push_back(w);
    weighted.y.push_back((1.0 + (w / v.omega_scale) * (w / v.omega_scale)) * v.sample_min_eig[k]);
    top = std::max(top, weighted.y.back());
    if (v.sample_min_eig[k] > 0.0) bottom = std::min(bottom, v.sample_min_eig[k]);
    if (w >= v.omega_scale && v.limit_min_eig > 0.0) {
      limit.x.push_back(w);
      limit.y.push_back(v.limit_min_eig / (w * w));
    }
  }
  plot.series = {raw, weighted, limit};
  // Headroom on the log axis: the weighted measure is the largest curve (and a flat line when
  // constant), which would otherwise be drawn on the frame.
  if (top > 0.0 && std::isfinite(bottom)) {
    plot.y_max = top * 10.0;
    plot.y_min = bottom / 3.0;
  }
  plot.vlines = {v.omega_scale};
  md += flat ? fmt::format(
                   "\nThe orange dashed line is (1 + (ω/ω_c)²) λ_min(He G(jω)): constant at {}, "
                   "so He G(jω) falls exactly as 1/(1 + (ω/ω_c)²) from its DC value and no "
                   "frequency is weaker than another.\n",
                   fmt_sig(v.min_weighted_eig, 6))
             : std::string();
  md += provenance_footer(command);
  return {{svg_path, render_svg(plot)}, {md_path, md}};
}

}  // namespace ermcsi
