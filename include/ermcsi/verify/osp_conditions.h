// Closed-form OSP conditions for the paper's filters (section IV-D, eqs. 21–22) and the PI law
// of Remark 1, derived by hand and checked in tests against the exact numeric verdict
// (passivity.h). With c = βε + α and x = ω²:
//
//   G_P = β + α/(s+ε) = (βs + c)/(s + ε):
//     Re[1/G_P(jω)] = Re[(ε + jω)(c − jβω)]/|βjω + c|² = (εc + βx)/(c² + β²x),
//     a Möbius function of x, monotone on [0, ∞): ρ* = min(ε/c, 1/β) = ε/(βε + α) (at ω = 0,
//     since α > 0). OSP ⇔ ε > 0 (stability needs ε > 0 as well).
//
//   K_F path (1/(s+ε0)) G_F = (βs + c)/((s + ε0)(s + ε)):
//     Re[1/K(jω)] = [(ε0ε − x)c + β(ε0 + ε)x]/(c² + β²x) = (ε0εc + (βε0 − α)x)/(c² + β²x),
//     also monotone: ρ* = min(ε0ε/(βε + α), (βε0 − α)/β²), the first at ω = 0, the second the
//     limit ω → ∞. OSP ⇔ ε > 0, ε0 > 0 and βε0 > α. (No need for ε = ε0; the issue's
//     "for ε = ε0, OSP exactly when β·ε0 > α" is the special case.)
//
//   Type-2 G_P = β/(γ²s² + τγs + 1): Re[1/G_P(jω)] = (1 − γ²ω²)/β → −∞: never OSP for γ > 0;
//     Re G_P(jω) < 0 exactly for ω > 1/γ.
//
//   PI law β + α/s (ε = 0): a pole at s = 0 (not asymptotically stable) and
//     Re[1/G] = βx/(α² + β²x), so ρ* = 0 at ω = 0: not OSP (Remark 1); its K_F path
//     (βs + α)/(s(s + ε0)) has ρ* = min(0, (βε0 − α)/β²) <= 0.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/verify/paper_filters.h"

namespace ermcsi {

/// One closed-form condition, as text and evaluated at the given parameters.
struct OspCondition {
  std::string filter;     ///< "G_P" or "G_F/(s+eps0)"
  std::string condition;  ///< e.g. "beta*eps0 > alpha"
  std::string evaluated;  ///< e.g. "1e+08 > 1e+07"
  bool holds = false;
};

/// The closed-form verdict for one filter of the pair.
struct ClosedFormFilter {
  std::string name;
  std::string formula;  ///< ρ* as a formula, e.g. "min(eps0*eps/(beta*eps+alpha), ...)"
  double index = 0.0;   ///< ρ* from the formula; −inf when unbounded below
  bool osp = false;     ///< all its conditions hold
};

struct ClosedFormVerdict {
  FilterType type = FilterType::kType1;
  FilterParameters parameters;
  std::vector<OspCondition> conditions;
  ClosedFormFilter gp, kf;
};

/// Closed-form conditions for the pair of `type` (validates `params` first).
Expected<ClosedFormVerdict> closed_form_osp(FilterType type, const FilterParameters& params);

}  // namespace ermcsi
