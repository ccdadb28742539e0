#include "ermcsi/campaign/uncertainty.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <type_traits>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"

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

namespace {

using Q = UncertainQuantity;

// A quantity's values: a scale factor (> 0) or an absolute range [lo, hi] with its unit.
struct QuantityInfo {
  const char* name;
  bool scale;
  double lo, hi;
  const char* unit;
};

QuantityInfo info(Q q) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (q) {
    case Q::kPayload: return {"payload", false, 0.0, 1e4, " kg"};
    case Q::kMassScale: return {"mass_scale", true, 0.0, inf, ""};
    case Q::kTorqueLimitScale: return {"torque_limit_scale", true, 0.0, inf, ""};
    case Q::kNoiseSeed: return {"noise_seed", false, 0.0, 0.0, ""};
    case Q::kLinkMassScale: return {"link_mass_scale", true, 0.0, inf, ""};
    case Q::kLinkComScale: return {"link_com_scale", true, 0.0, inf, ""};
    case Q::kLinkInertiaScale: return {"link_inertia_scale", true, 0.0, inf, ""};
    case Q::kJointDamping: return {"joint_damping", false, 0.0, 1e6, " N m s/rad"};
    case Q::kVelocityNoiseSigma: return {"velocity_noise_sigma", false, 0.0, 1e3, " rad/s"};
    case Q::kPositionNoiseSigma: return {"position_noise_sigma", false, 0.0, 1e3, " rad"};
    case Q::kInitialThetaOffset: return {"initial_theta_offset", false, -M_PI, M_PI, " rad"};
    case Q::kSampleRate: return {"sample_rate", false, 0.0, 1e9, " Hz"};
  }
  return {"", false, 0.0, 0.0, ""};
}

}  // namespace

std::string to_string(UncertainQuantity q) { return info(q).name; }

const std::vector<UncertainQuantity>& all_uncertain_quantities() {
  static const std::vector<Q> all = {
      Q::kPayload,       Q::kMassScale,          Q::kTorqueLimitScale,   Q::kNoiseSeed,
      Q::kLinkMassScale, Q::kLinkComScale,       Q::kLinkInertiaScale,   Q::kJointDamping,
      Q::kVelocityNoiseSigma, Q::kPositionNoiseSigma, Q::kInitialThetaOffset, Q::kSampleRate};
  return all;
}

std::string uncertainty_index_key(UncertainQuantity q) {
  if (q == Q::kLinkMassScale || q == Q::kLinkComScale || q == Q::kLinkInertiaScale) return "link";
  if (q == Q::kJointDamping || q == Q::kInitialThetaOffset) return "joint";
  return "";
}

Expected<UncertainQuantity> parse_uncertain_quantity(const std::string& text,
                                                     const std::string& field) {
  std::string names;
  for (Q q : all_uncertain_quantities()) {
    if (text == to_string(q)) return q;
    names += (names.empty() ? "" : ", ") + to_string(q);
  }
  return invalid_input(fmt::format("{}: unknown uncertain quantity '{}' ({})", field, text, names));
}

std::string Uncertainty::name() const {
  return index > 0 ? fmt::format("{}[{}]", to_string(quantity), index) : to_string(quantity);
}

Status Uncertainty::Validate(const std::string& field) const {
  const std::string key = uncertainty_index_key(quantity);
  if (!key.empty() && (index < 1 || index > limits::kMaxDof))
    return invalid_input(fmt::format("{}.{}: {} is out of range [1, {}] (1-based, base to tip)",
                                     field, key, index, limits::kMaxDof));
  if (key.empty() && index != 0)
    return invalid_input(fmt::format("{}: takes no link or joint index", field));
  if (quantity == UncertainQuantity::kNoiseSeed) {
    if (first_seed > (std::uint64_t{1} << 62))
      return invalid_input(fmt::format("{}.first: {} is out of range [0, 2^62]", field, first_seed));
    return Status::Ok();
  }
  ERMCSI_RETURN_IF_ERROR(distribution.Validate(field));
  if (quantity == Q::kSampleRate && distribution.kind != Distribution::Kind::kChoice)
    return invalid_input(field + ": must be distribution = \"choice\" with values = [rates in Hz] "
                         "(each rate x duration an integer, so every sample is a valid run)");
  const double lo = distribution.min_value(), hi = distribution.max_value();
  const QuantityInfo q = info(quantity);
  const char* cut = distribution.kind == Distribution::Kind::kNormal ? " (normal is cut at mean "
                                                                       "± 4 sd)" : "";
  if (q.scale && !(lo > 0.0))
    return invalid_input(fmt::format("{}: {} reaches {}, a scale factor must be > 0{}", field,
                                     distribution.describe(), format_number(lo), cut));
  if (!q.scale && (lo < q.lo || hi > q.hi))
    return invalid_input(fmt::format("{}: {} reaches [{}, {}]{}, allowed [{}, {}]{}", field,
                                     distribution.describe(), format_number(lo), format_number(hi),
                                     q.unit, format_number(q.lo), format_number(q.hi), cut));
  return Status::Ok();
}

