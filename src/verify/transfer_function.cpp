#include "ermcsi/verify/transfer_function.h"

#include <fmt/format.h>

#include <cmath>

namespace ermcsi {
namespace {

std::complex<double> horner(const std::vector<double>& c, std::complex<double> s) {
  std::complex<double> acc = 0.0;
  for (double a : c) acc = acc * s + a;
  return acc;
}

std::vector<double> strip_leading_zeros(std::vector<double> c) {
  size_t k = 0;
  while (k + 1 < c.size() && c[k] == 0.0) ++k;
  c.erase(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(k));
  return c;
}

std::vector<double> poly_mul(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> r(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

}  // namespace

std::complex<double> TransferFunction::evaluate(std::complex<double> s) const {
  return horner(num, s) / horner(den, s);
}

double TransferFunction::feedthrough() const {
  return num.size() == den.size() ? num[0] / den[0] : 0.0;
}

std::vector<std::complex<double>> TransferFunction::poles() const {
  const int n = order();
  std::vector<std::complex<double>> roots;
  if (n == 0) return roots;
  // Companion matrix of the monic denominator; Eigen's balancing-free EigenSolver is adequate for
  // the low orders of adaptive gain filters (n <= ~6).
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) companion(0, j) = -den[static_cast<size_t>(j) + 1] / den[0];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(companion, false);
  for (int i = 0; i < n; ++i) roots.push_back(es.eigenvalues()(i));
  return roots;
}

bool TransferFunction::asymptotically_stable() const {
  for (const auto& p : poles())
    if (!(p.real() < 0.0)) return false;
  return true;
}

Expected<TransferFunction> make_transfer_function(std::vector<double> num, std::vector<double> den,
                                                  std::string name, const std::string& field) {
  if (num.empty()) return invalid_input(fmt::format("{}: numerator is empty", field));
  if (den.empty()) return invalid_input(fmt::format("{}: denominator is empty", field));
  for (size_t i = 0; i < num.size(); ++i)
    if (!std::isfinite(num[i]))
      return invalid_input(fmt::format("{}: numerator coefficient {} is not finite", field, i + 1));
  for (size_t i = 0; i < den.size(); ++i)
    if (!std::isfinite(den[i]))
      return invalid_input(
          fmt::format("{}: denominator coefficient {} is not finite", field, i + 1));
  num = strip_leading_zeros(std::move(num));
  den = strip_leading_zeros(std::move(den));
  if (den.size() == 1 && den[0] == 0.0)
    return invalid_input(fmt::format("{}: denominator is identically zero", field));
  if (num.size() > den.size())
    return invalid_input(fmt::format(
        "{}: improper transfer function (numerator degree {} > denominator degree {}); only "
        "proper G is allowed",
        field, num.size() - 1, den.size() - 1));
  TransferFunction g;
  g.name = std::move(name);
  g.num = std::move(num);
  g.den = std::move(den);
  return g;
}

TransferFunction series(const TransferFunction& g1, const TransferFunction& g2, std::string name) {
  TransferFunction g;
  g.name = std::move(name);
  g.num = strip_leading_zeros(poly_mul(g1.num, g2.num));
  g.den = poly_mul(g1.den, g2.den);
  return g;
}

SisoStateSpace realize(const TransferFunction& g) {
  const int n = g.order();
  SisoStateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(n, n);
  ss.B = Eigen::VectorXd::Zero(n);
  ss.C = Eigen::RowVectorXd::Zero(n);
  const double a0 = g.den[0];
  // Numerator padded to length n+1 (descending), then strictly proper part b - D a.
  std::vector<double> b(static_cast<size_t>(n) + 1, 0.0);
  for (size_t i = 0; i < g.num.size(); ++i) b[b.size() - g.num.size() + i] = g.num[i] / a0;
  ss.D = b[0];
  if (n == 0) return ss;
  // States x_1 .. x_n with x_k' = x_{k+1}, x_n' = -sum a_k x_{n-k+1} + u (controllable form,
  // lowest derivative first), y = sum c_k x_k + D u.
  for (int i = 0; i + 1 < n; ++i) ss.A(i, i + 1) = 1.0;
  for (int k = 1; k <= n; ++k) {
    const double ak = g.den[static_cast<size_t>(k)] / a0;  // coefficient of s^{n-k}
    ss.A(n - 1, n - k) = -ak;
    ss.C(n - k) = b[static_cast<size_t>(k)] - ss.D * ak;
  }
  ss.B(n - 1) = 1.0;
  return ss;
}

Expected<TransferFunction> siso_transfer_function(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                                  const Eigen::RowVectorXd& c, double d,
                                                  std::string name) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || b.size() != n || c.size() != n || n == 0)
    return invalid_input(fmt::format("state space: sizes A {}x{}, b {}, c {} do not match", A.rows(),
                                     A.cols(), b.size(), c.size()));
  if (!A.allFinite() || !b.allFinite() || !c.allFinite() || !std::isfinite(d))
    return invalid_input("state space: an entry is not finite");
  // det(sI − A) = s^n + a_1 s^{n−1} + … + a_n, M_0 = I, M_k = A M_{k−1} + a_k I,
  // a_k = −tr(A M_{k−1})/k; numerator of c adj(sI − A) b is Σ_k (c M_k b) s^{n−1−k}.
  std::vector<double> den{1.0}, num;
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 1; k <= n; ++k) {
    num.push_back(c * M * b);
    const Eigen::MatrixXd AM = A * M;
    const double ak = -AM.trace() / static_cast<double>(k);
    den.push_back(ak);
    M = AM + ak * Eigen::MatrixXd::Identity(n, n);
  }
  // c(sI − A)⁻¹b + d = (num + d·den)/den with num padded to degree n.
  num.insert(num.begin(), 0.0);
  for (size_t i = 0; i < num.size(); ++i) num[i] += d * den[i];
  return make_transfer_function(num, den, std::move(name), "state space");
}

}  // namespace ermcsi
