// Rendering of a DesignResult (section III-D, IV-C): the Markdown report of
// `ermcsi-design synthesize --report`, its SVG figure, and the `--json` object.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ermcsi/design/compensator.h"
#include "ermcsi/report/markdown.h"

namespace ermcsi {

/// The JSON object of `--json`: at least Abar, Bbar, B_E, Q, P, C_E (arrays of rows),
/// residual, relative_residual, condition, sep, symmetry_error, min_eig_P, hurwitz, spr, plus
/// the inputs, every check, the closed-form comparison (or null) and the SPR evidence.
/// Non-finite numbers become null.
nlohmann::json design_result_json(const DesignResult& result);

/// The JSON object of `ermcsi-design lyap --json`: {"equation", "n", "A", "Q", "P" (arrays of
/// rows), "eigenvalues_A" ([re, im] pairs), "spectral_abscissa", "hurwitz", "min_eig_P",
/// "residual", "relative_residual", "residual_tolerance", "residual_ok", "symmetry_error",
/// "sep", "condition", "condition_method", "forward_error_bound",
/// "forward_error_bound_rigorous", "passed", "reason"}. Non-finite numbers as json_number.
nlohmann::json lyap_result_json(const LyapResult& result, const Eigen::MatrixXd& A,
                                const Eigen::MatrixXd& Q);

/// The sliding-surface reading of y_E = C_E x_PE (eq. 13 with eq. 20) for joint i, e.g.
/// "y_E1 = 0.075 x_PE1 + 0.005625 x_PE1'" (derivatives as primes; zero terms dropped).
std::string sliding_surface(const DesignResult& result, int joint, int digits = 6);

/// Path of the figure written beside `markdown_path`: "<dir>/<stem>-spr.svg".
std::string design_report_svg_path(const std::string& markdown_path);

/// The Markdown report and its figure: files `markdown_path` and, beside it, `<stem>-spr.svg`
/// (λ_min(He G(jω)) over the grid). `command` is the regeneration command line.
std::vector<ReportFile> design_report_files(const DesignResult& result,
                                            const std::string& markdown_path,
                                            const std::string& command);

}  // namespace ermcsi
