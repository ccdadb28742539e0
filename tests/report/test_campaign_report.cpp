// The campaign renderers on a synthetic result (no simulation): the JSON carries the statistics
// compute_statistics() produced and no wall time; the Markdown has a table per controller and one
// histogram and one ECDF per metric that varies and applies; PID gets no gain-metric curves.
#include <catch2/catch.hpp>

#include "ermcsi/report/campaign_report.h"

using namespace ermcsi;

namespace {

CampaignSpec spec_with(std::vector<ControllerKind> kinds) {
  CampaignSpec s;
  for (ControllerKind k : kinds) {
    auto loop = paper_closed_loop(*builtin_scenario("paper-normal"), ControllerSpec::paper(k));
    REQUIRE(loop);
    s.controllers.push_back({to_string(k), *loop, ""});
  }
  s.requirements = {{"iae", 0.5}};
  s.samples = 20;
  return s;
}

CampaignResult synthetic(const CampaignSpec& spec) {
  CampaignResult r;
  r.samples = r.finished = spec.samples;
  r.wall_seconds = 123.0;
  const size_t m = sample_metric_names().size();
  for (long i = 0; i < spec.samples; ++i)
    for (int k = 0; k < static_cast<int>(spec.controllers.size()); ++k) {
      SampleRecord rec;
      rec.sample = i;
      rec.controller = k;
      rec.values.payload = 0.1 * i;
      rec.termination = i == 7 ? Termination::kDiverged : Termination::kCompleted;
      for (size_t j = 0; j < m; ++j) rec.metrics.push_back((j == 9 ? 0.0 : 1.0) * (i + 1) * (k + 1) * 0.05);
      r.records.push_back(rec);
    }
  compute_statistics(spec, BootstrapOptions{}, &r);
  return r;
}

}  // namespace

TEST_CASE("campaign JSON: outcomes, worst sample, Wilson probabilities, no wall time") {
  const CampaignSpec spec = spec_with({ControllerKind::kType1, ControllerKind::kPid});
  const CampaignResult r = synthetic(spec);
  const auto j = campaign_json(spec, r);
  CHECK(j.dump().find("wall") == std::string::npos);
  const auto& t1 = j["controllers"][0];
  CHECK(t1["completed"] == 19);
  CHECK(t1["diverged"] == 1);
  // iae = 0.05 (i + 1): the worst completed sample is i = 19; sample 7 (diverged) is left out.
  CHECK(t1["metrics"]["iae"]["worst"]["sample"] == 19);
  CHECK(t1["metrics"]["iae"]["worst"]["values"]["payload"].get<double>() == Approx(1.9));
  CHECK(t1["metrics"]["iae"]["n"] == 19);
  // iae > 0.5 for i >= 10 (10 samples) plus the diverged one: 11 of 20, Wilson interval.
  CHECK(t1["requirements"][0]["violations"] == 11);
  const Interval w = wilson_interval(11, 20);
  CHECK(t1["requirements"][0]["probability"]["lower"].get<double>() == w.lower);
  // PID has no gain metrics; the paired difference pid − type1 of iae is 0.05 (i + 1) > 0.
  CHECK_FALSE(j["controllers"][1]["metrics"].contains("kf_norm_max"));
  CHECK(j["differences"][0]["metric"] == "iae");
  CHECK(j["differences"][0]["probability_better"]["value"] == 0.0);
}

TEST_CASE("campaign Markdown: tables and one histogram and ECDF per varying metric") {
  const CampaignSpec spec = spec_with({ControllerKind::kType1, ControllerKind::kPid});
  const CampaignResult r = synthetic(spec);
  const auto files = campaign_report_files(spec, r, "/tmp/x/robustness.md", "ermcsi-tune campaign");
  // 16 metrics (with stepinfo), position_limit_time constant (0): 15 x 2 plots + the Markdown.
  REQUIRE(files.size() == 2 * (sample_metric_names().size() - 1) + 1);  // all but metric 9 vary
  const std::string& md = files.back().content;
  CHECK(files.back().path == "/tmp/x/robustness.md");
  CHECK(md.find("wall time 123 s") != std::string::npos);
  CHECK(md.find("**Provenance.**") != std::string::npos);  // the footer, with the command
  CHECK(md.find("```\nermcsi-tune campaign\n```") != std::string::npos);
  CHECK(md.find("| iae <= 0.5 | 11 of 20 |") != std::string::npos);
  CHECK(md.find("![iae ecdf](figures/robustness-iae-ecdf.svg)") != std::string::npos);  // beside the others
  for (const ReportFile& f : files) {
    if (f.path.find("kf_norm_max") == std::string::npos) continue;
    CHECK(f.content.find(">type1<") != std::string::npos);  // legend entries
    CHECK(f.content.find(">pid<") == std::string::npos);    // not applicable to PID
  }
}
