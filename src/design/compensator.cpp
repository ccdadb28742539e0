#include "ermcsi/design/compensator.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "ermcsi/core/checks.h"

namespace ermcsi {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

double min_eig(const Eigen::MatrixXd& S) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()),
                                                    Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

std::vector<double> per_joint(const std::vector<double>& v, int m) {
  return v.size() == 1 ? std::vector<double>(static_cast<std::size_t>(m), v[0]) : v;
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double nb = b.norm();
  return nb > 0.0 ? (a - b).norm() / nb : (a - b).norm();
}

}  // namespace

std::string to_string(QChoice q) {
  switch (q) {
    case QChoice::kPaper: return "paper";
    case QChoice::kIdentity: return "identity";
    case QChoice::kExplicit: return "explicit";
  }
  return "?";
}

Status DesignOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(model.Validate());
  const Eigen::Index mn = static_cast<Eigen::Index>(model.dof) * model.order;
  if (d.size() != 1 && d.size() != static_cast<std::size_t>(model.dof))
    return invalid_input(
        fmt::format("d: {} values given, need 1 or dof = {}", d.size(), model.dof));
  for (double di : d) ERMCSI_RETURN_IF_ERROR(require_greater("d", di, 0.5));
  switch (q) {
    case QChoice::kPaper:
      if (model.order != 2 || model.abar)
        return invalid_input(fmt::format(
            "q: 'paper' needs a decoupled second-order model (order 2, no abar), got order {}{}; "
            "use q = identity or a matrix file",
            model.order, model.abar ? " with abar" : ""));
      break;
    case QChoice::kIdentity: break;
    case QChoice::kExplicit: {
      if (q_matrix.rows() != mn || q_matrix.cols() != mn)
        return invalid_input(fmt::format("q: matrix is {}x{}, need dof*order = {} square",
                                         q_matrix.rows(), q_matrix.cols(), mn));
      if (!q_matrix.allFinite()) return invalid_input("q: matrix has a non-finite entry");
      const double asym = (q_matrix - q_matrix.transpose()).norm();
      if (asym > 1e-12 * q_matrix.norm())
        return invalid_input(fmt::format(
            "q: matrix is not symmetric (‖Q − Qᵀ‖_F/‖Q‖_F = {:.3g}, allowed 1e-12)",
            asym / q_matrix.norm()));
      const double lmin = min_eig(q_matrix);
      if (!(lmin > 0.0))
        return invalid_input(fmt::format(
            "q: matrix is not positive definite (λ_min(Q) = {:.6g}, need > 0)", lmin));
      break;
    }
  }
  ERMCSI_RETURN_IF_ERROR(require_greater("condition_warning", condition_warning, 1.0));
  ERMCSI_RETURN_IF_ERROR(
      require_in_range("residual_tolerance", residual_tolerance, 0.0, 1e-3, true, false));
  ERMCSI_RETURN_IF_ERROR(lyapunov.Validate());
  ERMCSI_RETURN_IF_ERROR(spr.Validate());
  if (spr.D) return invalid_input("spr.D: must be unset (the triple {Ā, B_E, C_E} has D = 0)");
  return Status::Ok();
}

DesignOptions DesignOptions::paper(int dof, double settling_time, double zeta, double d) {
  DesignOptions o;
  o.model.dof = dof;
  o.model.order = 2;
  o.model.joints = {JointModelSpec{settling_time, std::nullopt, zeta, {}}};
  o.q = QChoice::kPaper;
  o.d = {d};
  return o;
}

Eigen::MatrixXd paper_Q(const std::vector<double>& wn, const std::vector<double>& d) {
  const int m = static_cast<int>(wn.size());
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  for (int i = 0; i < m; ++i) {
    Q(2 * i, 2 * i) = 2.0 * wn[i];
    Q(2 * i + 1, 2 * i + 1) = 2.0 * (2.0 * d[i] - 1.0) / wn[i];
  }
  return Q;
}

Eigen::MatrixXd paper_closed_form_P(const std::vector<double>& wn, const std::vector<double>& zeta,
                                    const std::vector<double>& d) {
  const int m = static_cast<int>(wn.size());
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  for (int i = 0; i < m; ++i) {
    const double w = wn[i], z = zeta[i], di = d[i];
    P(2 * i, 2 * i) = di / z + 2.0 * z;
    P(2 * i, 2 * i + 1) = P(2 * i + 1, 2 * i) = 1.0 / w;
    P(2 * i + 1, 2 * i + 1) = di / (z * w * w);
  }
  return P;
}

bool DesignResult::all_passed() const {
  return std::all_of(checks.begin(), checks.end(),
                     [](const DesignCheck& c) { return c.passed || c.warning_only; });
}

std::string DesignResult::BriefReport() const {
  return fmt::format(
      "ermcsi-design: m = {}, n = {}, Q = {}: {} (residual {:.3g} relative, condition {:.3g}, "
      "λ_min(P) = {:.6g}); {} of {} checks passed{}",
      model.dof, model.order, to_string(options.q), spr ? "SPR" : "NOT SPR", relative_residual,
      condition, min_eig_P,
      std::count_if(checks.begin(), checks.end(), [](const DesignCheck& c) { return c.passed; }),
      checks.size(), warnings.empty() ? "" : fmt::format(", {} warning(s)", warnings.size()));
}

