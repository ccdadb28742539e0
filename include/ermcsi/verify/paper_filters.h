// The adaptive gain filters of the paper (section IV-D): type 1 (eq. 21), type 2 (eq. 22), and
// the standard MRAC/MCS "PI" law beta + alpha/q (Remark 1), plus the K_F path (1/(q+eps0)) G_F
// of eq. (19) that the Proposition requires to be OSP.
#pragma once

#include <string>

#include "ermcsi/core/status.h"
#include "ermcsi/verify/transfer_function.h"

namespace ermcsi {

enum class FilterType {
  kType1,  ///< G_P = G_F = beta + alpha/(q + eps)                       eq. (21)
  kType2,  ///< G_P = beta/(gamma^2 q^2 + tau gamma q + 1), G_F as type 1 eq. (22)
  kPi,     ///< G_P = G_F = beta + alpha/q (standard MRAC/MCS law)       Remark 1
};

/// Parses "1"/"type1", "2"/"type2", "pi". Error names `field` and the allowed values.
Expected<FilterType> parse_filter_type(const std::string& text, const std::string& field);
std::string to_string(FilterType type);

/// Parameters of the paper's filters; defaults are the paper's (section IV-E).
struct FilterParameters {
  double alpha = 1e7;   ///< integral-like weight, dimensionless, (0, inf)           eq. (21)
  double beta = 1e9;    ///< proportional weight, dimensionless, (0, inf)            eq. (21)
  double eps = 0.1;     ///< leak of the G_F/G_P first-order filter, 1/s, [0, inf)   eq. (21)
  double eps0 = 0.1;    ///< leak of the x_FE filter, 1/s, [0, inf)                  eq. (8)
  double gamma = 0.01;  ///< time constant of type-2 G_P, s, (0, inf)                eq. (22)
  double tau = 1.4142135623730951;  ///< twice the damping of type-2 G_P, (0, inf)  eq. (22)

  /// Checks every field for finiteness and range; messages name the field ("alpha", ...).
  Status Validate() const;
};

/// The two gain filters of one controller. G_F is what multiplies y_E x_FE^T in eq. (18).
struct FilterPair {
  TransferFunction G_P;  ///< name "G_P"
  TransferFunction G_F;  ///< name "G_F"
};

/// Builds G_P and G_F of the given type (validates `params` first).
Expected<FilterPair> paper_filter_pair(FilterType type, const FilterParameters& params);

/// The K_F path (1/(q + eps0)) G_F(q) of eq. (19), named "G_F/(s+eps0)".
TransferFunction kf_path(const TransferFunction& g_f, double eps0);

}  // namespace ermcsi
