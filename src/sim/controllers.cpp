#include "ermcsi/sim/controllers.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"

namespace ermcsi {

Expected<ControllerKind> parse_controller_kind(const std::string& text, const std::string& field) {
  if (text == "type1" || text == "1") return ControllerKind::kType1;
  if (text == "type2" || text == "2") return ControllerKind::kType2;
  if (text == "generalized") return ControllerKind::kGeneralized;
  if (text == "ermcsi") return ControllerKind::kErMcsi;
  if (text == "mcs") return ControllerKind::kMcs;
  if (text == "mrac") return ControllerKind::kMrac;
  if (text == "pid") return ControllerKind::kPid;
  if (text == "off") return ControllerKind::kOff;
  return invalid_input(fmt::format(
      "{}: unknown controller '{}' (allowed: type1, type2, generalized, ermcsi, mcs, mrac, pid, "
      "off)",
      field, text));
}

std::string to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kType1: return "type1";
    case ControllerKind::kType2: return "type2";
    case ControllerKind::kGeneralized: return "generalized";
    case ControllerKind::kErMcsi: return "ermcsi";
    case ControllerKind::kMcs: return "mcs";
    case ControllerKind::kMrac: return "mrac";
    case ControllerKind::kPid: return "pid";
    case ControllerKind::kOff: return "off";
  }
  return "?";
}

ControllerSpec ControllerSpec::paper(ControllerKind kind) {
  ControllerSpec s;
  s.kind = kind;
  return s;
}

Status ControllerSpec::Validate(int dof) const {
  if (kind == ControllerKind::kPid) {
    const auto check = [dof](const char* name, const std::vector<double>& g) -> Status {
      if (static_cast<int>(g.size()) != dof)
        return invalid_input(fmt::format("{}: has {} values, expected {} (one per joint)", name,
                                         g.size(), dof));
      for (size_t i = 0; i < g.size(); ++i)
        ERMCSI_RETURN_IF_ERROR(
            require_in_range(fmt::format("{}[{}]", name, i + 1), g[i], 0.0, 1e300));
      return Status::Ok();
    };
    ERMCSI_RETURN_IF_ERROR(check("kp", kp));
    ERMCSI_RETURN_IF_ERROR(check("ki", ki));
    ERMCSI_RETURN_IF_ERROR(check("kd", kd));
    return Status::Ok();
  }
  if (kind == ControllerKind::kOff) return Status::Ok();
  ERMCSI_RETURN_IF_ERROR(require_greater("d", d, 0.5));
  if (kind == ControllerKind::kMrac) return mrac.Validate(dof);
  ERMCSI_RETURN_IF_ERROR(filters.Validate());
  if (kind == ControllerKind::kGeneralized) {
    if (!g_p) return invalid_input("g_p: the generalized controller needs a G_P transfer function");
    if (!g_f) return invalid_input("g_f: the generalized controller needs a G_F transfer function");
  }
  return Status::Ok();
}

namespace {

constexpr int kMaxDim = 2 * static_cast<int>(limits::kMaxDof);
using VecS = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;

enum class Source { kXpe, kXi, kXmeas, kR };

// One adaptive gain K = G{y_E sᵀ}: each of the m x dim(s) entries runs the filter G in its own
// state block; the realisation is rescaled so that the states are in gain units (C has unit
// largest entry), which makes one absolute tolerance meaningful for every filter.
struct GainBlock {
  std::string name;
  Source source = Source::kXpe;
  int sdim = 0;         // dim(s)
  int k = 0;            // filter order
  int offset = 0;       // into the controller state
  Eigen::MatrixXd A;    // k x k
  Eigen::VectorXd B;    // k
  Eigen::RowVectorXd C; // k
  double D = 0.0;
};

GainBlock make_block(std::string name, Source source, int sdim, const TransferFunction& g) {
  GainBlock b;
  b.name = std::move(name);
  b.source = source;
  b.sdim = sdim;
  const SisoStateSpace ss = realize(g);
  b.k = static_cast<int>(ss.A.rows());
  b.A = ss.A;
  b.B = ss.B;
  b.C = ss.C;
  b.D = ss.D;
  const double c = b.k > 0 ? b.C.cwiseAbs().maxCoeff() : 0.0;
  if (c > 0.0) {
    b.B *= c;
    b.C /= c;
  }
  return b;
}

// Generalized Er-MCSI (eqs. (7)–(9), (13), (18), (19)), standard Er-MCSI (eq. (4)) and MCS
// (eqs. (1)–(2)) share one structure: u = Σ_b K_b s_b with K_b = G_b{y_E s_bᵀ}, y_E = C_E x_PE,
// and a linear error state ξ (x_FE of eq. (8) or x_I of eq. (4)).
class GainController final : public Controller {
 public:
  enum class Xi { kNone, kFiltered, kIntegral };

