// MATLAB MAT-files (v5 and, where libmatio is built with HDF5, v7.3) through libmatio: read one
// real matrix or vector named as "FILE.mat:VARIABLE", write a set of matrices and string lists.
// Every matio handle is closed on every path; errors are values naming "FILE.mat:VARIABLE" and
// what was expected. matio's own log output is silenced (it would add lines to the tools' one-line
// errors): this library installs a quiet log handler the first time it calls matio.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// One variable of a MAT-file, written "FILE.mat:VARIABLE" on the command line and in TOML.
struct MatReference {
  std::string file;      ///< path of the MAT-file, ends in ".mat" (any case)
  std::string variable;  ///< a MATLAB name: a letter, then letters, digits or '_', <= 63 chars
  std::string label() const { return file + ":" + variable; }
};

/// Splits "FILE.mat:VARIABLE" at the last ".mat:" (case-insensitive). nullopt when `text` names
/// no MAT-file: it has no ".mat:" and does not end in ".mat" (a plain text file or a word such as
/// "identity"). Errors: a path ending in ".mat" without a variable, an invalid variable name.
Expected<std::optional<MatReference>> parse_mat_reference(std::string_view text);

/// Reads a real 2-D matrix (MATLAB class double or single; single is widened exactly). Errors,
/// each naming ref.label(): the file is missing or no MAT-file, no such variable (the message
/// lists the ones there), another class (char, cell, struct, integer, logical, sparse), complex,
/// more than 2 dimensions, empty, a non-finite entry.
Expected<Eigen::MatrixXd> read_mat_matrix(const MatReference& ref);

/// As read_mat_matrix, but the variable must be a vector (1 x N or N x 1, N >= 1).
Expected<std::vector<double>> read_mat_vector(const MatReference& ref);

/// Reads a cell array of character row vectors (as write_mat_file writes a string list), in
/// MATLAB's linear (column-major) order. Errors as read_mat_matrix, for a non-cell or a cell
/// holding anything but char rows.
Expected<std::vector<std::string>> read_mat_strings(const MatReference& ref);

/// A matrix or vector argument that is either text or a MAT-file variable: "FILE.mat:VAR" reads
/// a vector (read_mat_vector), anything else is parsed by parse_coefficient_list. `field` names
/// the flag in errors ("--num: filt.mat:b: ...").
Expected<std::vector<double>> read_coefficient_argument(std::string_view text,
                                                        const std::string& field);

enum class MatVersion {
  kV5,   ///< MATLAB 5 format (what MATLAB's -v7 default reads; written uncompressed); any matio build
  kV73,  ///< MATLAB 7.3 (HDF5); only when libmatio is built with HDF5 (mat_version_supported)
};
std::string to_string(MatVersion v);  ///< "5", "7.3"

/// True if this libmatio can write `version` (v7.3 needs HDF5): probed once by creating a file in
/// the system temporary directory, then cached.
bool mat_version_supported(MatVersion version);

/// One variable to write: a real matrix (MATLAB double) or a list of strings (a 1 x N cell array
/// of char rows, ASCII, as MATLAB's {'t', 'theta1'}).
struct MatVariable {
  std::string name;  ///< a MATLAB name (see MatReference::variable)
  std::variant<Eigen::MatrixXd, std::vector<std::string>> value;
};

/// Writes the variables to `path` atomically (a temporary file in the same directory, renamed
/// over `path`; parent directories are created). Errors: an invalid or repeated variable name, a
/// non-finite matrix entry, a non-ASCII string, an unwritable path, an unsupported version; on any
/// error `path` is untouched and no temporary file is left.
Status write_mat_file(const std::string& path, const std::vector<MatVariable>& variables,
                      MatVersion version = MatVersion::kV5);

/// "matio 1.5.23" (the library loaded at run time), for --version.
std::string matio_version();

}  // namespace ermcsi
