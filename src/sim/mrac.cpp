#include "ermcsi/sim/mrac.h"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "ermcsi/core/checks.h"
#include "ermcsi/sim/state_layout.h"

namespace ermcsi {

Status MracParameters::Validate(int dof) const {
  ERMCSI_RETURN_IF_ERROR(require_in_range("mrac.alpha", alpha, 0.0, 1e12, true));
  ERMCSI_RETURN_IF_ERROR(require_in_range("mrac.beta", beta, 0.0, 1e12, true));
  ERMCSI_RETURN_IF_ERROR(require_in_range("mrac.model_scale", model_scale, 0.0, 1e3, true));
  if (!posture.empty() && static_cast<int>(posture.size()) != dof)
    return invalid_input(fmt::format(
        "mrac.posture: has {} values, expected {} (one per joint, rad) or none (θ(0))",
        posture.size(), dof));
  for (size_t i = 0; i < posture.size(); ++i)
    ERMCSI_RETURN_IF_ERROR(require_in_range(fmt::format("mrac.posture[{}]", i + 1), posture[i],
                                            -1e3, 1e3));
  return Status::Ok();
}

namespace {

// The matching condition's non-adapted rows: for each joint, Ā's θ row is dθ/dt = θ̇ and B̄'s θ
// row is zero, as in the plant (eq. (5)); only the θ̇ rows may differ, and K, K_r absorb them.
Status check_matching(const ReferenceModel& model, const StateLayout& L) {
  const int m = L.dof(), ro = L.reference_offset();
  for (int i = 0; i < m; ++i) {
    const int row = L.reference_state(i, 0) - ro;
    for (int j = 0; j < 2 * m; ++j) {
      const double want = j == L.reference_state(i, 1) - ro ? 1.0 : 0.0;
      if (model.Abar(row, j) != want)
        return invalid_input(fmt::format(
            "design: A_bar({}, {}) = {} but the plant has {} there (θ̇ = dθ/dt): the reference "
            "model breaks MRAC's matching condition (eq. (3) needs A₀ − B_E B₀ K = Ā)",
            row + 1, j + 1, format_number(model.Abar(row, j)), format_number(want)));
    }
    for (int j = 0; j < m; ++j)
      if (model.Bbar(row, j) != 0.0)
        return invalid_input(fmt::format(
            "design: B_bar({}, {}) = {} is not 0: the reference model breaks MRAC's matching "
            "condition (B_E B₀ K_r = B̄ reaches the θ̇ rows only)",
            row + 1, j + 1, format_number(model.Bbar(row, j))));
  }
  return Status::Ok();
}

}  // namespace

Expected<MracNominalGains> mrac_nominal_gains(const RobotModel& robot, const ReferenceModel& model,
                                              const MracParameters& p,
                                              const std::vector<double>& initial_posture) {
  const int m = robot.dof();
  ERMCSI_RETURN_IF_ERROR(p.Validate(m));
  if (model.dof != m || model.order != 2)
    return invalid_input(fmt::format(
        "design: MRAC needs a model of order 2 for the robot's {} joints (got {} joints, order {})",
        m, model.dof, model.order));
  const StateLayout L(m, 2, {}, 0);
  ERMCSI_RETURN_IF_ERROR(check_matching(model, L));
  MracNominalGains g;
  g.posture = p.posture.empty() ? initial_posture : p.posture;
  if (static_cast<int>(g.posture.size()) != m)
    return invalid_input(fmt::format("mrac.posture: {} values for {} joints", g.posture.size(), m));
  g.M0 = p.model_scale * robot.mass_matrix(Eigen::Map<const Eigen::VectorXd>(g.posture.data(), m));
  g.D0 = Eigen::MatrixXd::Zero(m, m);
  const std::vector<double> damping = robot.damping();
  for (int i = 0; i < m; ++i) g.D0(i, i) = p.model_scale * damping[static_cast<size_t>(i)];
  // B_Eᵀ picks each joint's θ̇ row of Ā and B̄ (the rows the input reaches).
  const int ro = L.reference_offset();
  Eigen::MatrixXd a_rows(m, 2 * m), b_rows(m, m);
  for (int i = 0; i < m; ++i) {
    a_rows.row(i) = model.Abar.row(L.reference_state(i, 1) - ro);
    b_rows.row(i) = model.Bbar.row(L.reference_state(i, 1) - ro);
  }
  g.K = -g.M0 * a_rows;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) g.K(i, L.dtheta(j)) -= g.D0(i, j);
  g.K_r = g.M0 * b_rows;
  if (!g.K.allFinite() || !g.K_r.allFinite())
    return invalid_input("mrac: the nominal gains are not finite (check the robot and design)");
  return g;
}

