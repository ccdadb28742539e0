// Rendering of `ermcsi-tune run` results (issue 5): the --json object, the terminal summary and
// the Markdown report with its SVG figures (cost over evaluations, step responses). Everything
// shown comes from the TuningRunResult; nothing here simulates or optimises.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/report/markdown.h"
#include "ermcsi/tune/tuning_run.h"

namespace ermcsi {

/// {"controller", "best": {name: value}, "best_cost", "baseline_cost", "evaluations",
///  "rejected", "infeasible", "computed", "cache_hits", "replayed", "wall_seconds", "seed",
///  "threads", "partial", "osp_waived", "stages": [...], "scenarios": [{"scenario", "variant",
///  "baseline": {...metrics}, "tuned": {...}}], "validation": [...], "pid": {... same keys}};
///  non-finite numbers are the strings "inf"/"-inf"/"n/a".
std::string render_tuning_json(const TuningRunResult& run);

/// Plain-text summary for the terminal.
std::string render_tuning_text(const TuningRunResult& run);

/// The Markdown report at `markdown_path` and its SVGs in `<dir>/figures/tuning-*.svg`, ready for
/// write_report_bundle.
std::vector<ReportFile> render_tuning_report(const TuningRunResult& run,
                                             const std::string& markdown_path);

}  // namespace ermcsi