  GainController(std::string name, const Eigen::MatrixXd& C_E, Xi xi, double eps0,
                 std::vector<GainBlock> blocks)
      : name_(std::move(name)), CE_(C_E), xi_(xi), eps0_(eps0), blocks_(std::move(blocks)) {
    m_ = static_cast<int>(C_E.rows());
    mn_ = static_cast<int>(C_E.cols());
    nxi_ = xi_ == Xi::kFiltered ? mn_ : xi_ == Xi::kIntegral ? m_ : 0;
    int off = nxi_;
    for (GainBlock& b : blocks_) {
      b.offset = off;
      off += m_ * b.sdim * b.k;
    }
    nc_ = off;
  }

  std::string name() const override { return name_; }
  int dof() const override { return m_; }
  int num_states() const override { return nc_; }

  std::vector<StateBlock> state_blocks() const override {
    std::vector<StateBlock> out;
    if (nxi_ > 0) out.push_back({xi_ == Xi::kFiltered ? "x_FE" : "x_I", 0, nxi_, false, 0});
    for (const GainBlock& b : blocks_)
      if (b.k > 0) out.push_back({b.name + " filter", b.offset, m_ * b.sdim * b.k, true, b.k});
    return out;
  }

  void evaluate(const ControllerSignals& s, const double* c, double* u,
                double* c_dot) const override {
    VecS xpe(mn_), y(m_);
    for (int k = 0; k < mn_; ++k) xpe(k) = s.x_bar[k] - s.x_meas[k];
    output_error(xpe.data(), y.data());
    for (int i = 0; i < m_; ++i) u[i] = 0.0;
    for (const GainBlock& b : blocks_) {
      const double* sv = source(b.source, s, c, xpe.data());
      // This is the innermost loop of every RHS evaluation: the common filter orders get
      // compile-time loop bounds (same arithmetic, same order).
      switch (b.k) {
        case 0: accumulate<0>(b, y.data(), sv, c, u, c_dot); break;
        case 1: accumulate<1>(b, y.data(), sv, c, u, c_dot); break;
        case 2: accumulate<2>(b, y.data(), sv, c, u, c_dot); break;
        case 3: accumulate<3>(b, y.data(), sv, c, u, c_dot); break;
        default: accumulate<-1>(b, y.data(), sv, c, u, c_dot); break;
      }
    }
    if (c_dot) {
      if (xi_ == Xi::kFiltered)
        for (int k = 0; k < mn_; ++k) c_dot[k] = -eps0_ * c[k] + xpe(k);
      else if (xi_ == Xi::kIntegral)
        for (int i = 0; i < m_; ++i) c_dot[i] = xpe(2 * i);  // x_I = C ∫x_PE, c = [1 0]ᵀ
    }
  }

