#include "ermcsi/core/parse.h"

#include "ermcsi/core/mat_file.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <optional>

#include "ermcsi/core/file_io.h"

namespace ermcsi {
namespace {

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }
bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trim_blank(std::string_view text) {
  size_t b = 0, e = text.size();
  while (b < e && is_blank(text[b])) ++b;
  while (e > b && is_blank(text[e - 1])) --e;
  return text.substr(b, e - b);
}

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
  // MATLAB / Python syntax: one pair of brackets around the whole list ("[1 2 100]").
  std::string_view body = trim_blank(text);
  if (!body.empty() && body.front() == '[') {
    if (body.size() < 2 || body.back() != ']')
      return invalid_input(fmt::format("{}: {} opens '[' but does not end with ']'", field,
                                       quote(text)));
    body = trim_blank(body.substr(1, body.size() - 2));
  }
  if (body.find_first_of("[]") != std::string_view::npos)
    return invalid_input(fmt::format(
        "{}: {} has a bracket that does not enclose the whole list (write numbers, optionally "
        "in one pair of [ ])",
        field, quote(text)));
  if (body.find(';') != std::string_view::npos)
    return invalid_input(fmt::format(
        "{}: {} has ';', which starts a new matrix row; a coefficient list is one row of numbers "
        "separated by commas or spaces",
        field, quote(text)));
  std::vector<double> values;
  for (std::string_view token : split_tokens(body)) {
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
  // Pass 1: the lines without their '#' comments, and MATLAB's optional brackets around the whole
  // matrix, which are blanked out (after checking there is exactly one pair, at the ends).
  std::vector<std::string> lines;
  for (size_t pos = 0; pos <= text.size();) {
    const size_t nl = text.find('\n', pos);
    std::string_view line =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    line = line.substr(0, line.find('#'));
    lines.emplace_back(line);
  }
  struct Place {
    size_t line = 0, column = 0;
  };
  std::vector<Place> opens, closes;
  std::optional<Place> first, last;  // first and last character that is not blank
  for (size_t i = 0; i < lines.size(); ++i)
    for (size_t j = 0; j < lines[i].size(); ++j) {
      const char c = lines[i][j];
      if (c == '[') opens.push_back({i, j});
      if (c == ']') closes.push_back({i, j});
      if (!is_blank(c) && c != ';') {
        if (!first) first = Place{i, j};
        last = Place{i, j};
      }
    }
  if (!opens.empty() || !closes.empty()) {
    auto at = [&](const Place& p) { return fmt::format("{}:{}", source, p.line + 1); };
    if (opens.size() != 1 || closes.size() != 1) {
      const Place& p = opens.size() > 1 ? opens[1] : closes.size() > 1 ? closes[1]
                                                   : opens.empty() ? closes[0] : opens[0];
      return invalid_input(fmt::format(
          "{}: unbalanced or nested brackets: a matrix is either plain rows or one [ ... ] with "
          "rows separated by ';' or new lines",
          at(p)));
    }
    const Place& o = opens[0];
    const Place& c = closes[0];
    if (o.line != first->line || o.column != first->column)
      return invalid_input(fmt::format("{}: '[' must come before the first number", at(o)));
    if (c.line != last->line || c.column != last->column)
      return invalid_input(fmt::format(
          "{}: ']' must come after the last number (only ';' may follow it)", at(c)));
    lines[o.line][o.column] = ' ';
    lines[c.line][c.column] = ' ';
  }

  // Pass 2: rows end at a new line or at ';'; empty rows are skipped (as MATLAB does).
  std::vector<std::vector<double>> rows;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = lines[i];
    const size_t line_no = i + 1;
    for (size_t pos = 0; pos <= line.size();) {
      const size_t semicolon = line.find(';', pos);
      const std::string_view segment = line.substr(
          pos, semicolon == std::string_view::npos ? std::string_view::npos : semicolon - pos);
      pos = semicolon == std::string_view::npos ? line.size() + 1 : semicolon + 1;
      const auto tokens = split_tokens(segment);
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
        return invalid_input(fmt::format("{}:{}: row {} has {} entries but the first row has {}",
                                         source, line_no, rows.size() + 1, row.size(),
                                         rows.front().size()));
      }
      rows.push_back(std::move(row));
    }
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

Expected<Eigen::MatrixXd> read_matrix_argument(const std::string& text, const std::string& field) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first != std::string::npos && text[first] == '[')
    return parse_matrix_text(text, field);  // errors read "--A:1: ..."
  auto m = read_matrix_file(text);
  if (!m) return make_error(m.error().code, field + ": " + m.message());
  return m;
}

Expected<Eigen::MatrixXd> read_matrix_file(const std::string& path) {
  auto ref = parse_mat_reference(path);
  if (!ref) return ref.error();
  if (*ref) return read_mat_matrix(**ref);
  auto text = read_text_file(path);
  if (!text) return text.error();
  return parse_matrix_text(*text, path);
}

}  // namespace ermcsi
