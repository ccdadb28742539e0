// Parsers for the small text formats users type: numbers, coefficient lists ("1, 2e3, 0.5", or as
// pasted from MATLAB or Python "[1 2 100]") and matrices (one row per line or rows separated by
// ';', numbers separated by spaces or commas, '#' starts a comment; MATLAB's "[0 1; -4 -4]" too).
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

/// Parses "a, b, c" (commas and/or spaces) into finite doubles, optionally inside one pair of
/// brackets as MATLAB and Python write a row vector ("[1 2 100]", "[1, 2, 100]"). Errors: an
/// empty list, a non-number or non-finite entry, unbalanced or inner brackets, and ';' (a matrix
/// row break has no meaning in a list). The order is the caller's: polynomial coefficients are in
/// descending powers of s throughout ermcsi.
Expected<std::vector<double>> parse_coefficient_list(std::string_view text,
                                                     const std::string& field);

/// Parses a matrix from text: rows end at a new line or at ';', entries are separated by
/// spaces/commas/tabs, '#' comments and empty rows are ignored. The whole matrix may be inside
/// one pair of brackets, as MATLAB writes it: "[0 1; -4 -4]", or over several lines
/// "[0 1\n -4 -4]" (a ';' after the closing bracket is allowed). Ragged rows, non-numbers,
/// non-finite entries and misplaced brackets are errors naming `source` and the 1-based line. An
/// input with no rows is an error.
Expected<Eigen::MatrixXd> parse_matrix_text(std::string_view text, const std::string& source);

/// A matrix given on the command line: text starting with '[' is the matrix itself in MATLAB
/// brackets ("[0 1; -4 -4]", parse_matrix_text with source `field`); anything else is a file path
/// (read_matrix_file). Errors name `field` ("--A: ...").
Expected<Eigen::MatrixXd> read_matrix_argument(const std::string& text, const std::string& field);

/// Reads and parses a matrix file (see parse_matrix_text), or, given "FILE.mat:VARIABLE", reads
/// that variable of a MATLAB MAT-file (read_mat_matrix in mat_file.h).
Expected<Eigen::MatrixXd> read_matrix_file(const std::string& path);

}  // namespace ermcsi
