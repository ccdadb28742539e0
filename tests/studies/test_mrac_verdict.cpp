// The MRAC verdict of studies/mrac_verdict.h on hand-made SimulationResults: each verdict from
// both sides of its test, a failed run, and the knowledge lists the report states.
#include <catch2/catch.hpp>

#include <cmath>

#include "ermcsi/studies/mrac_verdict.h"
#include "ermcsi/studies/paper_reproduction.h"

using namespace ermcsi;

namespace {

SimulationResult run(double iae1, double iae2, double sink = 0.0) {
  SimulationResult r;
  r.metrics.iae = {iae1, iae2};
  r.metrics.max_abs_error = {0.3, 0.005};
  r.metrics.max_sink_theta1 = sink;
  return r;
}

}  // namespace

TEST_CASE("judge_mrac_knowledge: type 1 against MRAC on each joint decides", "[studies][mrac]") {
  const SimulationResult mrac = run(2.0, 0.5, 0.3), half = run(3.0, 0.4), type1 = run(0.2, 0.01);
  ClaimVerdict v = judge_mrac_knowledge(&mrac, &half, &type1);
  CHECK(v.verdict == Verdict::kReproduced);
  CHECK(v.number("ratio_wrong_model") == Approx(1.5));
  CHECK(v.number("sink_theta1_mrac") == 0.3);
  CHECK(v.measured.find("no bias term") != std::string::npos);
  // Equal IAE still counts for type 1 (it does without the knowledge and is not worse).
  const SimulationResult tie = run(2.0, 0.6);
  CHECK(judge_mrac_knowledge(&mrac, &half, &tie).verdict == Verdict::kPartly);
  const SimulationResult worse = run(std::nextafter(2.0, 3.0), 0.6);
  CHECK(judge_mrac_knowledge(&mrac, &half, &worse).verdict == Verdict::kNotReproduced);
}

TEST_CASE("judge_mrac_knowledge: a missing or failed run is not judged, naming it",
          "[studies][mrac]") {
  const SimulationResult ok = run(1.0, 1.0);
  SimulationResult failed = run(1.0, 1.0);
  failed.termination = Termination::kDiverged;
  failed.termination_detail = "at t = 0.4 s";
  const ClaimVerdict v = judge_mrac_knowledge(&ok, &failed, nullptr);
  CHECK(v.verdict == Verdict::kNotJudged);
  CHECK(v.measured.find("the MRAC with the half model run did not complete") != std::string::npos);
  CHECK(v.measured.find("the type 1 (Fig. 5(b)) run has no result") != std::string::npos);
  CHECK(v.numbers.empty());
}

TEST_CASE("controller_knowledge lists the plant knowledge MRAC takes and Er-MCSI does not",
          "[studies][mrac]") {
  const std::vector<ControllerKnowledge> k = controller_knowledge();
  REQUIRE(k.size() == 2);
  CHECK(k[0].controller == "MRAC");
  const auto mentions = [](const ControllerKnowledge& c, const std::string& what) {
    for (const std::string& n : c.needs)
      if (n.find(what) != std::string::npos) return true;
    return false;
  };
  CHECK(mentions(k[0], "inertia"));
  CHECK(mentions(k[0], "matching condition"));
  CHECK_FALSE(mentions(k[1], "inertia"));
  CHECK(mentions(k[1], "no plant parameter"));
}

TEST_CASE("paper_runs: the MRAC runs are extras on Fig. 5's scenario", "[studies][mrac]") {
  const std::vector<PaperRun> runs = paper_runs(1);
  int found = 0;
  for (const PaperRun& r : runs)
    if (r.id.rfind("fig5-mrac", 0) == 0) {
      ++found;
      CHECK(r.figure == "(extra)");
      CHECK(r.scenario.name == "paper-normal");
      CHECK(r.controller.kind == ControllerKind::kMrac);
      CHECK(r.controller.mrac.model_scale == (r.id == "fig5-mrac" ? 1.0 : 0.5));
    }
  CHECK(found == 2);
}
