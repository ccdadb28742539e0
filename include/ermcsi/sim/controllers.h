// The controllers compared in the paper, as const models whose state the simulator owns:
//  - generalized Er-MCSI (eqs. (7)–(9), (13), (18), (19)) with any proper G_P, G_F; the paper's
//    type 1 (eq. (21)) and type 2 (eq. (22)) filters;
//  - standard Er-MCSI (eq. (4)): x_I = C ∫x_PE, an m x m gain K_I and K_E on x_PE;
//  - MCS (eqs. (1)–(2)): gains on the measured state x and the reference r;
//  - MRAC (eq. (3)): fixed gains K, K_r from a priori plant knowledge plus MCS-like adaptive
//    corrections δK, δK_r (sim/mrac.h builds it);
//  - a per-joint PID on the model-following error θ̄ − θ (optional anti-windup), the baseline;
//  - "off": zero torque, the passive arm.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/verify/paper_filters.h"
#include "ermcsi/verify/transfer_function.h"

namespace ermcsi {

enum class ControllerKind {
  kType1,        ///< generalized Er-MCSI, G_P = G_F = β + α/(q + ε)          eq. (21)
  kType2,        ///< generalized Er-MCSI, G_P = β/(γ²q² + τγq + 1)            eq. (22)
  kGeneralized,  ///< generalized Er-MCSI with ControllerSpec::g_p, g_f      eq. (18)
  kErMcsi,       ///< standard Er-MCSI, u = K_I x_I + K_E x_PE, PI laws β + α/q  eq. (4)
  kMcs,          ///< MCS, u = K x + K_r r, PI laws β + α/q                   eqs. (1)–(2)
  kMrac,         ///< MRAC, u = −[K − δK] x + [K_r + δK_r] r, δ laws β + α/q   eq. (3)
  kPid,          ///< per-joint PID on θ̄ − θ
  kOff,          ///< no controller: u = 0 (the passive arm, to check a model falls as it should)
};

/// "type1", "type2", "generalized", "ermcsi", "mcs", "mrac", "pid", "off"; the error names
/// `field`.
Expected<ControllerKind> parse_controller_kind(const std::string& text, const std::string& field);
std::string to_string(ControllerKind kind);

/// The MRAC of eq. (3): what it is told about the plant, and its adaptation weights.
///
/// The fixed gains K (m x mn) and K_r (m x m) are the perfect-model-matching gains of the
/// a-priori plant model  ẋ = A₀x + B_E B₀ u  (eq. (5) without the unknown d(t)):
///   B_E B₀ K = A₀ − Ā,  B_E B₀ K_r = B̄,   with B₀ = M₀⁻¹ and A₀'s last row per joint −M₀⁻¹D₀,
/// i.e. K = −M₀ B_Eᵀ Ā − D₀ (on the θ̇ columns), K_r = M₀ B_Eᵀ B̄. M₀ = s·M(q*) is the robot's
/// inertia at the posture q* and D₀ = s·D its viscous damping; gravity, Coriolis and centrifugal
/// torques are not modelled (they are eq. (5)'s d(t)). The corrections follow the PI law of
/// eq. (1) on the output error y_E = C_E x_PE (eq. (13)):
///   δK = α ∫ y_E xᵀ dt + β y_E xᵀ,   δK_r = α ∫ y_E rᵀ dt + β y_E rᵀ.
/// With B₀ symmetric positive definite and C_E = B_Eᵀ P (eqs. (14)–(15)), a linear plant that
/// meets the matching condition has V = x_PEᵀ P x_PE + (1/α) tr(K̃ᵀ B K̃) non-increasing.
/// Eq. (3) has no bias term: at x = 0, r = 0 it commands no torque, so a gravity load is held
/// only through a position error (the operating-point sensitivity Er-MCSI removes, section I).
struct MracParameters {
  /// Weight of the integral part of the δ laws, (0, 1e12]; SI units of the entries it feeds
  /// (N m per (rad s)·rad per s for a θ column). Small by design: the fixed gains do the work and
  /// the adaptive terms are "merely small quantities" (section II); on the paper's arm over 20 s
  /// the defaults keep δK about the size of K (Er-MCSI's α 1e7, β 1e9 act on error signals).
  double alpha = 1e3;
  /// Weight of the proportional part of the δ laws, (0, 1e12]; units as α times s.
  double beta = 100.0;
  /// q*, rad, one per joint, finite: where the nominal inertia M₀ = s·M(q*) is evaluated;
  /// empty = the run's initial posture θ(0).
  std::vector<double> posture;
  /// s, (0, 1e3]: the a-priori model is s times the true one (M₀ = s M(q*), D₀ = s D); 1 = the
  /// robot's own inertia and damping, other values model a wrong a-priori model.
  double model_scale = 1.0;

