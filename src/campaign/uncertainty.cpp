#include "ermcsi/campaign/uncertainty.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>

#include "ermcsi/core/checks.h"

namespace ermcsi {

namespace {

constexpr double kTruncation = 4.0;  // normal distributions are cut at mean ± 4 sd

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

std::string join_numbers(const std::vector<double>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
  return s;
}

}  // namespace

double Distribution::min_value() const {
  switch (kind) {
    case Kind::kUniform: return lower;
    case Kind::kNormal: return mean - kTruncation * sd;
    case Kind::kChoice: return values.empty() ? 0.0 : *std::min_element(values.begin(), values.end());
  }
  return 0.0;
}

double Distribution::max_value() const {
  switch (kind) {
    case Kind::kUniform: return upper;
    case Kind::kNormal: return mean + kTruncation * sd;
    case Kind::kChoice: return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  }
  return 0.0;
}

Status Distribution::Validate(const std::string& field) const {
  switch (kind) {
    case Kind::kUniform:
      ERMCSI_RETURN_IF_ERROR(require_finite(field + ".lower", lower));
      ERMCSI_RETURN_IF_ERROR(require_finite(field + ".upper", upper));
      if (lower > upper)
        return invalid_input(fmt::format("{}: lower = {} is above upper = {} (need lower <= upper)",
                                         field, format_number(lower), format_number(upper)));
      return Status::Ok();
    case Kind::kNormal:
      ERMCSI_RETURN_IF_ERROR(require_finite(field + ".mean", mean));
      return require_in_range(field + ".sd", sd, 0.0, 1e300);
    case Kind::kChoice:
      if (values.empty() || values.size() > 1000000)
        return invalid_input(fmt::format("{}.values: has {} entries, allowed 1..1000000", field,
                                         values.size()));
      for (size_t i = 0; i < values.size(); ++i)
        ERMCSI_RETURN_IF_ERROR(require_finite(fmt::format("{}.values[{}]", field, i + 1), values[i]));
      return Status::Ok();
  }
  return Status::Ok();
}

double Distribution::at(double u) const {
  switch (kind) {
    case Kind::kUniform: return lower + u * (upper - lower);
    case Kind::kNormal: {
      if (sd == 0.0) return mean;
      const double lo = normal_cdf(-kTruncation);
      const double p = lo + u * (1.0 - 2.0 * lo);
      return mean + sd * boost::math::quantile(boost::math::normal(), p);
    }
    case Kind::kChoice: {
      const auto k = static_cast<size_t>(u * static_cast<double>(values.size()));
      return values[std::min(k, values.size() - 1)];
    }
  }
  return 0.0;
}

std::string Distribution::describe() const {
  switch (kind) {
    case Kind::kUniform: return fmt::format("uniform({}, {})", format_number(lower), format_number(upper));
    case Kind::kNormal: return fmt::format("normal({}, {})", format_number(mean), format_number(sd));
    case Kind::kChoice: return fmt::format("choice({})", join_numbers(values));
  }
  return "";
}

std::string to_string(UncertainQuantity q) {
  switch (q) {
    case UncertainQuantity::kPayload: return "payload";
    case UncertainQuantity::kMassScale: return "mass_scale";
    case UncertainQuantity::kTorqueLimitScale: return "torque_limit_scale";
    case UncertainQuantity::kNoiseSeed: return "noise_seed";
  }
  return "";
}

Expected<UncertainQuantity> parse_uncertain_quantity(const std::string& text,
                                                     const std::string& field) {
  for (auto q : {UncertainQuantity::kPayload, UncertainQuantity::kMassScale,
                 UncertainQuantity::kTorqueLimitScale, UncertainQuantity::kNoiseSeed})
    if (text == to_string(q)) return q;
  return invalid_input(fmt::format("{}: unknown uncertain quantity '{}' (payload, mass_scale, "
                                   "torque_limit_scale, noise_seed)", field, text));
}

Status Uncertainty::Validate(const std::string& field) const {
  if (quantity == UncertainQuantity::kNoiseSeed) {
    if (first_seed > (std::uint64_t{1} << 62))
      return invalid_input(fmt::format("{}.first: {} is out of range [0, 2^62]", field, first_seed));
    return Status::Ok();
  }
  ERMCSI_RETURN_IF_ERROR(distribution.Validate(field));
  const double lo = distribution.min_value(), hi = distribution.max_value();
  if (quantity == UncertainQuantity::kPayload && (lo < 0.0 || hi > 1e4))
    return invalid_input(fmt::format("{}: {} reaches [{}, {}] kg, allowed [0, 1e4]", field,
                                     distribution.describe(), format_number(lo), format_number(hi)));
  if (quantity != UncertainQuantity::kPayload && !(lo > 0.0))
    return invalid_input(fmt::format(
        "{}: {} reaches {}, a scale factor must be > 0{}", field, distribution.describe(),
        format_number(lo),
        distribution.kind == Distribution::Kind::kNormal ? " (normal is cut at mean - 4 sd)" : ""));
  return Status::Ok();
}

std::string Uncertainty::describe() const {
  if (quantity == UncertainQuantity::kNoiseSeed)
    return fmt::format("noise_seed: first + i, first = {}", first_seed);
  return to_string(quantity) + ": " + distribution.describe();
}

SampleValues sample_values(const std::vector<Uncertainty>& uncertainties,
                           const std::vector<double>& unit_row, long index) {
  SampleValues v;
  size_t dim = 0;
  for (const Uncertainty& u : uncertainties) {
    if (!u.sampled()) {
      v.noise_seed = u.first_seed + static_cast<std::uint64_t>(index);
      continue;
    }
    const double x = u.distribution.at(unit_row.at(dim++));
    switch (u.quantity) {
      case UncertainQuantity::kPayload: v.payload = x; break;
      case UncertainQuantity::kMassScale: v.mass_scale = x; break;
      case UncertainQuantity::kTorqueLimitScale: v.torque_limit_scale = x; break;
      case UncertainQuantity::kNoiseSeed: break;
    }
  }
  return v;
}

}  // namespace ermcsi
