// Synthesis of the output error compensator C_E (section III-D, IV-C): solve the Lyapunov
// equation Āᵀ P + P Ā = −Q (eq. 14) and set C_E = B_Eᵀ P (eq. 15 with the transpose the paper
// omits; eq. 20 is the n = 2 closed form).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/design/lyapunov.h"
#include "ermcsi/design/reference_model.h"
#include "ermcsi/verify/spr.h"

namespace ermcsi {

enum class QChoice {
  kPaper,     ///< n = 2 only: Q = 2 diag(ω_n, (2d − 1)/ω_n) per joint (section IV-C), d > 0.5
  kIdentity,  ///< Q = I
  kExplicit,  ///< DesignOptions::q_matrix, symmetric positive definite
};

std::string to_string(QChoice q);  ///< "paper", "identity", "explicit"

struct DesignOptions {
  ReferenceModelOptions model;
  QChoice q = QChoice::kPaper;
  Eigen::MatrixXd q_matrix;      ///< used when q == kExplicit; mn x mn, symmetric, ≻ 0
  std::vector<double> d = {1.0};  ///< d_i of section IV-C, (0.5, inf); one for all or one per joint
  double condition_warning = 1e8;  ///< warn (not fail) when the condition estimate exceeds this, (1, inf)
  /// Pass threshold of the relative Lyapunov residual, (0, 1e-3]. Bartels–Stewart with one
  /// refinement step gives ~1e-16 on any problem the solver accepts.
  double residual_tolerance = 1e-12;
  LyapunovOptions lyapunov;  ///< solver settings
  SprCheckOptions spr;       ///< frequency grid of the SPR check (D must stay unset: B_E, C_E give D = 0)

  Status Validate() const;

  /// The paper's design: m joints, n = 2, t_s, ζ, d for every joint.
  static DesignOptions paper(int dof = 2, double settling_time = 0.3, double zeta = 1.0,
                             double d = 1.0);
};

/// One numbered check of the design, as printed in the report and the JSON.
struct DesignCheck {
  std::string name;       ///< short id, e.g. "hurwitz", "kyp"
  std::string statement;  ///< what is checked, e.g. "max Re λ(Ā) < 0"
  double value = 0.0;     ///< the measured number
  double threshold = 0.0; ///< the bound it is compared with
  bool passed = false;
  bool warning_only = false;  ///< a failure here warns but does not fail the design
};

/// The closed form of section IV-C (n = 2, Q = paper): P and C_E of eq. (20) from ω_n, ζ, d.
struct ClosedFormComparison {
  Eigen::MatrixXd P;    ///< closed-form P
  Eigen::MatrixXd C_E;  ///< eq. (20)
  double P_relative_error = 0.0;    ///< ‖P − P_cf‖_F / ‖P_cf‖_F
  double C_E_relative_error = 0.0;  ///< ‖C_E − C_E,cf‖_F / ‖C_E,cf‖_F
  double tolerance = 0.0;           ///< max(1e-13, 10 κ ε)
};

/// Closed-form P of section IV-C for joints with ω_n, ζ and d (each of size m).
Eigen::MatrixXd paper_closed_form_P(const std::vector<double>& wn, const std::vector<double>& zeta,
                                    const std::vector<double>& d);
/// Q of section IV-C: 2 diag(ω_n, (2d − 1)/ω_n) per joint.
Eigen::MatrixXd paper_Q(const std::vector<double>& wn, const std::vector<double>& d);

/// The design and its evidence (filled by synthesize; see design/checks in the report).
struct DesignResult {
  DesignOptions options;  ///< the validated inputs
  ReferenceModel model;
  Eigen::MatrixXd Q;    ///< mn x mn
  Eigen::MatrixXd P;    ///< mn x mn, solution of eq. (14)
  Eigen::MatrixXd C_E;  ///< m x mn, eq. (15)/(20)

  double residual = 0.0;           ///< ‖ĀᵀP + PĀ + Q‖_F
  double relative_residual = 0.0;  ///< residual / (2‖Ā‖_F‖P‖_F + ‖Q‖_F)
  double condition = 0.0;          ///< condition estimate of the Lyapunov operator
  double min_eig_P = 0.0;          ///< λ_min(P)
  bool hurwitz = false;
  bool spr = false;                ///< all SPR checks passed
  LyapunovSolution lyapunov;       ///< solver output incl. sep, symmetry error
  double min_eig_Q = 0.0;          ///< λ_min(Q)
  double kyp_error = 0.0;          ///< ‖P B_E − C_Eᵀ‖_F / ‖C_E‖_F
  SprVerdict spr_verdict;          ///< frequency-domain SPR check of {Ā, B_E, C_E}
  std::optional<ClosedFormComparison> closed_form;  ///< n = 2 and Q = paper only
  std::vector<DesignCheck> checks;  ///< every check, numbered in order
  std::vector<std::string> warnings;
  /// Defaults chosen for the caller ("Q = I: ..."), printed as "note:" lines; set by the caller
  /// that chose them (the config layer), not by synthesize.
  std::vector<std::string> notes;

  bool all_passed() const;  ///< every non-warning check passed

  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Validates `options`, builds the model, solves eq. (14), forms C_E, and runs every check.
Expected<DesignResult> synthesize(const DesignOptions& options);

}  // namespace ermcsi
