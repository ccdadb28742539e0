// The runs behind the paper's Figs. 5–9 (section IV-E) and the evaluation of its qualitative
// claims against what our simulator measures. Rendering is in report/simulation_report.h.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/sim/simulator.h"

namespace ermcsi {

struct PaperRun {
  std::string id;          ///< file-name friendly, e.g. "fig5-type2"
  std::string figure;      ///< "Fig. 5(c)"
  std::string description;
  Scenario scenario;
  ControllerSpec controller;
  SimulationResult result;  ///< valid when error.empty()
  std::string error;        ///< why the run failed (diverged, too slow), else empty
};

struct PaperClaim {
  std::string claim;     ///< the paper's statement
  std::string measured;  ///< what we measured (numbers from the runs)
  std::string verdict;   ///< "reproduced", "partly", "not reproduced"
};

struct PaperReproduction {
  std::vector<PaperRun> runs;
  std::vector<PaperClaim> claims;
  SimulatorOptions options;
  double wall_seconds = 0.0;
  const PaperRun* find(const std::string& id) const;
};

struct PaperReproductionOptions {
  int threads = 2;             ///< concurrent runs, [1, 64]
  bool check_convergence = true;  ///< rerun every run 100x tighter and report the θ difference
  std::uint64_t seed = 1;      ///< noise seed of the noise and wind-up runs
  Status Validate() const;
};

/// Runs every simulation of Figs. 5–9 with the default SimulatorOptions and evaluates the claims.
Expected<PaperReproduction> reproduce_paper(const PaperReproductionOptions& options);

}  // namespace ermcsi