  // Derivatives are taken w.r.t. v = [x_PE, ξ, x_meas] and mapped to (x_meas, x̄, c) as they are
  // accumulated: the x_PE columns go to ∂/∂x̄, the ξ columns to the first nξ controller-state
  // columns, the x_meas columns to ∂/∂x_meas (which then gets −∂/∂x_PE added). Written straight
  // into `jac`, whose matrices keep their storage from call to call: the dense v-matrices and
  // their copies were most of the cost of a Jacobian. Every entry sees the same operations in
  // the same order as in a v-matrix, so the values are the same.
  void jacobian(const ControllerSignals& s, const double* c,
                ControllerJacobian* jac) const override {
    VecS xpe(mn_), y(m_);
    for (int k = 0; k < mn_; ++k) xpe(k) = s.x_bar[k] - s.x_meas[k];
    output_error(xpe.data(), y.data());
    for (Eigen::MatrixXd* M : {&jac->du_dxbar, &jac->du_dxmeas}) M->setZero(m_, mn_);
    jac->du_dc.setZero(m_, nc_);
    for (Eigen::MatrixXd* M : {&jac->dc_dxbar, &jac->dc_dxmeas}) M->setZero(nc_, mn_);
    jac->dc_dc.setZero(nc_, nc_);
    for (const GainBlock& b : blocks_) {
      const double* sv = source(b.source, s, c, xpe.data());
      // ∂s_j/∂v is the unit vector of v-column col + j: its entries of ∂u/∂v and ∂ċ/∂v.
      Eigen::MatrixXd* du_s = nullptr;
      Eigen::MatrixXd* dc_s = nullptr;
      int col = 0;
      source_target(b.source, jac, &du_s, &dc_s, &col);
      double s2 = 0.0;
      for (int j = 0; j < b.sdim; ++j) s2 += sv[j] * sv[j];
      for (int i = 0; i < m_; ++i) {
        // ∂u_i/∂v = Σ_j (K_ij + D y_i s_j) ∂s_j/∂v + D |s|² ∂y_i/∂v, ∂y_i/∂v = [C_E row i, 0, 0]
        const double ds = b.D * s2;
        for (int k = 0; k < mn_; ++k) jac->du_dxbar(i, k) += ds * CE_(i, k);
        for (int j = 0; j < b.sdim; ++j) {
          const int idx = b.offset + (i * b.sdim + j) * b.k;
          double K = b.D * y(i) * sv[j];
          for (int l = 0; l < b.k; ++l) K += b.C(l) * c[idx + l];
          if (du_s) (*du_s)(i, col + j) += K + b.D * y(i) * sv[j];
          for (int l = 0; l < b.k; ++l) {
            const int row = idx + l;
            jac->du_dc(i, row) = b.C(l) * sv[j];
            // ∂ż/∂v = B (s_j ∂y_i/∂v + y_i ∂s_j/∂v), ∂ż/∂z = A
            const double bs = b.B(l) * sv[j];
            for (int k = 0; k < mn_; ++k) jac->dc_dxbar(row, k) += bs * CE_(i, k);
            if (dc_s) (*dc_s)(row, col + j) += b.B(l) * y(i);
            for (int q = 0; q < b.k; ++q) jac->dc_dc(row, idx + q) = b.A(l, q);
          }
        }
      }
    }
    if (xi_ == Xi::kFiltered) {
      for (int k = 0; k < mn_; ++k) {
        jac->dc_dxbar(k, k) = 1.0;
        jac->dc_dc(k, k) += -eps0_;
      }
    } else if (xi_ == Xi::kIntegral) {
      for (int i = 0; i < m_; ++i) jac->dc_dxbar(i, 2 * i) = 1.0;
    }
    // x_PE = x̄ − x_meas.
    jac->du_dxmeas = -jac->du_dxbar + jac->du_dxmeas;
    jac->dc_dxmeas = -jac->dc_dxbar + jac->dc_dxmeas;
  }

  std::vector<GainMatrix> gains(const ControllerSignals& s, const double* c) const override {
    std::vector<GainMatrix> out;
    gains_into(s, c, &out);
    return out;
  }

