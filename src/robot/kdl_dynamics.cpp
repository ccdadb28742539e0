#include "robot/kdl_dynamics.h"

#include <fmt/format.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <limits>
#include <utility>

#include "ermcsi/core/checks.h"

namespace ermcsi {
namespace {

// What every workspace of one model reads; immutable, shared by all of them (KDL's solvers keep
// a reference to the chain, so it must outlive them: each workspace holds a shared_ptr).
struct KdlModel {
  KDL::Chain chain;         ///< with the payload merged into the last segment
  Eigen::VectorXd damping;  ///< diagonal of D, N m s/rad
  KDL::Vector gravity;      ///< m/s², base frame
};

KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

// The payload is a point mass rigidly attached to the last segment, so it is simply added to that
// segment's inertia (KDL sums rigid-body inertias about the segment frame).
KDL::Chain with_point_mass(KDL::Chain chain, double kg, const Eigen::Vector3d& offset) {
  if (kg == 0.0) return chain;
  KDL::Segment& tip = chain.getSegment(chain.getNrOfSegments() - 1);
  tip.setInertia(tip.getInertia() + KDL::RigidBodyInertia(kg, to_kdl(offset)));
  return chain;
}

// The inertia of `segment` with its mass, centre of mass (in the segment frame) and rotational
// inertia about the centre of mass scaled. KDL stores the rotational inertia about the segment
// origin, I_o = I_c + m (|c|² 1 − c cᵀ) (parallel axis), so I_c is recovered first.
KDL::RigidBodyInertia scaled_inertia(const KDL::RigidBodyInertia& in, double mass, double com,
                                     double inertia) {
  const double m = in.getMass();
  if (m == 0.0) return in;  // a massless frame: nothing to scale
  const KDL::Vector c = in.getCOG();
  const KDL::RotationalInertia io = in.getRotationalInertia();
  Eigen::Matrix3d Ic = Eigen::Map<const Eigen::Matrix3d>(io.data);
  const Eigen::Vector3d cv(c.x(), c.y(), c.z());
  Ic -= m * (cv.squaredNorm() * Eigen::Matrix3d::Identity() - cv * cv.transpose());
  Ic = inertia * Ic;
  return KDL::RigidBodyInertia(mass * m, c * com,
                               KDL::RotationalInertia(Ic(0, 0), Ic(1, 1), Ic(2, 2), Ic(0, 1),
                                                      Ic(0, 2), Ic(1, 2)));
}

// The chain with the bodies of its actuated joints scaled: joint i's segment and the fixed
// segments after it (bolted to the same body) take factor i; segments before the first actuated
// joint are the base and are left alone.
KDL::Chain with_scaled_links(KDL::Chain chain, const InertialScales& s) {
  int joint = -1;
  for (unsigned k = 0; k < chain.getNrOfSegments(); ++k) {
    KDL::Segment& seg = chain.getSegment(k);
    if (seg.getJoint().getType() != KDL::Joint::Fixed) ++joint;
    if (joint < 0) continue;
    const auto at = [&](const std::vector<double>& v) {
      return v.empty() ? 1.0 : v[static_cast<size_t>(joint)];
    };
    if (at(s.mass) == 1.0 && at(s.com) == 1.0 && at(s.inertia) == 1.0) continue;  // exact nominal
    seg.setInertia(scaled_inertia(seg.getInertia(), at(s.mass), at(s.com), at(s.inertia)));
  }
  return chain;
}

// A per-run workspace: every KDL array and the Cholesky factor are allocated here, once, so that
// the ~1e6 calls per simulation do not touch the heap.
class KdlDynamics final : public RobotDynamics {
 public:
  explicit KdlDynamics(std::shared_ptr<const KdlModel> model)
      : model_(std::move(model)),
        n_(static_cast<int>(model_->chain.getNrOfJoints())),
        crba_(model_->chain, model_->gravity),
        rne_(model_->chain, model_->gravity),
        q_(static_cast<unsigned>(n_)),
        dq_(static_cast<unsigned>(n_)),
        zero_(static_cast<unsigned>(n_)),
        torque_(static_cast<unsigned>(n_)),
        M_(static_cast<unsigned>(n_)),
        no_wrenches_(model_->chain.getNrOfSegments(), KDL::Wrench::Zero()),
        llt_(n_),
        rhs_(n_) {
    zero_.data.setZero();
  }

  void mass_matrix(const double* q, double* M) override {
    load(q_, q);
    crba_.JntToMass(q_, M_);
    Eigen::Map<Eigen::MatrixXd>(M, n_, n_) = M_.data;
  }

  // Inverse dynamics with q̈ = 0 and no external wrench: τ = C(q, q̇) q̇ + g(q).
  void bias(const double* q, const double* dq, double* h) override {
    load(q_, q);
    load(dq_, dq);
    rne_.CartToJnt(q_, dq_, zero_, no_wrenches_, torque_);
    out(h) = torque_.data;
  }

