// Shared helpers of the Python module: library errors become Python exceptions, JSON results
// become Python dicts, and one bind_* function per stage adds its functions to the module.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi::python {

namespace py = pybind11;

/// Throws the library's one-line message: ValueError for invalid input, RuntimeError otherwise.
[[noreturn]] inline void throw_error(const Error& error) {
  if (error.code == ErrorCode::kInvalidInput) throw py::value_error(error.message);
  throw std::runtime_error(error.message);  // pybind11 maps it to RuntimeError
}

inline void check(const Status& status) {
  if (!status.ok()) throw_error(status.error());
}

template <typename T>
T value_or_throw(Expected<T> result) {
  if (!result) throw_error(result.error());
  return std::move(result).value();
}

/// A JSON value as Python objects (dict, list, float, int, bool, str, None), through the json
/// module so that every JSON type maps exactly as json.loads maps it.
inline py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

/// `value` as a T, or ValueError "<field>: expected <what>".
template <typename T>
T cast_arg(const py::object& value, const std::string& field, const std::string& what) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw py::value_error(field + ": expected " + what);
  }
}

/// A number or a sequence of numbers from Python as a list (one value for all joints or one per
/// joint); None → empty optional.
inline std::optional<std::vector<double>> number_list(const py::object& value,
                                                      const std::string& field) {
  if (value.is_none()) return std::nullopt;
  try {
    if (py::isinstance<py::str>(value)) throw py::cast_error();
    if (!py::isinstance<py::sequence>(value)) return std::vector<double>{value.cast<double>()};
    return value.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw py::value_error(field + ": expected a number or a sequence of numbers");
  }
}

void bind_design(py::module_& m);
void bind_verify(py::module_& m);
void bind_sim(py::module_& m);
void bind_tune(py::module_& m);

}  // namespace ermcsi::python