std::string Uncertainty::describe() const {
  if (quantity == UncertainQuantity::kNoiseSeed)
    return fmt::format("noise_seed: first + i, first = {}", first_seed);
  return name() + ": " + distribution.describe();
}

void SampleValues::set(const Uncertainty& u, double x) {
  switch (u.quantity) {
    case Q::kPayload: payload = x; break;
    case Q::kMassScale: mass_scale = x; break;
    case Q::kTorqueLimitScale: torque_limit_scale = x; break;
    case Q::kNoiseSeed: noise_seed = static_cast<std::uint64_t>(x); break;
    case Q::kLinkMassScale: link_mass_scale[u.index] = x; break;
    case Q::kLinkComScale: link_com_scale[u.index] = x; break;
    case Q::kLinkInertiaScale: link_inertia_scale[u.index] = x; break;
    case Q::kJointDamping: joint_damping[u.index] = x; break;
    case Q::kVelocityNoiseSigma: velocity_noise_sigma = x; break;
    case Q::kPositionNoiseSigma: position_noise_sigma = x; break;
    case Q::kInitialThetaOffset: initial_theta_offset[u.index] = x; break;
    case Q::kSampleRate: sample_rate = x; break;
  }
}

namespace {

// Every real-valued slot of SampleValues with its quantity, in named() order.
template <class Values, class F>
void for_each_slot(Values& v, F&& f) {
  f(Q::kPayload, v.payload);
  f(Q::kMassScale, v.mass_scale);
  f(Q::kTorqueLimitScale, v.torque_limit_scale);
  f(Q::kLinkMassScale, v.link_mass_scale);
  f(Q::kLinkComScale, v.link_com_scale);
  f(Q::kLinkInertiaScale, v.link_inertia_scale);
  f(Q::kJointDamping, v.joint_damping);
  f(Q::kVelocityNoiseSigma, v.velocity_noise_sigma);
  f(Q::kPositionNoiseSigma, v.position_noise_sigma);
  f(Q::kInitialThetaOffset, v.initial_theta_offset);
  f(Q::kSampleRate, v.sample_rate);
}

}  // namespace

std::vector<std::pair<std::string, double>> SampleValues::named() const {
  std::vector<std::pair<std::string, double>> out;
  for_each_slot(*this, [&](Q q, const auto& slot) {
    if constexpr (std::is_same_v<std::decay_t<decltype(slot)>, std::optional<double>>) {
      if (slot) out.emplace_back(to_string(q), *slot);
    } else {
      for (const auto& [i, x] : slot) out.emplace_back(fmt::format("{}[{}]", to_string(q), i), x);
    }
  });
  return out;
}

Status SampleValues::set_named(const std::string& name, double x) {
  const auto bracket = name.find('[');
  const std::string base = name.substr(0, bracket);
  int index = 0;
  if (bracket != std::string::npos) {
    if (name.back() != ']') return invalid_input("unknown sample value '" + name + "'");
    try {
      index = std::stoi(name.substr(bracket + 1, name.size() - bracket - 2));
    } catch (const std::exception&) {
      return invalid_input("unknown sample value '" + name + "'");
    }
  }
  for (Q q : all_uncertain_quantities())
    if (base == to_string(q) && q != Q::kNoiseSeed &&
        (index > 0) == !uncertainty_index_key(q).empty()) {
      Uncertainty u;
      u.quantity = q;
      u.index = index;
      set(u, x);
      return Status::Ok();
    }
  return invalid_input("unknown sample value '" + name + "'");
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
    v.set(u, u.distribution.at(unit_row.at(dim++)));
  }
  return v;
}

}  // namespace ermcsi
