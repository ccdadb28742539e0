// Parsers for the small text formats users type: numbers, coefficient lists ("1, 2e3, 0.5") and
// matrix files (one row per line, numbers separated by spaces or commas, '#' starts a comment).
// All are total: they return a value or a one-line error naming the field (or file and line).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <string_view>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// Parses one finite double in full (no trailing text). `field` names it in the error.
Expected<double> parse_number(std::string_view text, const std::string& field);

/// Parses "a, b, c" (commas and/or spaces) into finite doubles; an empty list is an error.
Expected<std::vector<double>> parse_coefficient_list(std::string_view text,
                                                     const std::string& field);

/// Parses a matrix from text: rows on lines, entries separated by spaces/commas/tabs, '#'
/// comments and blank lines ignored. Ragged rows, non-numbers and non-finite entries are errors
/// naming `source` and the 1-based line. An input with no rows is an error.
Expected<Eigen::MatrixXd> parse_matrix_text(std::string_view text, const std::string& source);

/// Reads and parses a matrix file (see parse_matrix_text).
Expected<Eigen::MatrixXd> read_matrix_file(const std::string& path);

}  // namespace ermcsi
