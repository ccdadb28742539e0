// Reading MAT-file variables (mat_file.h) through libmatio.
#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <filesystem>

#include "ermcsi/core/mat_file.h"
#include "ermcsi/core/parse.h"
#include "matio_handles.h"

namespace ermcsi {
namespace {

using matio_detail::MatFile;
using matio_detail::MatVar;

bool ends_with_mat(std::string_view s) {
  if (s.size() < 4) return false;
  std::string tail(s.substr(s.size() - 4));
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == ".mat";
}

Expected<MatFile> open_for_reading(const MatReference& ref) {
  matio_detail::install_quiet_log();
  std::error_code ec;
  if (!std::filesystem::exists(ref.file, ec))
    return io_error(fmt::format("{}: cannot open {} (no such file)", ref.label(), ref.file));
  if (std::filesystem::is_directory(ref.file, ec))
    return io_error(fmt::format("{}: {} is a directory", ref.label(), ref.file));
  MatFile mat(Mat_Open(ref.file.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    matio_detail::take_last_message();
    return io_error(fmt::format("{}: {} cannot be read as a MAT-file (v4, v5 or v7.3)",
                                ref.label(), ref.file));
  }
  return mat;
}

// The variables of an open file, for "no such variable (the file holds: ...)".
std::string variable_names(mat_t* mat) {
  std::string names;
  Mat_Rewind(mat);
  for (int i = 0; i < 20; ++i) {
    MatVar info(Mat_VarReadNextInfo(mat));
    if (!info) break;
    if (info->name != nullptr) names += fmt::format("{}{}", names.empty() ? "" : ", ", info->name);
  }
  matio_detail::take_last_message();
  return names.empty() ? "no variables" : "the file holds: " + names;
}

// The whole variable, read after its header says it exists.
Expected<MatVar> read_variable(const MatReference& ref) {
  auto mat = open_for_reading(ref);
  if (!mat) return mat.error();
  MatVar info(Mat_VarReadInfo(mat->get(), ref.variable.c_str()));
  if (!info)
    return invalid_input(fmt::format("{}: no variable '{}' in {} ({})", ref.label(), ref.variable,
                                     ref.file, variable_names(mat->get())));
  MatVar var(Mat_VarRead(mat->get(), ref.variable.c_str()));
  if (!var) {
    const std::string why = matio_detail::take_last_message();
    return io_error(fmt::format("{}: cannot read the variable{}{}", ref.label(),
                                why.empty() ? "" : ": ", why));
  }
  return var;
}

}  // namespace

Expected<std::optional<MatReference>> parse_mat_reference(std::string_view text) {
  std::size_t at = std::string_view::npos;
  for (std::size_t i = 0; i + 5 <= text.size(); ++i)
    if (text[i + 4] == ':' && ends_with_mat(text.substr(0, i + 4))) at = i + 4;
  if (at == std::string_view::npos) {
    if (ends_with_mat(text))
      return invalid_input(fmt::format(
          "{}: a MAT-file needs the variable to read, as {}:NAME", text, text));
    return std::optional<MatReference>();
  }
  MatReference ref{std::string(text.substr(0, at)), std::string(text.substr(at + 1))};
  if (!matio_detail::valid_variable_name(ref.variable))
    return invalid_input(fmt::format("{}: '{}' is no MATLAB variable name (a letter, then letters, "
                                     "digits or '_', at most 63)", text, ref.variable));
  return std::optional<MatReference>(std::move(ref));
}

Expected<Eigen::MatrixXd> read_mat_matrix(const MatReference& ref) {
  auto var = read_variable(ref);
  if (!var) return var.error();
  const matvar_t& v = **var;
  const std::string expected = "expected a real double matrix";
  if (v.class_type != MAT_C_DOUBLE && v.class_type != MAT_C_SINGLE)
    return invalid_input(fmt::format("{}: is a {} {} array, {}", ref.label(),
                                     matio_detail::dims_text(v), matio_detail::class_name(v),
                                     expected));
  if (v.isComplex)
    return invalid_input(fmt::format("{}: is complex, {}", ref.label(), expected));
  if (v.rank != 2)
    return invalid_input(fmt::format("{}: is {} ({} dimensions), {}", ref.label(),
                                     matio_detail::dims_text(v), v.rank, expected));
  if (v.dims[0] == 0 || v.dims[1] == 0 || v.data == nullptr)
    return invalid_input(fmt::format("{}: is empty ({}), {}", ref.label(),
                                     matio_detail::dims_text(v), expected));
  const auto rows = static_cast<Eigen::Index>(v.dims[0]), cols = static_cast<Eigen::Index>(v.dims[1]);
  Eigen::MatrixXd m(rows, cols);  // both column-major, as MATLAB stores arrays
  if (v.class_type == MAT_C_DOUBLE)
    m = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(v.data), rows, cols);
  else
    m = Eigen::Map<const Eigen::MatrixXf>(static_cast<const float*>(v.data), rows, cols)
            .cast<double>();
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i)
      if (!std::isfinite(m(i, j)))
        return invalid_input(fmt::format("{}: entry ({}, {}) is {}, expected finite numbers",
                                         ref.label(), i + 1, j + 1, m(i, j)));
  return m;
}

