// Synthesis of the output error compensator C_E (section III-D, IV-C): solve the Lyapunov
// equation Āᵀ P + P Ā = −Q (eq. 14) and set C_E = B_Eᵀ P (eq. 15 with the transpose the paper
// omits; eq. 20 is the n = 2 closed form).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/design/reference_model.h"

namespace ermcsi {

enum class QChoice {
  kPaper,     ///< n = 2 only: Q = 2 diag(ω_n, (2d − 1)/ω_n) per joint (section IV-C), d > 0.5
  kIdentity,  ///< Q = I
  kExplicit,  ///< DesignOptions::q_matrix, symmetric positive definite
};

struct DesignOptions {
  ReferenceModelOptions model;
  QChoice q = QChoice::kPaper;
  Eigen::MatrixXd q_matrix;      ///< used when q == kExplicit; mn x mn, symmetric, ≻ 0
  std::vector<double> d = {1.0};  ///< d_i of section IV-C, (0.5, inf); one for all or one per joint
  double condition_warning = 1e8;  ///< warn (not fail) when the condition estimate exceeds this

  Status Validate() const;

  /// The paper's design: m joints, n = 2, t_s, ζ, d for every joint.
  static DesignOptions paper(int dof = 2, double settling_time = 0.3, double zeta = 1.0,
                             double d = 1.0);
};

/// The design and its evidence (filled by synthesize; see design/checks in the report).
struct DesignResult {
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
  std::vector<std::string> warnings;

  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Validates `options`, builds the model, solves eq. (14), forms C_E, and runs every check.
Expected<DesignResult> synthesize(const DesignOptions& options);

}  // namespace ermcsi
