#include "ermcsi/report/markdown.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ermcsi/core/file_io.h"

namespace ermcsi {

std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows) {
  auto cell = [](const std::string& text) {
    std::string out;
    for (char c : text) {
      if (c == '|')
        out += "\\|";
      else if (c == '\n')
        out += ' ';
      else
        out += c;
    }
    return out;
  };
  std::string md = "|";
  for (const auto& h : header) md += " " + cell(h) + " |";
  md += "\n|";
  for (size_t i = 0; i < header.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& row : rows) {
    md += "|";
    for (size_t i = 0; i < header.size(); ++i) md += " " + (i < row.size() ? cell(row[i]) : "") + " |";
    md += "\n";
  }
  return md;
}

std::string fmt_sig(double value, int digits) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) return "0";
  digits = std::clamp(digits, 1, 17);
  return fmt::format("{:.{}g}", value, digits);
}

std::string fmt_matrix(const Eigen::MatrixXd& m, int digits) {
  std::vector<std::string> cells;
  size_t width = 0;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      cells.push_back(fmt_sig(m(i, j), digits));
      width = std::max(width, cells.back().size());
    }
  std::string out = "```\n";
  size_t k = 0;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      out += fmt::format("{}{:>{}}", j == 0 ? "" : "  ", cells[k++], width);
    out += "\n";
  }
  return out + "```\n";
}

Status write_report_bundle(const std::vector<ReportFile>& files) {
  for (const auto& f : files) ERMCSI_RETURN_IF_ERROR(check_writable(f.path));
  // Markdown last: a reader never sees a report whose figures are missing.
  std::vector<const ReportFile*> order;
  for (const auto& f : files)
    if (f.path.size() < 3 || f.path.substr(f.path.size() - 3) != ".md") order.push_back(&f);
  for (const auto& f : files)
    if (f.path.size() >= 3 && f.path.substr(f.path.size() - 3) == ".md") order.push_back(&f);
  for (const ReportFile* f : order) ERMCSI_RETURN_IF_ERROR(write_file_atomic(f->path, f->content));
  return Status::Ok();
}

std::string relative_link(const std::string& from_file, const std::string& to_file) {
  namespace fs = std::filesystem;
  const fs::path base = fs::path(from_file).parent_path();
  const fs::path rel =
      fs::path(to_file).lexically_relative(base.empty() ? fs::path(".") : base);
  return rel.empty() ? to_file : rel.generic_string();
}

}  // namespace ermcsi
