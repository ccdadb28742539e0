// RAII owners of libmatio's mat_t and matvar_t and the quiet log handler, shared by the MAT-file
// reader and writer (private to the core stage).
#pragma once

#include <matio.h>

#include <memory>
#include <string>
#include <string_view>

namespace ermcsi::matio_detail {

struct FileCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct VarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatFile = std::unique_ptr<mat_t, FileCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

/// Installs (once, thread-safe) a log handler that drops matio's messages instead of printing
/// them on stderr; the last error-level message of this thread is kept for last_message().
void install_quiet_log();

/// The last error-level message matio logged on this thread ("" if none), then cleared.
std::string take_last_message();

/// "FILE.mat:VAR: is a 3x2 char array" style class name of a variable ("char", "cell", ...).
std::string class_name(const matvar_t& var);

/// A MATLAB variable name: a letter, then letters, digits or '_', at most 63 characters.
bool valid_variable_name(std::string_view name);

/// "3x2" or "2x3x4".
std::string dims_text(const matvar_t& var);

}  // namespace ermcsi::matio_detail
