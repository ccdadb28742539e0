// Rendering of `ermcsi-verify filter` results: the JSON object of issue 3, and the Markdown
// report with its SVG figures (Nyquist plot with the OSP disk, Re[1/G(jω)] over log ω). The
// verdicts come from verify/passivity.h; nothing here computes a passivity property.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ermcsi/report/markdown.h"
#include "ermcsi/verify/band_evidence.h"
#include "ermcsi/verify/osp_conditions.h"
#include "ermcsi/verify/paper_filters.h"
#include "ermcsi/verify/passivity.h"

namespace ermcsi {

/// One `ermcsi-verify filter` run.
struct FilterRun {
  std::string command;                   ///< regeneration command (cli::command_line)
  std::optional<FilterType> type;        ///< set for --type runs (the paper's filters)
  FilterParameters parameters;           ///< used when `type` is set
  std::vector<FilterVerdict> verdicts;   ///< in order; for --type: G_P, G_F/(s+eps0)
  std::optional<ClosedFormVerdict> closed_form;  ///< for --type runs
  /// For --band with --type: what the band covers of the closed loop and the noise, and the
  /// scenario that supplied them (the paper's Fig. 8 noise and reference model).
  std::optional<BandEvidence> band_evidence;
  std::string band_evidence_source;

  bool all_osp() const;
};

/// {"osp": bool, "filters": [{"name", "num", "den", "poles", "stable", "osp",
///  "output_passivity_index", "input_passivity_index", "worst_frequency",
///  "negative_real_bands", "grid_check": {...}, ...}], ...}; infinities are "inf"/"-inf".
std::string render_filter_json(const FilterRun& run);

/// Plain-text summary for the terminal (the verdicts' FullReport plus closed-form conditions).
std::string render_filter_text(const FilterRun& run);

/// The Markdown report at `markdown_path` and its SVG figures in `<dir>/figures/`, ready for
/// write_report_bundle. States plainly which of the paper's claims hold (for --type runs).
std::vector<ReportFile> render_filter_report(const FilterRun& run, const std::string& markdown_path);

}  // namespace ermcsi
