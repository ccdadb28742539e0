// Renders a robustness campaign (campaign/campaign.h): the --json summary (no wall times, so runs
// compare byte for byte), the terminal text, and the Markdown report with histogram and ECDF plots
// per metric and controller.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ermcsi/campaign/campaign.h"
#include "ermcsi/report/markdown.h"

namespace ermcsi {

/// The summary: campaign settings, per controller the outcomes, per metric mean, sd, extremes,
/// 5/50/95 % quantiles with bootstrap intervals and the worst sample with its values, the
/// requirement-violation probabilities, and the paired differences. Deterministic.
nlohmann::json campaign_json(const CampaignSpec& spec, const CampaignResult& result);

/// A few lines per controller for the terminal.
std::string campaign_text(const CampaignSpec& spec, const CampaignResult& result);

/// The Markdown report at `path` and its SVG figures (beside it, `<stem>-<metric>-hist.svg`,
/// `<stem>-<metric>-ecdf.svg`). `command` is the regeneration command; `wall_seconds` is stated.
std::vector<ReportFile> campaign_report_files(const CampaignSpec& spec,
                                              const CampaignResult& result,
                                              const std::string& path, const std::string& command);

}  // namespace ermcsi