  void gravity(const double* q, double* g) override {
    load(q_, q);
    rne_.CartToJnt(q_, zero_, zero_, no_wrenches_, torque_);
    out(g) = torque_.data;
  }

  // q̈ = M⁻¹ (τ − C q̇ − g − D q̇); NaN if M is not numerically positive definite, so that the
  // integrator stops rather than carries on with garbage.
  void acceleration(const double* q, const double* dq, const double* tau, double* ddq) override {
    load(q_, q);
    load(dq_, dq);
    crba_.JntToMass(q_, M_);
    rne_.CartToJnt(q_, dq_, zero_, no_wrenches_, torque_);
    rhs_ = Eigen::Map<const Eigen::VectorXd>(tau, n_) - torque_.data -
           model_->damping.cwiseProduct(dq_.data);
    llt_.compute(M_.data);
    if (llt_.info() != Eigen::Success) {
      out(ddq).setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    out(ddq) = llt_.solve(rhs_);
  }

  // V = −Σ m_i gravity · p_ci over the segments (one forward pass; static segments have no mass).
  double potential_energy(const double* q) override {
    KDL::Frame pose = KDL::Frame::Identity();
    int j = 0;
    double v = 0.0;
    for (const KDL::Segment& s : model_->chain.segments) {
      const bool moves = s.getJoint().getType() != KDL::Joint::Fixed;
      pose = pose * s.pose(moves ? q[j++] : 0.0);
      const KDL::RigidBodyInertia& inertia = s.getInertia();
      v -= inertia.getMass() * KDL::dot(model_->gravity, pose * inertia.getCOG());
    }
    return v;
  }

 private:
  void load(KDL::JntArray& a, const double* x) const {
    a.data = Eigen::Map<const Eigen::VectorXd>(x, n_);
  }
  Eigen::Map<Eigen::VectorXd> out(double* x) const { return Eigen::Map<Eigen::VectorXd>(x, n_); }

  std::shared_ptr<const KdlModel> model_;  // first: the solvers below refer to model_->chain
  int n_;
  KDL::ChainDynParam crba_;     // for JntToMass (composite-rigid-body algorithm)
  KDL::ChainIdSolver_RNE rne_;  // C q̇ + g and g
  KDL::JntArray q_, dq_, zero_, torque_;
  KDL::JntSpaceInertiaMatrix M_;
  KDL::Wrenches no_wrenches_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd rhs_;
};

class KdlBackend final : public RobotBackend {
 public:
  KdlBackend(std::shared_ptr<const KDL::Chain> bare, const Eigen::VectorXd& damping,
             const Eigen::Vector3d& gravity, double payload, const Eigen::Vector3d& offset)
      : bare_(std::move(bare)), gravity_(gravity), offset_(offset), payload_(payload) {
    auto model = std::make_shared<KdlModel>();
    model->chain = with_point_mass(*bare_, payload, offset);
    model->damping = damping;
    model->gravity = to_kdl(gravity);
    model_ = std::move(model);
  }

  std::unique_ptr<RobotDynamics> make_dynamics() const override {
    return std::make_unique<KdlDynamics>(model_);
  }

  Expected<std::shared_ptr<const RobotBackend>> with_payload(double kg) const override {
    return make_kdl_backend(*bare_, model_->damping, gravity_, kg, offset_);
  }
  Expected<std::shared_ptr<const RobotBackend>> with_inertial_scales(
      const InertialScales& s) const override {
    return make_kdl_backend(with_scaled_links(*bare_, s), model_->damping, gravity_, payload_,
                            offset_);
  }
  Expected<std::shared_ptr<const RobotBackend>> with_damping(
      const std::vector<double>& b) const override {
    return make_kdl_backend(*bare_, Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size())),
                            gravity_, payload_, offset_);
  }

 private:
  std::shared_ptr<const KDL::Chain> bare_;  // without payload, for with_payload()
  Eigen::Vector3d gravity_, offset_;
  double payload_;
  std::shared_ptr<const KdlModel> model_;
};

}  // namespace

Expected<std::shared_ptr<const RobotBackend>> make_kdl_backend(
    const KDL::Chain& chain, const Eigen::VectorXd& damping, const Eigen::Vector3d& gravity,
    double payload, const Eigen::Vector3d& payload_offset) {
  ERMCSI_RETURN_IF_ERROR(require_in_range("robot.payload", payload, 0.0,
                                          std::numeric_limits<double>::infinity(), false, true));
  if (chain.getNrOfSegments() == 0 ||
      damping.size() != static_cast<Eigen::Index>(chain.getNrOfJoints()))
    return invalid_input(fmt::format("KDL chain: {} joints but {} damping values",
                                     chain.getNrOfJoints(), damping.size()));
  return std::shared_ptr<const RobotBackend>(std::make_shared<KdlBackend>(
      std::make_shared<const KDL::Chain>(chain), damping, gravity, payload, payload_offset));
}

}  // namespace ermcsi
