// A serial manipulator's rigid-body dynamics, the plant of eq. (5):
//   M(q) q̈ + C(q, q̇) q̇ + g(q) + D q̇ = τ,   τ = sat(u) (saturation is the simulator's).
// Two back ends: the closed-form / recursive planar arm of section IV-A (planar_arm.h) and any
// serial chain read from a URDF file, with Orocos KDL's solvers (urdf_robot.h).
//
// A RobotModel is const once built and cheap to copy (it shares its back end). Evaluating the
// dynamics needs scratch space (KDL's solvers are stateful), so every thread or simulation run
// asks for its own RobotDynamics workspace with dynamics().
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// One actuated joint of the chain, SI units.
struct JointInfo {
  std::string name;
  /// Motor torque limit |τ| <= effort_limit, N m, (0, inf]; URDF <limit effort>; inf = none.
  double effort_limit = std::numeric_limits<double>::infinity();
  /// Position limits, rad; ±inf for continuous joints. Reported, not enforced (no joint stops).
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// Viscous damping b, N m s/rad, [0, inf): joint torque −b q̇ (URDF <dynamics damping>).
  double damping = 0.0;
};

/// Per-run workspace evaluating the dynamics; not thread-safe, one per thread. All arrays have
/// m = dof() entries; M is m x m, column-major.
class RobotDynamics {
 public:
  virtual ~RobotDynamics() = default;
  /// M(q), symmetric positive definite, kg m².
  virtual void mass_matrix(const double* q, double* M) = 0;
  /// C(q, q̇) q̇ + g(q), N m (no damping).
  virtual void bias(const double* q, const double* dq, double* h) = 0;
  /// g(q), N m: the torques that hold the arm still at q.
  virtual void gravity(const double* q, double* g) = 0;
  /// q̈ = M⁻¹ (τ − C q̇ − g − D q̇), rad/s², for the applied torque τ.
  virtual void acceleration(const double* q, const double* dq, const double* tau,
                            double* ddq) = 0;
  /// Potential energy of gravity, J, up to a constant.
  virtual double potential_energy(const double* q) = 0;
};

/// Factors on the inertial parameters of the body each actuated joint moves (index i = joint i,
/// base to tip; for a URDF chain the joint's child link and the links bolted to it by fixed
/// joints). Each list is empty (all 1) or has dof() entries in (0, inf):
///   mass    m_i -> s m_i (the centre of mass and the rotational inertia about it unchanged);
///   com     the centre of mass c_i -> s c_i in the link frame (the paper's r_i -> s r_i);
///   inertia the rotational inertia about the centre of mass I_ci -> s I_ci (the paper's J_i).
/// The tip payload is not part of any link (RobotModel::with_payload).
struct InertialScales {
  std::vector<double> mass, com, inertia;

  bool empty() const { return mass.empty() && com.empty() && inertia.empty(); }
  /// Sizes (empty or m) and ranges; messages name "robot.mass_scale[i]" etc.
  Status Validate(int m) const;
};

/// What a back end provides; implemented by the planar arm and the KDL chain.
class RobotBackend {
 public:
  virtual ~RobotBackend() = default;
  virtual std::unique_ptr<RobotDynamics> make_dynamics() const = 0;
  /// The same robot with a point mass `kg` added at the tip (replacing any earlier payload).
  virtual Expected<std::shared_ptr<const RobotBackend>> with_payload(double kg) const = 0;
  /// The same robot with its links' inertial parameters scaled (validated by the caller); the
  /// payload stays where it is.
  virtual Expected<std::shared_ptr<const RobotBackend>> with_inertial_scales(
      const InertialScales& scales) const = 0;
  /// The same robot with joint damping D = diag(b), N m s/rad (validated by the caller).
  virtual Expected<std::shared_ptr<const RobotBackend>> with_damping(
      const std::vector<double>& b) const = 0;
};

/// The plant. Const once built; copies share the back end.
class RobotModel {
 public:
  RobotModel() = default;
  /// `joints` (m entries, m in [1, limits::kMaxDof]) describe the actuated joints base to tip.
  RobotModel(std::string name, std::string source, std::vector<JointInfo> joints, double payload,
             std::shared_ptr<const RobotBackend> backend);

  int dof() const { return static_cast<int>(joints_.size()); }
  /// Short name ("paper-two-link", "puma560"), from the URDF <robot name> or the caller.
  const std::string& name() const { return name_; }
  /// Where the model came from: "closed form (section IV-A)", "URDF robots/x.urdf (base → tip)".
  const std::string& source() const { return source_; }
  const std::vector<JointInfo>& joints() const { return joints_; }
  /// Point mass at the tip, kg (the paper's payload m_3).
  double payload() const { return payload_; }
  /// The URDF effort limits (or the arm's), N m, one per joint; inf where there is none.
  std::vector<double> effort_limits() const;
  std::vector<double> damping() const;
  /// A fresh workspace. Requires a built model (dof() > 0).
  std::unique_ptr<RobotDynamics> dynamics() const { return backend_->make_dynamics(); }
  /// The same robot with the tip payload set to `kg`, [0, inf).
  Expected<RobotModel> with_payload(double kg) const;
  /// The same robot with its links' masses, centres of mass and inertias scaled (relative to
  /// this model's; see InertialScales). Errors: kInvalidInput naming "robot.mass_scale[i]" etc.
  Expected<RobotModel> with_inertial_scales(const InertialScales& scales) const;
  /// The same robot with joint damping b_i, N m s/rad, [0, inf), dof() entries (the D q̇ of
  /// eq. (5); replaces JointInfo::damping). Errors: kInvalidInput naming "robot.damping[i]".
  Expected<RobotModel> with_damping(const std::vector<double>& b) const;

  // Allocating conveniences for tests and reports (each makes a workspace).
  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) const;
  Eigen::VectorXd gravity(const Eigen::VectorXd& q) const;
  /// C(q, q̇) q̇, N m.
  Eigen::VectorXd coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const;
  Eigen::VectorXd acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                               const Eigen::VectorXd& tau) const;
  /// ½ q̇ᵀ M(q) q̇ + potential, J.
  double total_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const;

 private:
  std::string name_, source_;
  std::vector<JointInfo> joints_;
  double payload_ = 0.0;
  std::shared_ptr<const RobotBackend> backend_;
};

}  // namespace ermcsi
