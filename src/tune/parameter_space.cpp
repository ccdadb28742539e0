#include "ermcsi/tune/parameter_space.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ermcsi/core/checks.h"

namespace ermcsi {

Expected<ParameterScale> parse_parameter_scale(const std::string& text, const std::string& field) {
  if (text == "linear") return ParameterScale::kLinear;
  if (text == "log") return ParameterScale::kLog;
  return invalid_input(
      fmt::format("{}: value '{}' is not one of the allowed values linear, log", field, text));
}

std::string to_string(ParameterScale scale) {
  return scale == ParameterScale::kLog ? "log" : "linear";
}

Status ParameterSpec::Validate() const {
  if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                             "0123456789_") != std::string::npos)
    return invalid_input(fmt::format(
        "parameter name: value '{}' is not a non-empty name of letters, digits and '_'", name));
  ERMCSI_RETURN_IF_ERROR(require_finite(name + ".lower", lower));
  ERMCSI_RETURN_IF_ERROR(require_finite(name + ".upper", upper));
  if (scale == ParameterScale::kLog)
    ERMCSI_RETURN_IF_ERROR(require_greater(name + ".lower (log scale)", lower, 0.0));
  if (!(lower < upper))
    return invalid_input(fmt::format(
        "{}.upper: value {} is outside the allowed range ({}, inf) (bounds inverted or empty)",
        name, format_number(upper), format_number(lower)));
  return require_in_range(name + ".start", start, lower, upper);
}

Expected<ParameterSpace> ParameterSpace::make(std::vector<ParameterSpec> specs) {
  if (specs.empty()) return invalid_input("parameters: the list of free parameters is empty");
  for (std::size_t i = 0; i < specs.size(); ++i) {
    ERMCSI_RETURN_IF_ERROR(specs[i].Validate());
    for (std::size_t j = 0; j < i; ++j)
      if (specs[j].name == specs[i].name)
        return invalid_input(fmt::format("parameters: '{}' is listed twice", specs[i].name));
  }
  ParameterSpace space;
  space.specs_ = std::move(specs);
  space.start_unit_ = space.to_unit(space.start());
  return space;
}

int ParameterSpace::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < specs_.size(); ++i)
    if (specs_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<double> ParameterSpace::to_unit(const std::vector<double>& x) const {
  std::vector<double> u(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ParameterSpec& s = specs_[i];
    if (s.scale == ParameterScale::kLog)
      u[i] = (std::log(x[i]) - std::log(s.lower)) / (std::log(s.upper) - std::log(s.lower));
    else
      u[i] = (x[i] - s.lower) / (s.upper - s.lower);
  }
  return u;
}

std::vector<double> ParameterSpace::from_unit(const std::vector<double>& u) const {
  std::vector<double> x(specs_.size());
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const ParameterSpec& s = specs_[i];
    const double v = std::clamp(u[i], 0.0, 1.0);
    if (i < start_unit_.size() && v == start_unit_[i]) {
      x[i] = s.start;
      continue;
    }
    // The end points map exactly onto the bounds, so "at the bound" is recognisable in reports.
    if (v == 0.0) {
      x[i] = s.lower;
    } else if (v == 1.0) {
      x[i] = s.upper;
    } else if (s.scale == ParameterScale::kLog) {
      x[i] = std::exp(std::log(s.lower) + v * (std::log(s.upper) - std::log(s.lower)));
    } else {
      x[i] = s.lower + v * (s.upper - s.lower);
    }
  }
  return x;
}

std::vector<double> ParameterSpace::start() const {
  std::vector<double> x;
  for (const auto& s : specs_) x.push_back(s.start);
  return x;
}

std::string ParameterSpace::describe(const std::vector<double>& x) const {
  std::string out;
  for (std::size_t i = 0; i < specs_.size() && i < x.size(); ++i) {
    if (i) out += ' ';
    out += specs_[i].name + "=" + format_number(x[i]);
  }
  return out;
}

}  // namespace ermcsi
