// The sections of the Markdown tuning report (tuning_report.h), one function each. Every number
// comes from the TuningRunResult; a section that has nothing to show returns "".
#pragma once

#include <functional>
#include <string>

#include "ermcsi/report/svg_plot.h"
#include "ermcsi/tune/tuning_run.h"

namespace ermcsi {

/// Writes `plot` as a figure named `name` and returns the Markdown link target.
using FigureSink = std::function<std::string(const std::string& name, const Plot& plot)>;

std::string cost_text(double c);  ///< 5 significant digits, or "failed"

std::string tuning_title(const TuningRunResult& run);
/// Parameters, the Σ IAE change per scenario, the requirements verdict and the held-out verdict.
std::string tuning_headline(const TuningRunResult& run);
std::string tuning_requirements_section(const TuningRunResult& run);
std::string tuning_per_joint_section(const TuningRunResult& run);
std::string tuning_validation_section(const TuningRunResult& run);
std::string tuning_profiles_section(const TuningRunResult& run);
std::string tuning_problem_section(const TuningRunResult& run);
std::string tuning_optimizer_section(const TuningRunResult& run, const FigureSink& figure);
std::string tuning_steps_section(const TuningRunResult& run, const FigureSink& figure);
std::string tuning_stability_section(const TuningRunResult& run);
std::string tuning_reproducibility_section(const TuningRunResult& run);

}  // namespace ermcsi