  void gains_into(const ControllerSignals& s, const double* c,
                  std::vector<GainMatrix>* out) const override {
    VecS xpe(mn_), y(m_);
    for (int k = 0; k < mn_; ++k) xpe(k) = s.x_bar[k] - s.x_meas[k];
    y.noalias() = CE_ * xpe;
    out->resize(blocks_.size());
    for (size_t n = 0; n < blocks_.size(); ++n) {
      const GainBlock& b = blocks_[n];
      const double* sv = source(b.source, s, c, xpe.data());
      GainMatrix& g = (*out)[n];
      g.name = b.name;
      g.full.resize(m_, b.sdim);
      g.dynamic.resize(m_, b.sdim);
      for (int i = 0; i < m_; ++i)
        for (int j = 0; j < b.sdim; ++j) {
          const int idx = b.offset + (i * b.sdim + j) * b.k;
          double K = 0.0;
          for (int l = 0; l < b.k; ++l) K += b.C(l) * c[idx + l];
          g.dynamic(i, j) = K;
          g.full(i, j) = K + b.D * y(i) * sv[j];
        }
    }
  }

 private:
  // u_i += K_ij s_j with K_ij = D y_i s_j + C z_ij, and ż_ij = A z_ij + B y_i s_j, for one
  // gain block (eqs. (18), (19)); K = filter order, or -1 for a run-time order.
  template <int K>
  void accumulate(const GainBlock& b, const double* y, const double* sv, const double* c,
                  double* u, double* c_dot) const {
    const int k = K >= 0 ? K : b.k;
    const double* A = b.A.data();  // column-major k x k
    const double* B = b.B.data();
    const double* C = b.C.data();
    for (int i = 0; i < m_; ++i)
      for (int j = 0; j < b.sdim; ++j) {
        const int idx = b.offset + (i * b.sdim + j) * k;
        const double* z = c + idx;
        const double S = y[i] * sv[j];
        double Kij = b.D * S;
        for (int l = 0; l < k; ++l) Kij += C[l] * z[l];
        u[i] += Kij * sv[j];
        if (c_dot) {
          for (int l = 0; l < k; ++l) {
            double d = B[l] * S;
            for (int q = 0; q < k; ++q) d += A[q * k + l] * z[q];
            c_dot[idx + l] = d;
          }
        }
      }
  }

  // y_E = C_E x_PE (eq. (8)). In a plain loop because Eigen's general matrix-vector product
  // cost ~300 instructions per RHS call at m = 2 for 8 products; the sum runs over k from 0 as
  // in Eigen's column-major kernel, so the values are the same.
  void output_error(const double* xpe, double* y) const {
    for (int i = 0; i < m_; ++i) {
      double acc = 0.0;
      for (int k = 0; k < mn_; ++k) acc += CE_(i, k) * xpe[k];
      y[i] = acc;
    }
  }

  const double* source(Source src, const ControllerSignals& s, const double* c,
                       const double* xpe) const {
    switch (src) {
      case Source::kXpe: return xpe;
      case Source::kXi: return c;
      case Source::kXmeas: return s.x_meas;
      case Source::kR: return s.r;
    }
    return xpe;
  }
  // Where ∂/∂s of a gain block's source lands in `jac`: the matrices for u and ċ and the first
  // column; none for r, which is not a state.
  void source_target(Source src, ControllerJacobian* jac, Eigen::MatrixXd** du,
                     Eigen::MatrixXd** dc, int* col) const {
    *col = 0;
    switch (src) {
      case Source::kXpe: *du = &jac->du_dxbar; *dc = &jac->dc_dxbar; return;
      case Source::kXi: *du = &jac->du_dc; *dc = &jac->dc_dc; return;
      case Source::kXmeas: *du = &jac->du_dxmeas; *dc = &jac->dc_dxmeas; return;
      case Source::kR: *du = *dc = nullptr; return;
    }
  }