namespace {

// u = −K x + K_r r + (δK x + δK_r r): the δ terms are exactly MCS's u of eq. (2) with the PI laws
// of eq. (1), so that controller (with the MRAC weights) computes them and owns their state.
class MracController final : public Controller {
 public:
  MracController(std::shared_ptr<const Controller> delta, MracNominalGains nominal)
      : delta_(std::move(delta)), g_(std::move(nominal)) {}

  std::string name() const override { return "mrac"; }
  int dof() const override { return delta_->dof(); }
  int num_states() const override { return delta_->num_states(); }
  std::vector<StateBlock> state_blocks() const override {
    std::vector<StateBlock> blocks = delta_->state_blocks();
    for (StateBlock& b : blocks) b.name = "δ" + b.name;  // "δK filter", "δK_r filter"
    return blocks;
  }

  void evaluate(const ControllerSignals& s, const double* c, double* u,
                double* c_dot) const override {
    delta_->evaluate(s, c, u, c_dot);
    const int m = dof(), mn = 2 * m;
    for (int i = 0; i < m; ++i) {
      double v = 0.0;
      for (int k = 0; k < mn; ++k) v -= g_.K(i, k) * s.x_meas[k];
      for (int j = 0; j < m; ++j) v += g_.K_r(i, j) * s.r[j];
      u[i] += v;
    }
  }

  void jacobian(const ControllerSignals& s, const double* c,
                ControllerJacobian* jac) const override {
    delta_->jacobian(s, c, jac);
    jac->du_dxmeas -= g_.K;  // r is an input, not a state: no column for K_r
  }

  std::vector<GainMatrix> gains(const ControllerSignals& s, const double* c) const override {
    std::vector<GainMatrix> g = delta_->gains(s, c);
    g[0].full -= g_.K;
    g[1].full += g_.K_r;
    return g;
  }

  void gains_into(const ControllerSignals& s, const double* c,
                  std::vector<GainMatrix>* out) const override {
    delta_->gains_into(s, c, out);
    (*out)[0].full -= g_.K;
    (*out)[1].full += g_.K_r;
  }

 private:
  std::shared_ptr<const Controller> delta_;
  MracNominalGains g_;
};

}  // namespace

Expected<std::shared_ptr<const Controller>> make_mrac_controller(const ControllerSpec& spec,
                                                                 const Eigen::MatrixXd& C_E,
                                                                 const MracNominalGains& nominal) {
  if (spec.kind != ControllerKind::kMrac)
    return invalid_input("controller: make_mrac_controller needs kind mrac");
  const int m = static_cast<int>(C_E.rows());
  ERMCSI_RETURN_IF_ERROR(spec.Validate(m));
  if (nominal.K.rows() != m || nominal.K.cols() != C_E.cols() || nominal.K_r.rows() != m ||
      nominal.K_r.cols() != m)
    return invalid_input(fmt::format(
        "mrac: nominal gains K {}x{}, K_r {}x{} do not fit C_E {}x{}", nominal.K.rows(),
        nominal.K.cols(), nominal.K_r.rows(), nominal.K_r.cols(), C_E.rows(), C_E.cols()));
  ControllerSpec delta = spec;
  delta.kind = ControllerKind::kMcs;
  delta.filters.alpha = spec.mrac.alpha;
  delta.filters.beta = spec.mrac.beta;
  // The δ laws never saturate anything themselves, so the limits are only sized.
  auto d = make_controller(delta, C_E, std::vector<double>(static_cast<size_t>(m), 1.0));
  if (!d) return d.error();
  return std::shared_ptr<const Controller>(std::make_shared<MracController>(*d, nominal));
}

}  // namespace ermcsi
