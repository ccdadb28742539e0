// CVODE's Newton safety factor (SimulatorOptions::newton_convergence_coefficient): CVODE's own
// 0.1 against our 0.01, for every noise-free paper scenario and controller, judged over a
// neighbourhood of the default rtol rather than at one value, because some runs' errors move
// erratically with the tolerance (paper-normal type 2 γ 0.04: 1e-7 at rtol 1e-12, 8e-6 at
// 8e-13). For each rtol f·1e-12, f ∈ {0.8, 0.9, 1, 1.1, 1.25}, the error is the largest
// |θ − θ_ref| on the 1 ms grid, θ_ref the run with the same coefficient at rtol and every atol
// / 100. Prints the Markdown table of the README's simulator section (mean steps, median and
// largest error over the five). A plain program, not a Google Benchmark case: each row is 20
// whole 20 s runs.
//
//   bench_newton_coefficient [--noise] [--only SCENARIO]
#include <fmt/format.h>

#include <algorithm>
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

std::vector<Case> controllers() {
  std::vector<Case> c;
  c.push_back({"type1", ControllerSpec::paper(ControllerKind::kType1)});
  c.push_back({"type2 γ 0.01", ControllerSpec::paper(ControllerKind::kType2)});
  c.push_back({"type2 γ 0.04", ControllerSpec::paper(ControllerKind::kType2)});
  c.back().spec.filters.gamma = 0.04;
  c.push_back({"pid", ControllerSpec::paper(ControllerKind::kPid)});
  return c;
}

SimulatorOptions with(double coefficient, double rtol, double atol_scale) {
  SimulatorOptions o;
  o.newton_convergence_coefficient = coefficient;
  return bench::with_tolerances(o, rtol, atol_scale);
}

struct Summary {
  double mean_steps = 0.0, median_error = 0.0, max_error = 0.0;
  bool failed = false;
};

// The five rtol values around the default, each against its own 100x tighter run.
Summary neighbourhood(const Scenario& sc, const ControllerSpec& spec, double coefficient) {
  const double rtol0 = SimulatorOptions{}.rtol;
  Summary s;
  std::vector<double> errors;
  for (double f : {0.8, 0.9, 1.0, 1.1, 1.25}) {
    auto a = simulate_paper(sc, spec, with(coefficient, f * rtol0, 1.0));
    auto ref = simulate_paper(sc, spec, with(coefficient, f * rtol0 / 100.0, 0.01));
    if (!a.ok() || !ref.ok() || !a->completed() || !ref->completed()) {
      s.failed = true;
      return s;
    }
    s.mean_steps += static_cast<double>(a->solver.steps) / 5.0;
    errors.push_back(max_theta_difference(a->trajectory, ref->trajectory));
  }
  std::sort(errors.begin(), errors.end());
  s.median_error = errors[2];
  s.max_error = errors.back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  bool noise = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--noise")) {
      noise = true;
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else {
      fmt::print(stderr, "{}: unknown flag (allowed: --noise, --only SCENARIO)\n", argv[i]);
      return 2;
    }
  }
  std::vector<std::string> scenarios = {"paper-normal", "paper-strict", "paper-strict-slow"};
  if (noise) scenarios.push_back("paper-noise");
  fmt::print("| scenario | controller | steps, 0.1 | steps, 0.01 | error 0.1: median / max, rad | "
             "error 0.01: median / max, rad |\n|---|---|---:|---:|---:|---:|\n");
  for (const std::string& name : scenarios) {
    if (!only.empty() && name != only) continue;
    const Scenario sc = *builtin_scenario(name);
    for (const Case& c : controllers()) {
      const Summary a = neighbourhood(sc, c.spec, 0.1);
      const Summary b = neighbourhood(sc, c.spec, 0.01);
      if (a.failed || b.failed) {
        fmt::print("| {} | {} | failed | | | |\n", name, c.name);
        continue;
      }
      fmt::print("| {} | {} | {:.0f} | {:.0f} ({:+.0f} %) | {:.1e} / {:.1e} | {:.1e} / {:.1e} |\n",
                 name, c.name, a.mean_steps, b.mean_steps,
                 100.0 * (b.mean_steps / a.mean_steps - 1.0), a.median_error, a.max_error,
                 b.median_error, b.max_error);
      std::fflush(stdout);
    }
  }
  return 0;
}
