// The design and filter report writers: the provenance footer every report ends with, the SPR
// section's reading of a constant weighted measure, the filter report's Bode figure with its
// shaded failing band, the band evidence, and one notation (ε₀, no "-inf").
#include <catch2/catch.hpp>

#include <regex>
#include <string>

#include "ermcsi/design/compensator.h"
#include "ermcsi/report/design_report.h"
#include "ermcsi/report/filter_report.h"
#include "ermcsi/report/markdown.h"
#include "ermcsi/verify/paper_filters.h"
#include "ermcsi/verify/passivity.h"
#include "ermcsi/version.h"

using namespace ermcsi;

namespace {

const ReportFile* find_file(const std::vector<ReportFile>& files, const std::string& suffix) {
  for (const auto& f : files)
    if (f.path.size() >= suffix.size() &&
        f.path.compare(f.path.size() - suffix.size(), suffix.size(), suffix) == 0)
      return &f;
  return nullptr;
}

FilterRun type2_run(double gamma, std::pair<double, double> band) {
  FilterRun run;
  run.command = "ermcsi-verify filter --type 2 --band 0,50 --report r/filters-type2.md";
  run.type = FilterType::kType2;
  run.parameters.gamma = gamma;
  auto pair = paper_filter_pair(FilterType::kType2, run.parameters);
  REQUIRE(pair.ok());
  run.closed_form = *closed_form_osp(FilterType::kType2, run.parameters);
  FilterCheckOptions options;
  options.band = band;
  for (const auto& g : {pair->G_P, kf_path(pair->G_F, run.parameters.eps0)}) {
    auto v = check_filter(g, options);
    REQUIRE(v.ok());
    run.verdicts.push_back(*v);
  }
  run.band_evidence = *band_evidence(band.second, 4.0 / 0.3, 1.0, 0.01);
  run.band_evidence_source = "scenario paper-noise (Fig. 8)";
  return run;
}

}  // namespace

TEST_CASE("build_commit names a git commit (or says unknown), and the footer carries it",
          "[report][provenance]") {
  const std::string commit = build_commit();
  // A source tree outside git is the only way to get "unknown"; version.h's configure-time query
  // then says the same.
  if (commit == "unknown") {
    CHECK(std::string(kGitCommit) == "unknown");
  } else {
    CHECK(std::regex_match(commit, std::regex("[0-9a-f]{12}(-dirty)?")));
  }
  const std::string footer = provenance_footer("ermcsi-design synthesize --report 'a b.md'");
  CHECK(footer.find("**Provenance.**") != std::string::npos);
  CHECK(footer.find(std::string("ermcsi ") + kVersionString) != std::string::npos);
  CHECK(footer.find("```\nermcsi-design synthesize --report 'a b.md'\n```") != std::string::npos);
  if (commit != "unknown")
    CHECK(footer.find("`" + commit.substr(0, 12) + "`") != std::string::npos);
  CHECK((commit.find("-dirty") == std::string::npos) ==
        (footer.find("uncommitted changes") == std::string::npos));
}