  std::string name_;
  Eigen::MatrixXd CE_;
  Xi xi_;
  double eps0_;
  std::vector<GainBlock> blocks_;
  int m_ = 0, mn_ = 0, nxi_ = 0, nc_ = 0;
};

// Per-joint PID on e = θ̄ − θ: u = k_p e + k_i ∫e + k_d ė, ė from the reference model velocity
// and the measured velocity.
class PidController final : public Controller {
 public:
  PidController(const ControllerSpec& spec, std::vector<double> limits)
      : kp_(spec.kp), ki_(spec.ki), kd_(spec.kd), anti_windup_(spec.anti_windup),
        limits_(std::move(limits)), m_(static_cast<int>(spec.kp.size())) {}

  std::string name() const override { return "pid"; }
  int dof() const override { return m_; }
  int num_states() const override { return m_; }
  std::vector<StateBlock> state_blocks() const override {
    return {{"PID integral", 0, m_, false, 0}};
  }

  void evaluate(const ControllerSignals& s, const double* c, double* u,
                double* c_dot) const override {
    for (int i = 0; i < m_; ++i) {
      const size_t I = static_cast<size_t>(i);
      const double e = s.x_bar[2 * i] - s.x_meas[2 * i];
      const double ed = s.x_bar[2 * i + 1] - s.x_meas[2 * i + 1];
      u[i] = kp_[I] * e + ki_[I] * c[i] + kd_[I] * ed;
      if (c_dot) c_dot[i] = frozen(i, u[i], e) ? 0.0 : e;
    }
  }

  void jacobian(const ControllerSignals& s, const double* c,
                ControllerJacobian* jac) const override {
    const int mn = 2 * m_;
    jac->du_dxbar = Eigen::MatrixXd::Zero(m_, mn);
    jac->du_dc = Eigen::MatrixXd::Zero(m_, m_);
    jac->dc_dxbar = Eigen::MatrixXd::Zero(m_, mn);
    jac->dc_dc = Eigen::MatrixXd::Zero(m_, m_);
    for (int i = 0; i < m_; ++i) {
      const size_t I = static_cast<size_t>(i);
      jac->du_dxbar(i, 2 * i) = kp_[I];
      jac->du_dxbar(i, 2 * i + 1) = kd_[I];
      jac->du_dc(i, i) = ki_[I];
      const double e = s.x_bar[2 * i] - s.x_meas[2 * i];
      const double ed = s.x_bar[2 * i + 1] - s.x_meas[2 * i + 1];
      const double u = kp_[I] * e + ki_[I] * c[i] + kd_[I] * ed;
      if (!frozen(i, u, e)) jac->dc_dxbar(i, 2 * i) = 1.0;
    }
    jac->du_dxmeas = -jac->du_dxbar;
    jac->dc_dxmeas = -jac->dc_dxbar;
  }

  std::vector<GainMatrix> gains(const ControllerSignals&, const double*) const override {
    return {};
  }

 private:
  bool frozen(int i, double u, double e) const {
    return anti_windup_ && std::abs(u) >= limits_[static_cast<size_t>(i)] && u * e > 0.0;
  }

  std::vector<double> kp_, ki_, kd_;
  bool anti_windup_;
  std::vector<double> limits_;
  int m_;
};

// No control: u = 0 and no state. The simulator still integrates the reference model, so the
// model-following error of the falling arm is reported like any other run's.
class OffController final : public Controller {
 public:
  explicit OffController(int m) : m_(m) {}
  std::string name() const override { return "off"; }
  int dof() const override { return m_; }
  int num_states() const override { return 0; }
  std::vector<StateBlock> state_blocks() const override { return {}; }
  void evaluate(const ControllerSignals&, const double*, double* u, double*) const override {
    std::fill(u, u + m_, 0.0);
  }
  void jacobian(const ControllerSignals&, const double*, ControllerJacobian* jac) const override {
    jac->du_dxmeas = jac->du_dxbar = Eigen::MatrixXd::Zero(m_, 2 * m_);
    jac->du_dc = Eigen::MatrixXd::Zero(m_, 0);
    jac->dc_dxmeas = jac->dc_dxbar = Eigen::MatrixXd::Zero(0, 2 * m_);
    jac->dc_dc = Eigen::MatrixXd::Zero(0, 0);
  }
  std::vector<GainMatrix> gains(const ControllerSignals&, const double*) const override {
    return {};
  }

