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
#include "ermcsi/verify/paper_filters.h"

namespace ermcsi {

/// The exact OSP verdict (verify/passivity.h, as in reports/paper/filters-*.md) of the filters
/// of one run's own (α, β, γ, ε, ε0): the Proposition's stability guarantee needs both G_P and
/// the K_F path (1/(q+ε0)) G_F OSP.
struct RunOspVerdict {
  bool checked = false;  ///< false for controllers without the paper's filters (PID)
  FilterType type = FilterType::kType1;
  FilterParameters parameters;
  bool gp_osp = false, kf_osp = false;
  double gp_index = 0.0, kf_index = 0.0;  ///< ρ* = inf Re[1/G(jω)]; −inf when unbounded below
  std::string gp_reason, kf_reason;       ///< one line each, from the verifier
  /// G_P's bands with Re G_P(jω) < 0, rad/s (`high` may be inf).
  std::vector<std::pair<double, double>> gp_negative_bands;
  std::string error;  ///< why the check failed (then checked is false)
  bool osp() const { return checked && gp_osp && kf_osp; }
};

/// The verdict for `spec` (type 1 and type 2 only; other kinds give checked = false).
RunOspVerdict run_osp_verdict(const ControllerSpec& spec);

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
  RunOspVerdict osp;       ///< the filter verdict of this run's parameters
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

/// The 18 runs of Figs. 5–9 in report order (the paper's 14 and the extras: type 2 at γ 0.01 under
/// strict limits, the PID on the t_s 0.35 s model of Fig. 7, and two MRAC runs of eq. (3) on Fig. 5's
/// scenario), not yet simulated, with noise seed `seed` and the PID gains of `options`
/// (pid_normal, pid_strict).
std::vector<PaperRun> paper_runs(std::uint64_t seed, const PaperReproductionOptions& options = {});

/// The claims judged from `runs` (paper_runs() ids; a missing or failed run gives kNotJudged).
std::vector<ClaimVerdict> judge_paper_claims(const std::vector<PaperRun>& runs);

/// Runs every simulation of Figs. 5–9 with the default SimulatorOptions (on options.threads
/// threads, longest first; the result does not depend on the thread count) and judges the claims.
/// Errors: kInvalidInput (options). A failed run is recorded in its PaperRun, not an error.
Expected<PaperReproduction> reproduce_paper(const PaperReproductionOptions& options);

}  // namespace ermcsi
