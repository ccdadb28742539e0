// Settings of `ermcsi-design synthesize` from a TOML file ([design] table) and from the command
// line, as one layered type: DesignOverrides is what one layer gives; apply_design_overrides
// puts it on top of DesignOptions, so "flags override the file" is just applying twice.
//
// TOML format (every key optional; unknown keys are errors):
//   [design]
//   dof = 2                  # m, [1, 64]
//   order = 2                # n, [1, 16]; inferred from coeffs (its length − 1) when absent
//   settling_time = 0.3      # t_s [s], number or one per joint (n = 2; ω_n = 4/t_s, IV-B)
//   wn = 13.3                # ω_n [rad/s], number or per joint (n = 2), instead of t_s
//   zeta = 1.0               # ζ, number or per joint
//   coeffs = [1, 6, 11, 6]   # every joint: sⁿ + ā_n sⁿ⁻¹ + … + ā_1 as [1, ā_n, …, ā_1], descending
//                            # powers of s, leading 1 included (MATLAB's order), instead of t_s / ω_n
//   abar = "abar.txt"        # full mn x mn Ā matrix file (coupled model), relative to this file
//   q = "paper"              # "paper" | "identity" | a matrix file (relative to this file)
//   d = 1.0                  # d of section IV-C, number or per joint, (0.5, inf)
//   condition_warning = 1e8
//   residual_tolerance = 1e-12
//   [[design.joint]]         # optional, one table per joint instead of the model keys above
//   settling_time = 0.3      # or wn, or coeffs; plus zeta
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/design/compensator.h"

namespace ermcsi {

/// What one layer (a TOML file, or the flags) sets. Unset fields leave the options below alone.
struct DesignOverrides {
  std::optional<int> dof, order;
  std::optional<std::vector<double>> settling_time, wn, zeta, coeffs, d;
  std::optional<std::vector<JointModelSpec>> joints;  ///< per-joint tables
  std::optional<std::string> abar_path;  ///< matrix file
  std::optional<std::string> q;          ///< "paper", "identity" or a matrix file
  std::optional<double> condition_warning, residual_tolerance;
  std::string base_dir;  ///< relative file paths are resolved against this ("" = cwd)
  /// How fields are named in messages: "design." for TOML, "--" for flags.
  std::string field_prefix;
  /// TOML layers: locates a validation error of a value this file set ("dof: …" becomes
  /// "file:line:col: design.dof: …", see TableReader::locate); unset for flags.
  std::function<Error(const Error&)> locate;

  /// Whether this layer sets the key ("dof", "order", "d", "q", "abar", "joint", …).
  bool sets(const std::string& key) const;
};

/// `error` from validating options built from `layers` (file first, then flags), located in the
/// file when the field it names was set there last: "cfg.toml:4:7: design.dof: value 100 is
/// outside …". Otherwise unchanged.
Error locate_design_error(const Error& error, const std::vector<const DesignOverrides*>& layers);

/// Applies one layer. A model given in this layer (settling_time / wn / coeffs / joints / abar)
/// replaces the model below; zeta alone adjusts the existing joints. Order is set to 2 by
/// settling_time / wn and to the length of coeffs unless this layer sets it. Errors name the
/// field: conflicting keys, unreadable matrix files, list lengths that fit no joint count.
Status apply_design_overrides(const DesignOverrides& layer, DesignOptions* options);

/// The defaults that follow the model, once every layer (file, then flags) is applied:
///   - an order n != 2 with no model of that order (no coeffs, joint tables or abar in any
///     layer) is one error naming `order` and what to give instead;
///   - q, when no layer set it, is "identity" for a model that is not second order per joint
///     (n != 2, or a full Ā), where the paper's Q (which needs ω_n of n = 2 blocks) is undefined.
/// Each default chosen is described in `notes` (for the output). Errors name the field with the
/// prefix of the layer that set it.
Status resolve_design_defaults(const std::vector<const DesignOverrides*>& layers,
                               DesignOptions* options, std::vector<std::string>* notes);

/// The words `q` accepts besides a matrix file ("paper", "identity"); a value that is neither
/// and names no existing file is refused with them.
std::vector<std::string> q_words();

/// Reads the [design] table of a TOML document (strict: unknown keys are errors).
Expected<DesignOverrides> read_design_overrides(const std::string& path);

/// DesignOptions::paper() with the file applied on top and resolve_design_defaults; validated.
Expected<DesignOptions> load_design_config(const std::string& path);

}  // namespace ermcsi