 private:
  int m_;
};

}  // namespace

Expected<std::shared_ptr<const Controller>> make_controller(
    const ControllerSpec& spec, const Eigen::MatrixXd& C_E,
    const std::vector<double>& torque_limits) {
  const int m = static_cast<int>(C_E.rows());
  const int mn = static_cast<int>(C_E.cols());
  ERMCSI_RETURN_IF_ERROR(spec.Validate(m));
  if (static_cast<int>(torque_limits.size()) != m || mn != 2 * m)
    return invalid_input(fmt::format(
        "controller: C_E is {}x{} and there are {} torque limits; expected m x 2m and m limits",
        m, mn, torque_limits.size()));
  if (mn > kMaxDim)
    return invalid_input(fmt::format("controller: {} joints is more than the {} supported", m,
                                     kMaxDim / 2));
  using Ptr = std::shared_ptr<const Controller>;
  switch (spec.kind) {
    case ControllerKind::kPid: return Ptr(std::make_shared<PidController>(spec, torque_limits));
    case ControllerKind::kOff: return Ptr(std::make_shared<OffController>(m));
    case ControllerKind::kType1:
    case ControllerKind::kType2:
    case ControllerKind::kGeneralized: {
      TransferFunction gp, gf;
      if (spec.kind == ControllerKind::kGeneralized) {
        gp = *spec.g_p;
        gf = *spec.g_f;
      } else {
        auto pair = paper_filter_pair(
            spec.kind == ControllerKind::kType1 ? FilterType::kType1 : FilterType::kType2,
            spec.filters);
        if (!pair) return pair.error();
        gp = pair->G_P;
        gf = pair->G_F;
      }
      std::vector<GainBlock> blocks = {make_block("K_P", Source::kXpe, mn, gp),
                                       make_block("K_F", Source::kXi, mn, gf)};
      return Ptr(std::make_shared<GainController>(to_string(spec.kind), C_E,
                                                  GainController::Xi::kFiltered,
                                                  spec.filters.eps0, std::move(blocks)));
    }
    case ControllerKind::kErMcsi:
    case ControllerKind::kMcs: {
      auto pair = paper_filter_pair(FilterType::kPi, spec.filters);
      if (!pair) return pair.error();
      if (spec.kind == ControllerKind::kErMcsi) {
        std::vector<GainBlock> blocks = {make_block("K_E", Source::kXpe, mn, pair->G_P),
                                         make_block("K_I", Source::kXi, m, pair->G_F)};
        return Ptr(std::make_shared<GainController>(
            "ermcsi", C_E, GainController::Xi::kIntegral, 0.0, std::move(blocks)));
      }
      std::vector<GainBlock> blocks = {make_block("K", Source::kXmeas, mn, pair->G_P),
                                       make_block("K_r", Source::kR, m, pair->G_F)};
      return Ptr(std::make_shared<GainController>("mcs", C_E, GainController::Xi::kNone, 0.0,
                                                  std::move(blocks)));
    }
    case ControllerKind::kMrac:
      // Its fixed gains need the plant model, which this signature does not carry.
      return invalid_input(
          "controller: mrac needs the a-priori plant model of eq. (3); build it with "
          "make_mrac_controller (sim/mrac.h), as simulate() does");
  }
  return invalid_input("controller: unknown kind");
}

}  // namespace ermcsi
