// Errors cross the library boundary as values: Status for "did it work", Expected<T> for
// "a T or the reason why not". Input errors (the caller's fault, exit code 2) are kept apart from
// algorithm outcomes (the numbers said no, exit code 1) as the brief's OSQP example asks.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace ermcsi {

enum class ErrorCode {
  kInvalidInput,      ///< bad option, value out of range, malformed file: exit code 2
  kIoError,           ///< a file could not be read or written: exit code 2
  kNumericalFailure,  ///< an algorithm could not produce a trustworthy answer: exit code 1
  kInterrupted,       ///< the user asked to stop (Ctrl-C): exit code 130
  kTimeLimit,         ///< a wall-time limit was reached: exit code 1
};

/// A one-line message naming the field, the value and the allowed range.
struct Error {
  ErrorCode code = ErrorCode::kInvalidInput;
  std::string message;
};

/// `message` with every control character (a newline or NUL inside an echoed TOML string, a
/// file name) written as a C escape (\n, \t, \x00), so an error stays one printable line
/// whatever the user's input holds.
inline std::string escape_control_chars(std::string message) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(message.size());
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    }
  }
  return out;
}

/// An Error of `code` whose message is kept one printable line (escape_control_chars); every
/// constructor below and each site that re-prefixes an existing error's message goes through it.
inline Error make_error(ErrorCode code, std::string message) {
  return {code, escape_control_chars(std::move(message))};
}
inline Error invalid_input(std::string message) {
  return make_error(ErrorCode::kInvalidInput, std::move(message));
}
inline Error io_error(std::string message) {
  return make_error(ErrorCode::kIoError, std::move(message));
}
inline Error numerical_failure(std::string message) {
  return make_error(ErrorCode::kNumericalFailure, std::move(message));
}

/// Success, or an Error.
class Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}  // NOLINT: implicit by design
  static Status Ok() { return {}; }

  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return *error_; }
  const std::string& message() const { return error_->message; }
  ErrorCode code() const { return error_->code; }

 private:
  std::optional<Error> error_;
};

/// A value of type T, or an Error. A minimal std::expected for C++17.
template <typename T>
class Expected {
 public:
  Expected(T value) : data_(std::in_place_index<0>, std::move(value)) {}  // NOLINT
  Expected(Error error) : data_(std::in_place_index<1>, std::move(error)) {}  // NOLINT
  Expected(const Status& status) : data_(std::in_place_index<1>, status.error()) {}  // NOLINT

  bool ok() const { return data_.index() == 0; }
  explicit operator bool() const { return ok(); }

  const T& value() const& { return std::get<0>(data_); }
  T& value() & { return std::get<0>(data_); }
  T&& value() && { return std::get<0>(std::move(data_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  const Error& error() const { return std::get<1>(data_); }
  const std::string& message() const { return error().message; }
  Status status() const { return ok() ? Status() : Status(error()); }

 private:
  std::variant<T, Error> data_;
};

}  // namespace ermcsi

/// Propagates a failed Status/Expected from the enclosing function. Named ERMCSI_* because
/// Ceres pulls in glog, whose CHECK-family macros would otherwise collide.
#define ERMCSI_RETURN_IF_ERROR(expr)               \
  do {                                             \
    const auto ermcsi_status_ = (expr);            \
    if (!ermcsi_status_.ok()) return ermcsi_status_.error(); \
  } while (0)
