#include "matio_handles.h"

#include <fmt/format.h>

#include <cctype>
#include <mutex>

namespace ermcsi::matio_detail {
namespace {

thread_local std::string last_message;

// matio calls this for every message; errors and criticals are kept, the rest dropped.
void quiet_log(int level, char* message) {
  if ((level == MATIO_LOG_LEVEL_ERROR || level == MATIO_LOG_LEVEL_CRITICAL) && message != nullptr)
    last_message = message;
}

}  // namespace

void install_quiet_log() {
  static std::once_flag once;
  std::call_once(once, [] { Mat_LogInitFunc("ermcsi", quiet_log); });
}

std::string take_last_message() {
  std::string m;
  m.swap(last_message);
  return m;
}

std::string class_name(const matvar_t& var) {
  switch (var.class_type) {
    case MAT_C_DOUBLE: return "double";
    case MAT_C_SINGLE: return "single";
    case MAT_C_CHAR: return "char";
    case MAT_C_CELL: return "cell";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_OBJECT: return "object";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_FUNCTION: return "function handle";
    case MAT_C_OPAQUE: return "opaque object";
    case MAT_C_INT8: case MAT_C_INT16: case MAT_C_INT32: case MAT_C_INT64:
    case MAT_C_UINT8: case MAT_C_UINT16: case MAT_C_UINT32: case MAT_C_UINT64:
      return var.isLogical ? "logical" : "integer";
    case MAT_C_EMPTY: return "empty";
  }
  return "unknown";
}

bool valid_variable_name(std::string_view name) {
  if (name.empty() || name.size() > 63 || !std::isalpha(static_cast<unsigned char>(name[0])))
    return false;
  for (char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

std::string dims_text(const matvar_t& var) {
  std::string s;
  for (int i = 0; i < var.rank; ++i) s += fmt::format("{}{}", i ? "x" : "", var.dims[i]);
  return s.empty() ? "0x0" : s;
}

}  // namespace ermcsi::matio_detail