Expected<std::vector<double>> read_mat_vector(const MatReference& ref) {
  auto m = read_mat_matrix(ref);
  if (!m) return m.error();
  if (m->rows() != 1 && m->cols() != 1)
    return invalid_input(fmt::format("{}: is {}x{}, expected a vector (1xN or Nx1)", ref.label(),
                                     m->rows(), m->cols()));
  return std::vector<double>(m->data(), m->data() + m->size());
}

Expected<std::vector<std::string>> read_mat_strings(const MatReference& ref) {
  auto var = read_variable(ref);
  if (!var) return var.error();
  matvar_t* cell = var->get();
  if (cell->class_type != MAT_C_CELL)
    return invalid_input(fmt::format("{}: is a {} array, expected a cell array of strings",
                                     ref.label(), matio_detail::class_name(*cell)));
  std::vector<std::string> out;
  std::size_t n = 1;
  for (int i = 0; i < cell->rank; ++i) n *= cell->dims[i];
  for (std::size_t k = 0; k < n; ++k) {
    const matvar_t* e = Mat_VarGetCell(cell, static_cast<int>(k));
    if (e == nullptr || e->class_type != MAT_C_CHAR || e->rank != 2 || (e->dims[0] > 1))
      return invalid_input(fmt::format("{}: cell {} is no char row, expected a cell array of "
                                       "strings", ref.label(), k + 1));
    const std::size_t len = e->dims[0] == 0 ? 0 : e->dims[1];
    std::string s(len, '\0');
    for (std::size_t i = 0; i < len; ++i) {
      // v5 files hold 8-bit chars, v7.3 files 16-bit ones.
      const unsigned code = e->data_size == 2 ? static_cast<const mat_uint16_t*>(e->data)[i]
                                              : static_cast<const mat_uint8_t*>(e->data)[i];
      if (code > 127)
        return invalid_input(fmt::format("{}: cell {} holds a non-ASCII character", ref.label(),
                                         k + 1));
      s[i] = static_cast<char>(code);
    }
    out.push_back(std::move(s));
  }
  return out;
}

Expected<std::vector<double>> read_coefficient_argument(std::string_view text,
                                                        const std::string& field) {
  auto ref = parse_mat_reference(text);
  if (!ref) return invalid_input(field + ": " + ref.message());
  if (!*ref) return parse_coefficient_list(text, field);
  auto v = read_mat_vector(**ref);
  if (!v) return make_error(v.error().code, field + ": " + v.message());
  return v;
}

}  // namespace ermcsi