  /// Ranges and the posture's size; messages name the field ("mrac.alpha", "mrac.posture[2]").
  Status Validate(int dof) const;
};

/// What to control with. Defaults are the paper's (section IV-E).
struct ControllerSpec {
  ControllerKind kind = ControllerKind::kType2;
  /// α, β, ε, ε0, γ, τ of eqs. (8), (21), (22). For kErMcsi and kMcs only α, β are used (PI law).
  FilterParameters filters;
  /// d_i of the compensator C_E (section IV-C, eq. (20)), (0.5, inf); used by every kind but PID.
  double d = 1.0;
  /// kGeneralized only: any proper G_P and G_F (eq. (18)).
  std::optional<TransferFunction> g_p, g_f;
  /// kPid only: one gain per joint, N m/rad, N m/(rad s), N m s/rad, [0, inf).
  std::vector<double> kp = {600.0, 80.0}, ki = {1500.0, 200.0}, kd = {40.0, 5.0};
  /// kPid only: conditional integration (stop integrating while the output saturates in the
  /// direction of the error).
  bool anti_windup = false;
  /// kMrac only: plant knowledge and adaptation weights of eq. (3); uses `d` for C_E as well.
  MracParameters mrac;

  /// Checks the fields the kind uses; `dof` sizes the PID gain lists. Messages name the field.
  Status Validate(int dof) const;
  static ControllerSpec paper(ControllerKind kind);
};

/// Signals a controller sees at one instant (pointers into the simulator's buffers).
struct ControllerSignals {
  const double* x_meas = nullptr;  ///< measured plant state [θ1, θ̇1, θ2, θ̇2, ...], mn
  const double* x_bar = nullptr;   ///< reference model state, mn (eq. (6))
  const double* r = nullptr;       ///< reference input, m
};

/// Partial derivatives of the controller's output u (m) and state derivative ċ (nc) at one point.
struct ControllerJacobian {
  Eigen::MatrixXd du_dxmeas, du_dxbar, du_dc;     ///< m x mn, m x mn, m x nc
  Eigen::MatrixXd dc_dxmeas, dc_dxbar, dc_dc;     ///< nc x mn, nc x mn, nc x nc
};

/// A contiguous range of the controller state with one absolute tolerance class.
struct StateBlock {
  std::string name;  ///< e.g. "x_FE", "K_P filter", "K_F filter", "PID integral"
  int offset = 0, size = 0;
  bool gain = false;  ///< adaptive-gain filter states (scaled to gain units, N m/rad)
  /// Gain blocks: order of the filter; the block is a sequence of independent filters of this
  /// order (∂ż/∂z is block diagonal), which the Schur-complement solver exploits.
  int filter_order = 0;
};

/// A gain matrix reconstructed from the state (e.g. K_F of eq. (19)).
struct GainMatrix {
  std::string name;
  Eigen::MatrixXd full;     ///< the whole gain, G{y_E sᵀ}
  Eigen::MatrixXd dynamic;  ///< the strictly proper (integrator-like) part of the filter output
};

/// A controller model: const once built, it declares the state it owns and evaluates
/// u = controller(signals, c) and ċ; the simulator advances c. Thread-safe (no mutable state).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  virtual int dof() const = 0;
  virtual int num_states() const = 0;
  virtual std::vector<StateBlock> state_blocks() const = 0;
  /// u (m, commanded torque before saturation) and, when c_dot != nullptr, ċ (nc).
  virtual void evaluate(const ControllerSignals& s, const double* c, double* u,
                        double* c_dot) const = 0;
  /// Analytic partial derivatives at (s, c). `jac` is resized as needed.
  virtual void jacobian(const ControllerSignals& s, const double* c,
                        ControllerJacobian* jac) const = 0;
  /// The adaptive gains at (s, c): index 0 is "K_P"-like (on x_PE or x), index 1 "K_F"-like
  /// (on x_FE, x_I or r). Empty for PID.
  virtual std::vector<GainMatrix> gains(const ControllerSignals& s, const double* c) const = 0;
  /// gains(s, c) written into `out`, whose matrices may keep their storage from an earlier call
  /// (the simulator samples the gains every 1 ms). Same values as gains().
  virtual void gains_into(const ControllerSignals& s, const double* c,
                          std::vector<GainMatrix>* out) const {
    *out = gains(s, c);
  }
};

/// Builds the controller for `spec` with compensator C_E (m x mn, eq. (15)/(20)) and the torque
/// limits u_L (m; used by the PID anti-windup). Validates `spec`.
Expected<std::shared_ptr<const Controller>> make_controller(const ControllerSpec& spec,
                                                            const Eigen::MatrixXd& C_E,
                                                            const std::vector<double>& torque_limits);

}  // namespace ermcsi
