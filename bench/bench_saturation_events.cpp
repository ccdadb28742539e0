// Saturation events on and off (SimulatorOptions::saturation_events): for every paper scenario
// and controller, the steps, saturation events, wall time and the largest |θ − θ_ref| over the
// 1 ms grid, where θ_ref is one run without events at rtol and every atol 100x tighter than the
// defaults. Prints the Markdown table of the README's simulator section. Not a Google Benchmark
// case (each row is a handful of whole 20 s or 60 s runs): a plain program.
//
//   bench_saturation_events [--rtol-off R] [--rtol-on R] [--atol-scale-on S] [--windup]
//                           [--only SCENARIO]
// --rtol-off / --rtol-on: rtol of the run without / with events (defaults: SimulatorOptions'
// rtol for both); --atol-scale-on: multiplies every atol of the run with events; --windup adds
// paper-windup (60 s).
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "ermcsi/sim/simulator.h"
#include "paper_run_compare.h"

namespace {

using namespace ermcsi;
using bench::max_theta_difference;

struct Case {
  std::string name;
  ControllerSpec spec;
};

std::vector<Case> controllers(const std::string& scenario) {
  std::vector<Case> c;
  c.push_back({"type1", ControllerSpec::paper(ControllerKind::kType1)});
  c.push_back({"type2 γ 0.01", ControllerSpec::paper(ControllerKind::kType2)});
  c.push_back({"type2 γ 0.04", ControllerSpec::paper(ControllerKind::kType2)});
  c.back().spec.filters.gamma = 0.04;
  c.push_back({"pid", ControllerSpec::paper(ControllerKind::kPid)});
  if (scenario == "paper-strict") {  // Fig. 6(a) runs the PID with anti-windup
    c.push_back({"pid anti-windup", ControllerSpec::paper(ControllerKind::kPid)});
    c.back().spec.anti_windup = true;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const SimulatorOptions defaults;
  double rtol_off = defaults.rtol, rtol_on = defaults.rtol, atol_scale_on = 1.0;
  bool windup = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const auto value = [&](const char* flag) {
      if (i + 1 >= argc) {
        fmt::print(stderr, "{}: needs a value\n", flag);
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    if (!std::strcmp(argv[i], "--rtol-off")) rtol_off = std::atof(value("--rtol-off").c_str());
    else if (!std::strcmp(argv[i], "--rtol-on")) rtol_on = std::atof(value("--rtol-on").c_str());
    else if (!std::strcmp(argv[i], "--atol-scale-on"))
      atol_scale_on = std::atof(value("--atol-scale-on").c_str());
    else if (!std::strcmp(argv[i], "--windup")) windup = true;
    else if (!std::strcmp(argv[i], "--only")) only = value("--only");
    else {
      fmt::print(stderr, "{}: unknown flag\n", argv[i]);
      return 2;
    }
  }
  SimulatorOptions off = bench::with_tolerances(defaults, rtol_off, 1.0);
  SimulatorOptions on = bench::with_tolerances(defaults, rtol_on, atol_scale_on);
  off.saturation_events = false;
  on.saturation_events = true;
  SimulatorOptions ref = bench::with_tolerances(defaults, defaults.rtol / 100.0, 0.01);
  ref.saturation_events = false;
  fmt::print("events off: rtol {:g}; events on: rtol {:g}, atols x{:g}; reference: no events, "
             "rtol {:g}, atols x0.01\n\n",
             rtol_off, rtol_on, atol_scale_on, ref.rtol);
  fmt::print("| scenario | controller | steps off | error off, rad | wall off, s | steps on | "
             "events | error on, rad | wall on, s |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<std::string> scenarios = {"paper-normal", "paper-strict", "paper-strict-slow",
                                        "paper-noise"};
  if (windup) scenarios.push_back("paper-windup");
  for (const std::string& name : scenarios) {
    if (!only.empty() && name != only) continue;
    const Scenario sc = *builtin_scenario(name);
    for (const Case& c : controllers(name)) {
      auto r0 = simulate_paper(sc, c.spec, ref);
      auto a = simulate_paper(sc, c.spec, off);
      auto b = simulate_paper(sc, c.spec, on);
      if (!r0.ok() || !a.ok() || !b.ok() || !r0->completed() || !a->completed() ||
          !b->completed()) {
        fmt::print("| {} | {} | failed | | | | | | |\n", name, c.name);
        continue;
      }
      fmt::print("| {} | {} | {} | {:.2g} | {:.2f} | {} | {} | {:.2g} | {:.2f} |\n", name, c.name,
                 a->solver.steps, max_theta_difference(a->trajectory, r0->trajectory),
                 a->solver.wall_seconds, b->solver.steps, b->solver.saturation_events,
                 max_theta_difference(b->trajectory, r0->trajectory), b->solver.wall_seconds);
      std::fflush(stdout);
    }
  }
  return 0;
}
