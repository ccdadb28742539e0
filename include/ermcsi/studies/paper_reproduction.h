// The runs behind the paper's Figs. 5–9 (section IV-E) and the verdicts on its qualitative claims
// (studies/paper_claims.h). Rendering is in report/simulation_report.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/sim/simulator.h"
#include "ermcsi/studies/paper_claims.h"

namespace ermcsi {

struct PaperRun {
  std::string id;      ///< file-name friendly, e.g. "fig5-type2"
  std::string figure;  ///< "Fig. 5(c)", or "(extra)" for a run the paper does not show
  std::string description;
  Scenario scenario;
  ControllerSpec controller;
  /// The run, also when it ended early (then result.completed() is false); valid when simulated.
  SimulationResult result;
  bool simulated = false;  ///< the simulator returned a result (false: it returned an error)
  std::string error;       ///< why the run failed (error, divergence, limit), empty when completed
};

struct PaperReproduction {
  std::vector<PaperRun> runs;
  std::vector<ClaimVerdict> claims;  ///< in the order of the paper's figures
  SimulatorOptions options;
  double wall_seconds = 0.0;                          ///< all runs and reruns, s
  const PaperRun* find(const std::string& id) const;  ///< nullptr when there is no such run
};

struct PaperReproductionOptions {
  int threads = 2;                ///< concurrent runs, [1, limits::kMaxThreads]
  bool check_convergence = true;  ///< rerun every run 100x tighter and report the θ difference
  std::uint64_t seed = 1;         ///< noise seed of every run (used by the noise and wind-up runs)
  /// The PID of Fig. 5 (normal limits) and of Fig. 6 (strict limits), as tuned for that regime
  /// (`ermcsi-tune run --controller pid`, the paper re-tuned its PID per regime); unset = our
  /// hand-picked gains (ControllerSpec::paper(kPid), anti-windup on under strict limits).
  std::optional<ControllerSpec> pid_normal, pid_strict;
  std::string pid_normal_source, pid_strict_source;  ///< where the gains come from, for the report
  Status Validate() const;
};

/// The 17 runs of Figs. 5–9 in report order (the paper's 14, an extra type 2 with γ = 0.01 and
/// two extra MRAC runs of eq. (3) on Fig. 5's scenario), not yet simulated, with noise seed
/// `seed` and the PID gains of `options` (pid_normal, pid_strict).
std::vector<PaperRun> paper_runs(std::uint64_t seed, const PaperReproductionOptions& options = {});

/// The claims judged from `runs` (paper_runs() ids; a missing or failed run gives kNotJudged).
std::vector<ClaimVerdict> judge_paper_claims(const std::vector<PaperRun>& runs);

/// Runs every simulation of Figs. 5–9 with the default SimulatorOptions (on options.threads
/// threads, longest first; the result does not depend on the thread count) and judges the claims.
/// Errors: kInvalidInput (options). A failed run is recorded in its PaperRun, not an error.
Expected<PaperReproduction> reproduce_paper(const PaperReproductionOptions& options);

}  // namespace ermcsi
