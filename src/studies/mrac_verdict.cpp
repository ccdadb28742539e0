#include "ermcsi/studies/mrac_verdict.h"

#include <fmt/format.h>

#include <utility>

namespace ermcsi {

std::vector<ControllerKnowledge> controller_knowledge() {
  return {
      {"MRAC",
       {"the robot's inertia M(q*) at a posture q* (B₀ = M(q*)⁻¹ of eq. (5))",
        "the robot's viscous damping D (A₀ of eq. (5))",
        "the matching condition: A₀ − B_E B₀ K = Ā and B_E B₀ K_r = B̄ solvable (the input "
        "reaches only the θ̈ rows, as in eq. (5))",
        "the reference model Ā, B̄ and C_E = B_Eᵀ P (eqs. (6), (14), (15))",
        "the δ-law weights α, β (eq. (1))"}},
      {"type 1 / type 2",
       {"the reference model Ā, B̄ and C_E = B_Eᵀ P (eqs. (6), (14), (15))",
        "the filter parameters α, β, ε, ε₀ (and γ, τ for type 2) (eqs. (8), (21), (22))",
        "no plant parameter: B(t) need only be symmetric positive definite (section III-A)"}},
  };
}

namespace {

std::string num(double v) { return fmt::format("{:.3g}", v); }

// Why `r` cannot be judged from, or empty.
std::string unusable(const char* role, const SimulationResult* r) {
  if (r == nullptr) return fmt::format("the {} run has no result", role);
  if (!r->completed())
    return fmt::format("the {} run did not complete ({}: {})", role, to_string(r->termination),
                       r->termination_detail);
  if (r->metrics.iae.size() < 2) return fmt::format("the {} run has no two-joint metrics", role);
  return "";
}

}  // namespace

ClaimVerdict judge_mrac_knowledge(const SimulationResult* mrac, const SimulationResult* wrong,
                                  const SimulationResult* type1) {
  ClaimVerdict c;
  c.controller = "MRAC (extra)";
  c.test = "the knowledge part holds by construction (what each controller is given, listed "
           "below the table); the runs decide whether type 1 does without it: type 1's IAE <= "
           "MRAC's (true model) on both joints: reproduced; on one: partly; on none: not "
           "reproduced. Not a tuned comparison: MRAC's δ-law weights are its defaults";
  c.would_change = "MRAC with the true model reaching a lower IAE than type 1 on a joint, or type 1 "
                   "needing a plant parameter to reach its IAE";
  c.claim =
      "Section II (extra runs, eq. (3)): MRAC needs a priori knowledge of the plant dynamics for "
      "its fixed gains K, K_r; Er-MCSI needs none";
  std::string why;
  for (const auto& [role, r] : {std::pair<const char*, const SimulationResult*>{"MRAC", mrac},
                                {"MRAC with the half model", wrong},
                                {"type 1 (Fig. 5(b))", type1}})
    if (const std::string u = unusable(role, r); !u.empty()) why += (why.empty() ? "" : "; ") + u;
  if (!why.empty()) {
    c.verdict = Verdict::kNotJudged;
    c.measured = "not judged: " + why;
    return c;
  }
  const auto iae = [](const SimulationResult* r, size_t j) { return r->metrics.iae[j]; };
  const double ratio = iae(wrong, 0) / iae(mrac, 0);
  c.numbers = {{"iae_theta1_mrac", iae(mrac, 0), "rad s"},
               {"iae_theta1_mrac_wrong", iae(wrong, 0), "rad s"},
               {"iae_theta1_type1", iae(type1, 0), "rad s"},
               {"iae_theta2_mrac", iae(mrac, 1), "rad s"},
               {"iae_theta2_mrac_wrong", iae(wrong, 1), "rad s"},
               {"iae_theta2_type1", iae(type1, 1), "rad s"},
               {"sink_theta1_mrac", mrac->metrics.max_sink_theta1, "rad"},
               {"sink_theta1_type1", type1->metrics.max_sink_theta1, "rad"},
               {"ratio_wrong_model", ratio, ""}};
  const int better = (iae(type1, 0) <= iae(mrac, 0)) + (iae(type1, 1) <= iae(mrac, 1));
  c.measured = fmt::format(
      "MRAC's K, K_r come from the arm's inertia M(θ(0)) and damping, which type 1 is never "
      "given. IAE (rad s), θ1 / θ2, normal limits: type 1 {} / {}; MRAC with the true model "
      "{} / {}, with half of it {} / {} (θ1 {}x). θ1 sinks to {} rad with MRAC ({} with type 1): "
      "eq. (3) has no bias term, so it holds gravity only through an error",
      num(iae(type1, 0)), num(iae(type1, 1)), num(iae(mrac, 0)), num(iae(mrac, 1)),
      num(iae(wrong, 0)), num(iae(wrong, 1)), num(ratio), num(mrac->metrics.max_sink_theta1),
      num(type1->metrics.max_sink_theta1));
  if (iae(wrong, 1) < iae(mrac, 1) || iae(wrong, 0) < iae(mrac, 0))
    c.measured += ". The half model does better than the true one on a joint, so these IAEs do not "
                  "measure the value of the knowledge itself";
  c.verdict = better == 2 ? Verdict::kReproduced
              : better == 1 ? Verdict::kPartly
                            : Verdict::kNotReproduced;
  return c;
}

}  // namespace ermcsi