std::string DesignResult::FullReport() const {
  std::ostringstream os;
  const Eigen::IOFormat fmt(Eigen::FullPrecision, 0, "  ", "\n", "  [", "]");
  os << BriefReport() << "\n\nAbar =\n"
     << model.Abar.format(fmt) << "\n\nB_E =\n"
     << model.B_E.format(fmt) << "\n\nQ =\n"
     << Q.format(fmt) << "\n\nP =\n"
     << P.format(fmt) << "\n\nC_E =\n"
     << C_E.format(fmt) << "\n\nchecks:\n";
  for (std::size_t i = 0; i < checks.size(); ++i) {
    const DesignCheck& c = checks[i];
    os << fmt::format("  {:2}. {:<12} {:<44} value {:<12.6g} bound {:<10.3g} {}\n", i + 1, c.name,
                      c.statement, c.value, c.threshold,
                      c.passed ? "pass" : (c.warning_only ? "WARNING" : "FAIL"));
  }
  for (const std::string& w : warnings) os << "warning: " << w << "\n";
  for (const std::string& n : notes) os << "note: " << n << "\n";
  return os.str();
}

Expected<DesignResult> synthesize(const DesignOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  auto model = build_reference_model(options.model);
  if (!model) return model.error();
  DesignResult r;
  r.options = options;
  r.model = std::move(*model);
  const int m = r.model.dof;
  const Eigen::Index mn = r.model.Abar.rows();
  const std::vector<double> d = per_joint(options.d, m);

  switch (options.q) {
    case QChoice::kPaper: r.Q = paper_Q(r.model.wn, d); break;
    case QChoice::kIdentity: r.Q = Eigen::MatrixXd::Identity(mn, mn); break;
    case QChoice::kExplicit: r.Q = 0.5 * (options.q_matrix + options.q_matrix.transpose()); break;
  }

  auto sol = solve_lyapunov(r.model.Abar, r.Q, options.lyapunov);  // eq. (14)
  if (!sol) return sol.error();
  r.lyapunov = std::move(*sol);
  r.P = r.lyapunov.P;
  r.C_E = r.model.B_E.transpose() * r.P;  // eq. (15), with the transpose
  r.residual = r.lyapunov.residual;
  r.relative_residual = r.lyapunov.relative_residual;
  r.condition = r.lyapunov.condition;
  r.min_eig_P = min_eig(r.P);
  r.min_eig_Q = min_eig(r.Q);
  r.kyp_error = relative_difference(r.P * r.model.B_E, r.C_E.transpose());

  SprCheckOptions spr_options = options.spr;
  spr_options.keep_samples = true;  // the report plots them
  auto verdict = check_spr(r.model.Abar, r.model.B_E, r.C_E, spr_options);
  if (!verdict) return verdict.error();
  r.spr_verdict = std::move(*verdict);
  r.hurwitz = r.spr_verdict.hurwitz;

  // Forward error of a backward-stable solve is about κ ε; 10x margin, never below 1e-13.
  const double accuracy = std::max(1e-13, 10.0 * r.condition * kEps);
  auto add = [&r](std::string name, std::string statement, double value, double threshold,
                  bool passed, bool warning_only = false) {
    r.checks.push_back({std::move(name), std::move(statement), value, threshold, passed,
                        warning_only});
  };
  add("hurwitz", "max Re λ(Ā) < 0", r.spr_verdict.spectral_abscissa, 0.0, r.hurwitz);
  add("Q_pd", "λ_min(Q) > 0", r.min_eig_Q, 0.0, r.min_eig_Q > 0.0);
  add("residual", "‖ĀᵀP + PĀ + Q‖_F / (2‖Ā‖‖P‖ + ‖Q‖) ≤ tol", r.relative_residual,
      options.residual_tolerance, r.relative_residual <= options.residual_tolerance);
  add("symmetry", "‖X − Xᵀ‖_F / ‖X‖_F of the raw solution ≤ tol", r.lyapunov.symmetry_error,
      accuracy, r.lyapunov.symmetry_error <= accuracy);
  const bool well_conditioned = r.condition <= options.condition_warning;
  add("condition", "condition estimate κ ≤ warning level", r.condition, options.condition_warning,
      well_conditioned, true);
  if (!well_conditioned)
    r.warnings.push_back(fmt::format(
        "the Lyapunov problem is ill-conditioned (κ = {:.3g} > {:.3g}): expect about {:.1g} "
        "relative error in P",
        r.condition, options.condition_warning, r.condition * kEps));
  add("P_pd", "λ_min(P) > 0", r.min_eig_P, 0.0, r.min_eig_P > 0.0);
  add("kyp", "‖P B_E − C_Eᵀ‖_F / ‖C_E‖_F ≤ tol (KYP)", r.kyp_error, 1e-14, r.kyp_error <= 1e-14);

  if (options.q == QChoice::kPaper) {
    ClosedFormComparison cf;
    cf.P = paper_closed_form_P(r.model.wn, r.model.zeta, d);
    cf.C_E = r.model.B_E.transpose() * cf.P;  // eq. (20)
    cf.P_relative_error = relative_difference(r.P, cf.P);
    cf.C_E_relative_error = relative_difference(r.C_E, cf.C_E);
    cf.tolerance = accuracy;
    const double worst = std::max(cf.P_relative_error, cf.C_E_relative_error);
    add("closed_form", "P and C_E agree with section IV-C / eq. (20)", worst, cf.tolerance,
        worst <= cf.tolerance);
    r.closed_form = std::move(cf);
  }
  add("spr_freq", "λ_min(He C_E(jωI − Ā)⁻¹B_E) > 0 on the grid", r.spr_verdict.min_eig, 0.0,
      r.spr_verdict.frequency_ok);
  add("spr_limit", "lim ω² λ_min(He G(jω)) = λ_min(B_EᵀQB_E)/2 > 0", r.spr_verdict.limit_min_eig,
      0.0, r.spr_verdict.limit_ok);

  r.spr = r.hurwitz && r.min_eig_P > 0.0 && r.kyp_error <= 1e-14 && r.spr_verdict.spr;
  return r;
}

}  // namespace ermcsi
