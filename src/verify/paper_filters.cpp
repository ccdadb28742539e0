#include "ermcsi/verify/paper_filters.h"

#include <fmt/format.h>

#include "ermcsi/core/checks.h"

namespace ermcsi {

Expected<FilterType> parse_filter_type(const std::string& text, const std::string& field) {
  if (text == "1" || text == "type1") return FilterType::kType1;
  if (text == "2" || text == "type2") return FilterType::kType2;
  if (text == "pi") return FilterType::kPi;
  return invalid_input(
      fmt::format("{}: unknown filter type '{}' (allowed: 1, 2, pi)", field, text));
}

std::string to_string(FilterType type) {
  switch (type) {
    case FilterType::kType1: return "type1";
    case FilterType::kType2: return "type2";
    case FilterType::kPi: return "pi";
  }
  return "?";
}

Status FilterParameters::Validate() const {
  ERMCSI_RETURN_IF_ERROR(require_greater("alpha", alpha, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("beta", beta, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_in_range("eps", eps, 0.0, 1e300));
  ERMCSI_RETURN_IF_ERROR(require_in_range("eps0", eps0, 0.0, 1e300));
  ERMCSI_RETURN_IF_ERROR(require_greater("gamma", gamma, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("tau", tau, 0.0));
  return Status::Ok();
}

Expected<FilterPair> paper_filter_pair(FilterType type, const FilterParameters& p) {
  ERMCSI_RETURN_IF_ERROR(p.Validate());
  // beta + alpha/(s + eps) = (beta s + beta eps + alpha)/(s + eps); eps = 0 gives the PI law.
  const double leak = type == FilterType::kPi ? 0.0 : p.eps;
  auto pi_like = make_transfer_function({p.beta, p.beta * leak + p.alpha}, {1.0, leak}, "G_F");
  if (!pi_like) return pi_like.error();
  FilterPair pair{*pi_like, *pi_like};
  pair.G_P.name = "G_P";
  if (type == FilterType::kType2) {
    auto gp = make_transfer_function({p.beta}, {p.gamma * p.gamma, p.tau * p.gamma, 1.0}, "G_P");
    if (!gp) return gp.error();
    pair.G_P = *gp;
  }
  return pair;
}

TransferFunction kf_path(const TransferFunction& g_f, double eps0) {
  TransferFunction integrator_like;
  integrator_like.num = {1.0};
  integrator_like.den = {1.0, eps0};
  return series(integrator_like, g_f, "G_F/(s+eps0)");
}

}  // namespace ermcsi