TEST_CASE("design report: the constant weighted measure is called constant, with 1/ω_n³",
          "[report][design]") {
  auto d = synthesize(DesignOptions::paper(2, 0.3, 1.0, 1.0));
  REQUIRE(d.ok());
  // Section IV-C with d = ζ = 1: He G_i(jω) = 1/(ω_n (ω_n² + ω²)), so (1 + (ω/ω_n)²) He G = 1/ω_n³.
  const double wn = 4.0 / 0.3;
  CHECK(d->spr_verdict.weighted_constant());
  // The grid's top (1e4 ω_c) computes it to ~ε·1e8 (cancellation in He G), the rest exactly.
  CHECK(d->spr_verdict.min_weighted_eig == Approx(1.0 / (wn * wn * wn)).epsilon(1e-7));
  CHECK(d->spr_verdict.max_weighted_eig == Approx(1.0 / (wn * wn * wn)).epsilon(1e-12));
  const std::string cmd = "ermcsi-design synthesize --report x/design.md";
  const auto files = design_report_files(*d, "x/design.md", cmd);
  const ReportFile* md = find_file(files, "design.md");
  const ReportFile* svg = find_file(files, "design-spr.svg");
  REQUIRE(md);
  REQUIRE(svg);
  CHECK(md->content.find("constant: 0.000421875 at every grid point") != std::string::npos);
  CHECK(md->content.find("1/ω_n³") != std::string::npos);
  CHECK(svg->content.find("(constant)") != std::string::npos);
  // The footer is the last thing in the report.
  const std::string footer = provenance_footer(cmd);
  CHECK(md->content.size() >= footer.size());
  CHECK(md->content.compare(md->content.size() - footer.size(), footer.size(), footer) == 0);

  // d = 2: (2d − 1)/ω_n ≠ 1/ω_n, the weighted measure varies and its minimiser is reported.
  auto d2 = synthesize(DesignOptions::paper(2, 0.3, 1.0, 2.0));
  REQUIRE(d2.ok());
  CHECK_FALSE(d2->spr_verdict.weighted_constant());
  const auto md2 = design_report_files(*d2, "x/design.md", cmd).back().content;
  CHECK(md2.find("constant:") == std::string::npos);
  CHECK(md2.find("min ") != std::string::npos);
}

TEST_CASE("filter report: Bode figure with the shaded failing band, band evidence, notation",
          "[report][filter]") {
  const auto files = render_filter_report(type2_run(0.01, {0.0, 50.0}), "r/filters-type2.md");
  const ReportFile* md = find_file(files, "filters-type2.md");
  const ReportFile* bode = find_file(files, "figures/filters-type2-bode.svg");
  REQUIRE(md);
  REQUIRE(bode);
  CHECK(md->content.find("](figures/filters-type2-bode.svg)") != std::string::npos);
  // Type 2's G_P has Re G_P(jω) < 0 exactly on (1/γ, ∞) = (100, ∞) rad/s: shaded and named.
  CHECK(bode->content.find("Re G_P &lt; 0 on (100, ∞) rad/s") != std::string::npos);
  CHECK(bode->content.find("fill-opacity=\"0.15\"") != std::string::npos);
  // The Nyquist plots carry decade frequency markers.
  const ReportFile* nyq = find_file(files, "filters-type2-G_P-nyquist.svg");
  REQUIRE(nyq);
  CHECK(nyq->content.find("fill=\"#333333\">100</text>") != std::string::npos);
  CHECK(nyq->content.find("Log-magnitude view") != std::string::npos);  // |G| spans > 2 decades
  // The 50 rad/s band covers the reference model (8.58 rad/s) but not the 10 ms-held noise.
  CHECK(md->content.find("8.581 rad/s") != std::string::npos);
  CHECK(md->content.find("**Qualified.**") != std::string::npos);
  // One notation: ε₀, no ASCII eps0 in the text (figure file names keep ASCII), no "-inf".
  std::string text = md->content;
  for (std::size_t p; (p = text.find("G_F-s-eps0")) != std::string::npos;) text.erase(p, 10);
  CHECK(text.find("eps0") == std::string::npos);
  CHECK(text.find("G_F/(s+ε₀)") != std::string::npos);
  CHECK(text.find("-inf") == std::string::npos);
  CHECK(text.find("none (−∞): not OSP") != std::string::npos);
  CHECK(md->content.find("**Provenance.**") != std::string::npos);

  // γ = 0.04 (Fig. 6(c)): Re G_P < 0 from 1/γ = 25 rad/s, inside the band, so the band verdict fails.
  const auto g4 = render_filter_report(type2_run(0.04, {0.0, 50.0}), "r/filters-type2-gamma0.04.md");
  const ReportFile* bode4 = find_file(g4, "filters-type2-gamma0.04-bode.svg");
  REQUIRE(bode4);
  CHECK(bode4->content.find("Re G_P &lt; 0 on (25, ∞) rad/s") != std::string::npos);
  CHECK(g4.back().content.find("| G_P | [0, 50] | no |") != std::string::npos);
}
