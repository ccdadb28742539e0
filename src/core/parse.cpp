#include "ermcsi/core/parse.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "ermcsi/core/file_io.h"

namespace ermcsi {
namespace {

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

// strtod rather than std::from_chars: GCC 12's from_chars for double is fine, but strtod also
// accepts the "1e9"/"inf" spellings users type and we then reject non-finite values explicitly.
// The C locale is used throughout the tools, so '.' is the decimal point.
bool parse_token(std::string_view token, double* out) {
  std::string buffer(token);
  if (buffer.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(buffer.c_str(), &end);
  if (end != buffer.c_str() + buffer.size()) return false;
  *out = v;  // overflow gives +-inf, which the callers reject as non-finite
  return true;
}

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !is_separator(line[j])) ++j;
    if (j > i) tokens.push_back(line.substr(i, j - i));
    i = j;
  }
  return tokens;
}

std::string quote(std::string_view text) {
  constexpr size_t kMax = 40;
  std::string shown(text.substr(0, kMax));
  for (char& c : shown) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  }
  return "'" + shown + (text.size() > kMax ? "...'" : "'");
}

}  // namespace

Expected<double> parse_number(std::string_view text, const std::string& field) {
  size_t b = 0, e = text.size();
  while (b < e && (text[b] == ' ' || text[b] == '\t')) ++b;
  while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t')) --e;
  double v = 0;
  if (!parse_token(text.substr(b, e - b), &v)) {
    return invalid_input(fmt::format("{}: {} is not a number", field, quote(text)));
  }
  if (!std::isfinite(v)) {
    return invalid_input(fmt::format("{}: {} is not a finite number", field, quote(text)));
  }
  return v;
}

Expected<std::vector<double>> parse_coefficient_list(std::string_view text,
                                                     const std::string& field) {
  std::vector<double> values;
  for (std::string_view token : split_tokens(text)) {
    auto v = parse_number(token, field);
    if (!v) return v.error();
    values.push_back(*v);
  }
  if (values.empty()) {
    return invalid_input(fmt::format("{}: the list is empty (expected numbers separated by commas)",
                                     field));
  }
  return values;
}

Expected<Eigen::MatrixXd> parse_matrix_text(std::string_view text, const std::string& source) {
  std::vector<std::vector<double>> rows;
  size_t line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t nl = text.find('\n', pos);
    std::string_view line =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const auto tokens = split_tokens(line);
    if (tokens.empty()) continue;
    std::vector<double> row;
    for (std::string_view token : tokens) {
      double v = 0;
      if (!parse_token(token, &v)) {
        return invalid_input(
            fmt::format("{}:{}: {} is not a number", source, line_no, quote(token)));
      }
      if (!std::isfinite(v)) {
        return invalid_input(
            fmt::format("{}:{}: {} is not a finite number", source, line_no, quote(token)));
      }
      row.push_back(v);
    }
    if (!rows.empty() && row.size() != rows.front().size()) {
      return invalid_input(fmt::format("{}:{}: row has {} entries but the first row has {}",
                                       source, line_no, row.size(), rows.front().size()));
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) return invalid_input(fmt::format("{}: no matrix rows found", source));
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    static_cast<Eigen::Index>(rows.front().size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t j = 0; j < rows[i].size(); ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  return m;
}

Expected<Eigen::MatrixXd> read_matrix_file(const std::string& path) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  return parse_matrix_text(*text, path);
}

}  // namespace ermcsi
