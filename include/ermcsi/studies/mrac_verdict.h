// What the MRAC of eq. (3) needs that Er-MCSI does not, judged on the Fig. 5 scenario (normal
// torque limits): the paper's section II claim that MRAC needs a priori knowledge of the plant
// dynamics for its fixed gains K, K_r, while MCS and Er-MCSI need none.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/sim/simulator.h"
#include "ermcsi/studies/paper_claims.h"

namespace ermcsi {

/// The knowledge each controller of the comparison is given, as the report states it.
struct ControllerKnowledge {
  std::string controller;  ///< "mrac", "type1 / type2"
  std::vector<std::string> needs;  ///< one item per piece of plant or design knowledge
};

/// MRAC's list (the robot's inertia M(q*) and viscous damping, i.e. B₀ = M(q*)⁻¹ and A₀, the
/// matching condition on Ā, B̄, P and C_E of the reference model, α and β) and Er-MCSI's
/// (the reference model, P and C_E, the filter parameters; no plant parameter).
std::vector<ControllerKnowledge> controller_knowledge();

/// Section II: MRAC needs the plant dynamics a priori, Er-MCSI does not (and still tracks).
/// `mrac` is eq. (3) with the robot's own inertia and damping, `mrac_wrong` the same with a
/// model at half of them (MracParameters::model_scale 0.5), `type1` Fig. 5(b), all under normal
/// limits. Reproduced when type 1, given no plant parameter, has an IAE no larger than MRAC's on
/// both joints, partly on one, else not reproduced. The wrong-model run shows how much MRAC's
/// tracking rests on the knowledge (ratio of IAE θ1; reported, not decisive).
/// Numbers: iae_theta{1,2}_{mrac,mrac_wrong,type1} (rad s), sink_theta1_{mrac,type1} (rad),
/// ratio_wrong_model.
ClaimVerdict judge_mrac_knowledge(const SimulationResult* mrac, const SimulationResult* mrac_wrong,
                                  const SimulationResult* type1);

}  // namespace ermcsi
