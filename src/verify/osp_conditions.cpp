#include "ermcsi/verify/osp_conditions.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ermcsi {
namespace {
std::string g(double v) { return fmt::format("{:.6g}", v); }
}  // namespace

Expected<ClosedFormVerdict> closed_form_osp(FilterType type, const FilterParameters& p) {
  ERMCSI_RETURN_IF_ERROR(p.Validate());
  ClosedFormVerdict v;
  v.type = type;
  v.parameters = p;
  const double e = type == FilterType::kPi ? 0.0 : p.eps;  // the PI law is eps = 0
  const std::string eps = type == FilterType::kPi ? "0 (PI law)" : g(e);
  const double c = p.beta * e + p.alpha;

  v.gp.name = "G_P";
  if (type == FilterType::kType2) {
    v.gp.formula = "Re[1/G_P(jw)] = (1 - gamma^2 w^2)/beta -> -inf";
    v.gp.index = -std::numeric_limits<double>::infinity();
    v.gp.osp = false;
    v.conditions.push_back({"G_P", "Re[1/G_P(jw)] = (1 - gamma^2 w^2)/beta bounded below",
                            fmt::format("unbounded: Re G_P < 0 for w > 1/gamma = {} rad/s",
                                        g(1.0 / p.gamma)),
                            false});
  } else {
    v.gp.formula = "rho* = min(eps/(beta*eps+alpha), 1/beta) = eps/(beta*eps+alpha)";
    v.gp.index = e / c;
    v.conditions.push_back({"G_P", "eps > 0 (stable pole -eps, and rho* = eps/(beta*eps+alpha) > 0)",
                            fmt::format("eps = {}", eps), e > 0.0});
    v.gp.osp = e > 0.0;
  }

  v.kf.name = "G_F/(s+eps0)";
  v.kf.formula = "rho* = min(eps0*eps/(beta*eps+alpha), (beta*eps0-alpha)/beta^2)";
  const double at_dc = p.eps0 * e / c;
  const double at_inf = (p.beta * p.eps0 - p.alpha) / (p.beta * p.beta);
  v.kf.index = std::min(at_dc, at_inf);
  const bool c1 = e > 0.0, c2 = p.eps0 > 0.0, c3 = p.beta * p.eps0 > p.alpha;
  v.conditions.push_back({"G_F/(s+eps0)", "eps > 0 (pole -eps; rho* at w = 0 is eps0*eps/(beta*eps+alpha))",
                          fmt::format("eps = {}", eps), c1});
  v.conditions.push_back({"G_F/(s+eps0)", "eps0 > 0 (pole -eps0)", fmt::format("eps0 = {}", g(p.eps0)), c2});
  v.conditions.push_back({"G_F/(s+eps0)", "beta*eps0 > alpha (rho* as w -> inf is (beta*eps0-alpha)/beta^2)",
                          fmt::format("{} > {}", g(p.beta * p.eps0), g(p.alpha)), c3});
  v.kf.osp = c1 && c2 && c3;
  return v;
}

}  // namespace ermcsi
