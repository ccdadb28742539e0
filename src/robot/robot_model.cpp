#include "ermcsi/robot/robot_model.h"

#include <fmt/format.h>

#include <limits>
#include <utility>

#include "ermcsi/core/checks.h"

namespace ermcsi {

RobotModel::RobotModel(std::string name, std::string source, std::vector<JointInfo> joints,
                       double payload, std::shared_ptr<const RobotBackend> backend)
    : name_(std::move(name)),
      source_(std::move(source)),
      joints_(std::move(joints)),
      payload_(payload),
      backend_(std::move(backend)) {}

std::vector<double> RobotModel::effort_limits() const {
  std::vector<double> v;
  for (const JointInfo& j : joints_) v.push_back(j.effort_limit);
  return v;
}

std::vector<double> RobotModel::damping() const {
  std::vector<double> v;
  for (const JointInfo& j : joints_) v.push_back(j.damping);
  return v;
}

Expected<RobotModel> RobotModel::with_payload(double kg) const {
  auto backend = backend_->with_payload(kg);
  if (!backend) return backend.error();
  return RobotModel(name_, source_, joints_, kg, *backend);
}

Status InertialScales::Validate(int m) const {
  for (auto [list, name] : {std::pair{&mass, "mass_scale"}, {&com, "com_scale"},
                            {&inertia, "inertia_scale"}}) {
    if (list->empty()) continue;
    if (static_cast<int>(list->size()) != m)
      return invalid_input(fmt::format("robot.{}: has {} entries, the robot has {} joints", name,
                                       list->size(), m));
    for (size_t i = 0; i < list->size(); ++i)
      ERMCSI_RETURN_IF_ERROR(require_in_range(fmt::format("robot.{}[{}]", name, i + 1), (*list)[i],
                                              0.0, std::numeric_limits<double>::infinity(), true,
                                              true));
  }
  return Status::Ok();
}

Expected<RobotModel> RobotModel::with_inertial_scales(const InertialScales& scales) const {
  ERMCSI_RETURN_IF_ERROR(scales.Validate(dof()));
  if (scales.empty()) return *this;
  auto backend = backend_->with_inertial_scales(scales);
  if (!backend) return backend.error();
  return RobotModel(name_, source_, joints_, payload_, *backend);
}

Expected<RobotModel> RobotModel::with_damping(const std::vector<double>& b) const {
  if (static_cast<int>(b.size()) != dof())
    return invalid_input(fmt::format("robot.damping: has {} entries, the robot has {} joints",
                                     b.size(), dof()));
  for (size_t i = 0; i < b.size(); ++i)
    ERMCSI_RETURN_IF_ERROR(require_in_range(fmt::format("robot.damping[{}]", i + 1), b[i], 0.0,
                                            std::numeric_limits<double>::infinity(), false, true));
  auto backend = backend_->with_damping(b);
  if (!backend) return backend.error();
  std::vector<JointInfo> joints = joints_;
  for (size_t i = 0; i < b.size(); ++i) joints[i].damping = b[i];
  return RobotModel(name_, source_, std::move(joints), payload_, *backend);
}

Eigen::MatrixXd RobotModel::mass_matrix(const Eigen::VectorXd& q) const {
  Eigen::MatrixXd M(dof(), dof());
  dynamics()->mass_matrix(q.data(), M.data());
  return M;
}

Eigen::VectorXd RobotModel::gravity(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g(dof());
  dynamics()->gravity(q.data(), g.data());
  return g;
}

Eigen::VectorXd RobotModel::coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
  auto dyn = dynamics();
  Eigen::VectorXd h(dof()), g(dof());
  dyn->bias(q.data(), dq.data(), h.data());
  dyn->gravity(q.data(), g.data());
  return h - g;
}

Eigen::VectorXd RobotModel::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                         const Eigen::VectorXd& tau) const {
  Eigen::VectorXd a(dof());
  dynamics()->acceleration(q.data(), dq.data(), tau.data(), a.data());
  return a;
}

double RobotModel::total_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
  auto dyn = dynamics();
  Eigen::MatrixXd M(dof(), dof());
  dyn->mass_matrix(q.data(), M.data());
  return 0.5 * dq.dot(M * dq) + dyn->potential_energy(q.data());
}

}  // namespace ermcsi
