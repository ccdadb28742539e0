// Markdown building blocks for the reports, and writing a report with its figures as one unit.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// A GitHub-flavoured Markdown table. Cells are escaped for '|'; rows shorter than the header
/// are padded with empty cells.
std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows);

/// A number with `digits` significant digits ("1.23457e+09", "0.5", "-3"). Never "nan":
/// non-finite values print as "inf", "-inf" or "n/a".
std::string fmt_sig(double value, int digits = 6);

/// A filter's output passivity index ρ* = inf_ω Re[1/G(jω)] (dimensionless; OSP ⇔ stable and
/// ρ* > 0, what the Proposition of section III-D needs of G_P and (1/(q+ε₀))G_F) as every report
/// writes it: `digits` significant digits when finite, and "−∞, no finite index" when
/// Re[1/G(jω)] → −∞, so that no ρ makes G OSP. One wording for a table cell ("**no** (−∞, no
/// finite index)") and for prose ("ρ* = −∞, no finite index"); +∞ prints "∞", NaN "n/a".
std::string rho_star_text(double rho, int digits = 6);

/// A matrix as a fenced code block, one row per line, columns aligned, `digits` significant.
std::string fmt_matrix(const Eigen::MatrixXd& m, int digits = 6);

/// The abbreviated git commit the report writers were built from ("9a493f6abcde"; "…-dirty" when
/// tracked files outside reports/ had uncommitted changes at build time; "unknown" outside a git
/// checkout). Re-queried at every build (cmake/ermcsiBuildCommit.cmake), unlike version.h's
/// configure-time ERMCSI_GIT_COMMIT, so a report never names a commit older than its binary.
const char* build_commit();

/// The footer every report ends with: the ermcsi version, build_commit() and `command`, the exact
/// command line that regenerates the report from the repository root (cli::command_line).
std::string provenance_footer(const std::string& command);

/// The verifier's ASCII formulas and names ("beta*eps0 > alpha", "G_F/(s+eps0)", "w -> inf") in
/// the paper's symbols for Markdown ("β·ε₀ > α", "G_F/(s+ε₀)", "ω → ∞"): one notation per medium
/// (ASCII stays in JSON, CSV, terminal text and file names). Whole words only: eps0, eps, alpha,
/// beta, gamma, tau, rho, w, jw, inf; "->", "^2", "-inf" and a '*' between operands.
std::string markdown_symbols(const std::string& ascii);

/// One file of a report: the Markdown and each SVG figure are separate files.
struct ReportFile {
  std::string path;
  std::string content;
};

/// Checks that every path is writable before writing anything, then writes each file atomically
/// (figures first, the Markdown that links them last), so an error leaves no partial report.
Status write_report_bundle(const std::vector<ReportFile>& files);

/// Relative path from the directory of `from_file` to `to_file`, for links inside a report.
std::string relative_link(const std::string& from_file, const std::string& to_file);

}  // namespace ermcsi
