// Model-reference adaptive control, eq. (3) of the paper (after Landau's MRAC, its ref. [18]):
//   u = −[K − δK(t)] x + [K_r + δK_r(t)] r,
// fixed gains K, K_r from an a-priori plant model plus adaptive corrections δK, δK_r that the
// paper calls "merely small quantities". What sets it apart from MCS and Er-MCSI is the plant
// knowledge it needs; MracParameters (controllers.h) states it and mrac_nominal_gains computes
// the gains from it.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/design/reference_model.h"
#include "ermcsi/robot/robot_model.h"
#include "ermcsi/sim/controllers.h"

namespace ermcsi {

/// The fixed part of eq. (3) and the model it came from.
struct MracNominalGains {
  Eigen::MatrixXd K;    ///< m x mn, on x = [θ1, θ̇1, …]: N m/rad on θ, N m s/rad on θ̇
  Eigen::MatrixXd K_r;  ///< m x m, on r, N m/rad
  Eigen::MatrixXd M0;   ///< m x m, the a-priori inertia s·M(q*), kg m² (B₀ = M0⁻¹)
  Eigen::MatrixXd D0;   ///< m x m, the a-priori viscous damping s·D, N m s/rad
  std::vector<double> posture;  ///< q* where M0 was evaluated, rad
};

/// Perfect-model-matching gains of the a-priori model ẋ = A₀x + B_E M0⁻¹ u (MracParameters):
/// K = −M0 B_Eᵀ Ā − D0 (θ̇ columns), K_r = M0 B_Eᵀ B̄, so that A₀ − B_E M0⁻¹ K = Ā and
/// B_E M0⁻¹ K_r = B̄. The matching condition needs Ā's and B̄'s rows other than each joint's last
/// to be those of the plant (θ̇ = dθ/dt, no input): a model that breaks it is refused. `robot` is
/// the designer's model (not a perturbed plant); `initial_posture` is used when p.posture is
/// empty. The model must be of order 2 (the arm's state per joint is (θ, θ̇)).
Expected<MracNominalGains> mrac_nominal_gains(const RobotModel& robot, const ReferenceModel& model,
                                              const MracParameters& p,
                                              const std::vector<double>& initial_posture);

/// The MRAC of eq. (3) for `spec` (kind kMrac, validated here) with compensator C_E (m x mn,
/// eq. (15)) and the fixed gains `nominal`. Its state is that of the δ laws: one PI filter per
/// entry of δK (m x mn) and δK_r (m x m), the MCS structure of eqs. (1)–(2). gains() returns
/// [0] "K" = δK − K (the whole matrix on x, so u = gains[0] x + gains[1] r) with dynamic = the
/// integral part of δK, and [1] "K_r" = K_r + δK_r with dynamic = the integral part of δK_r.
Expected<std::shared_ptr<const Controller>> make_mrac_controller(const ControllerSpec& spec,
                                                                 const Eigen::MatrixXd& C_E,
                                                                 const MracNominalGains& nominal);

}  // namespace ermcsi
