// Speed of the closed-loop simulator: the 20 s paper-normal type-2 run at the default tolerances
// with each linear solver, and its θ error against a converged run (rtol and every atol 100x
// tighter). Reported as counters: best_s (the solve), steps, RHS evaluations, error_rad, µs per
// step, and on the paper-normal type-2 rows x_lsoda = lsoda_s / best_s, the speed-up over SciPy's
// LSODA (rtol 1e-10) solving the same run: lsoda_s is $ERMCSI_LSODA_SECONDS, which
// `/usr/bin/python3 bench/scipy_reference.py` measures in the same window and prints with this
// command, or else the 6.1 s of an earlier one-off measurement. csv_output: that run's 1 ms CSV
// as `simulate --csv` writes it (write_simulation_csv: format, write, fsync, rename), best of the
// iterations: best_s wall, cpu_s process CPU (user + system: page faults count), csv_fraction =
// best_s / the type-2 Schur solve's best_s in the same process (the target is <= 0.10; run with
// type2_normal_schur in the filter), and format_s / format_cpu_s for simulation_csv alone (the
// text in memory). csv_output_fmt: every value through fmt's compiled "{}" into one string, then
// write_file_atomic (the straightforward path the CSV equals byte for byte; identical = 1 says it
// does), for a before/after at the same load. mat_output: the same run as `simulate --mat` writes
// it (simulation_mat_variables, then write_mat_file: MAT v5, uncompressed), best_s, cpu_s and
// mat_fraction likewise.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iterator>
#include <optional>
#include <string>
#include <utility>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "ermcsi/core/file_io.h"
#include "ermcsi/core/mat_file.h"
#include "ermcsi/report/mat_export.h"
#include "ermcsi/report/simulation_report.h"
#include "ermcsi/sim/simulator.h"

namespace {

using namespace ermcsi;

const SimulationResult& converged() {
  static const SimulationResult r = [] {
    SimulatorOptions o;
    const double f = 100.0;
    o.rtol /= f;
    o.atol_angle /= f;
    o.atol_velocity /= f;
    o.atol_error_state /= f;
    o.atol_gain /= f;
    return *simulate_paper(*builtin_scenario("paper-normal"),
                     ControllerSpec::paper(ControllerKind::kType2), o);
  }();
  return r;
}

// SciPy LSODA's solve time for the 20 s paper-normal type-2 run, s. The default is the lower end
// of 6.1–9.2 s measured once by a script that no longer exists; the VM's vCPU speed swings up to
// 1.7x between hours, so a ratio is honest only with ERMCSI_LSODA_SECONDS measured beside this
// run by bench/scipy_reference.py.
constexpr double kDefaultLsodaSeconds = 6.1;
double g_lsoda_seconds = kDefaultLsodaSeconds;

// ERMCSI_LSODA_SECONDS: unset = the default; a number in (0, 1e6] s; anything else = nullopt.
std::optional<double> lsoda_seconds_from_environment() {
  const char* text = std::getenv("ERMCSI_LSODA_SECONDS");
  if (!text) return kDefaultLsodaSeconds;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || !(v > 0.0) || v > 1e6)
    return std::nullopt;
  return v;
}
double g_type2_best = 0.0;  // the type-2 Schur solve's best time, for csv_fraction

void run(benchmark::State& state, LinearSolverKind ls, ControllerKind kind, const char* scenario) {
  SimulatorOptions o;
  o.linear_solver = ls;
  const Scenario sc = *builtin_scenario(scenario);
  SimulationResult last;
  double best = 1e300;
  for (auto _ : state) {
    auto r = simulate_paper(sc, ControllerSpec::paper(kind), o);
    if (!r.ok()) {
      state.SkipWithError(r.message().c_str());
      return;
    }
    last = *r;
    best = std::min(best, r->solver.wall_seconds);
  }
  state.counters["best_s"] = best;
  state.counters["us_per_step"] = 1e6 * best / static_cast<double>(last.solver.steps);
  const bool lsoda_run = kind == ControllerKind::kType2 && std::string(scenario) == "paper-normal";
  if (lsoda_run) {  // the LSODA time is for this run only
    state.counters["lsoda_s"] = g_lsoda_seconds;
    state.counters["x_lsoda"] = g_lsoda_seconds / best;
  }
  if (lsoda_run && ls == LinearSolverKind::kSchur) g_type2_best = best;
  state.counters["steps"] = static_cast<double>(last.solver.steps);
  state.counters["rhs_evals"] = static_cast<double>(last.solver.rhs_evaluations);
  state.counters["jac_evals"] = static_cast<double>(last.solver.jacobian_evaluations);
  if (kind == ControllerKind::kType2 && std::string(scenario) == "paper-normal") {
    const SimulationResult& c = converged();
    double e = 0.0;
    for (size_t k = 0; k < std::min(c.trajectory.t.size(), last.trajectory.t.size()); ++k)
      e = std::max(e, (c.trajectory.theta[k] - last.trajectory.theta[k]).cwiseAbs().maxCoeff());
    state.counters["error_rad"] = e;
  }
}

// paper-normal type 2 at the default tolerances with and without saturation events
// (SimulatorOptions::saturation_events): steps, events, the θ error against converged() and the
// time, so that the two are compared on the same machine at the same load.
void run_events(benchmark::State& state, bool events) {
  SimulatorOptions o;
  o.saturation_events = events;
  const Scenario sc = *builtin_scenario("paper-normal");
  SimulationResult last;
  double best = 1e300;
  for (auto _ : state) {
    auto r = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType2), o);
    if (!r.ok()) {
      state.SkipWithError(r.message().c_str());
      return;
    }
    last = *r;
    best = std::min(best, r->solver.wall_seconds);
  }
  const SimulationResult& c = converged();
  double e = 0.0;
  for (size_t k = 0; k < std::min(c.trajectory.t.size(), last.trajectory.t.size()); ++k)
    e = std::max(e, (c.trajectory.theta[k] - last.trajectory.theta[k]).cwiseAbs().maxCoeff());
  state.counters["best_s"] = best;
  state.counters["steps"] = static_cast<double>(last.solver.steps);
  state.counters["events"] = static_cast<double>(last.solver.saturation_events);
  state.counters["error_rad"] = e;
}

// The CSV with every value through fmt's compiled "{}": what simulation_csv must equal.
std::string fmt_csv(const SimulationResult& r) {
  const Trajectory& tr = r.trajectory;
  std::string s;
  for (const TrajectoryColumn& c : simulation_columns(r))
    fmt::format_to(std::back_inserter(s), "{}{} [{}]", s.empty() ? "" : ",", c.name, c.unit);
  s += '\n';
  auto out = std::back_inserter(s);
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    fmt::format_to(out, FMT_COMPILE("{}"), tr.t[k]);
    for (const auto* v : {&tr.r, &tr.theta_bar, &tr.theta, &tr.dtheta, &tr.u_cmd, &tr.u, &tr.kf})
      for (const double x : (*v)[k]) fmt::format_to(out, FMT_COMPILE(",{}"), x);
    s += '\n';
  }
  return s;
}

double cpu_seconds() {  // of the whole process (every thread)
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The 20 s paper-normal type-2 run whose output the writers below time; nullopt once the
// benchmark is marked skipped.
std::optional<SimulationResult> output_run(benchmark::State& state) {
  auto r = simulate_paper(*builtin_scenario("paper-normal"),
                          ControllerSpec::paper(ControllerKind::kType2), SimulatorOptions{});
  if (!r.ok()) {
    state.SkipWithError(r.message().c_str());
    return std::nullopt;
  }
  return std::move(r).value();
}

std::string output_path(const char* extension) {
  return (std::filesystem::temp_directory_path() /
          (std::string("ermcsi-bench-simulator.") + extension))
      .string();
}

// Formatting and writing the CSV of the same run (20,001 rows x 21 columns).
void csv_output(benchmark::State& state, bool with_fmt) {
  const std::optional<SimulationResult> r = output_run(state);
  if (!r) return;
  const std::string path = output_path("csv");
  using clock = std::chrono::steady_clock;
  const auto since = [](clock::time_point t0) {
    return std::chrono::duration<double>(clock::now() - t0).count();
  };
  double best = 1e300, best_cpu = 1e300, best_format = 1e300, best_format_cpu = 1e300;
  for (auto _ : state) {
    auto t0 = clock::now();
    double c0 = cpu_seconds();
    const Status s = with_fmt ? write_file_atomic(path, fmt_csv(*r)) : write_simulation_csv(path, *r);
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    best = std::min(best, since(t0));
    best_cpu = std::min(best_cpu, cpu_seconds() - c0);
    t0 = clock::now();
    c0 = cpu_seconds();
    const std::size_t bytes = (with_fmt ? fmt_csv(*r) : simulation_csv(*r)).size();
    best_format = std::min(best_format, since(t0));
    best_format_cpu = std::min(best_format_cpu, cpu_seconds() - c0);
    state.counters["bytes"] = static_cast<double>(bytes);
  }
  const std::string written = *read_text_file(path);
  std::remove(path.c_str());
  state.counters["best_s"] = best;
  state.counters["cpu_s"] = best_cpu;
  state.counters["format_s"] = best_format;
  state.counters["format_cpu_s"] = best_format_cpu;
  state.counters["rows"] = static_cast<double>(r->trajectory.t.size());
  state.counters["identical"] = written == fmt_csv(*r) && simulation_csv(*r) == written ? 1.0 : 0.0;
  if (g_type2_best > 0.0) state.counters["csv_fraction"] = best / g_type2_best;
}

// The MAT-file of the same run, as `simulate --mat` writes it.
void mat_output(benchmark::State& state) {
  const std::optional<SimulationResult> r = output_run(state);
  if (!r) return;
  const std::string path = output_path("mat");
  double best = 1e300, best_cpu = 1e300;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    auto vars = simulation_mat_variables(*r);
    const Status s = vars ? write_mat_file(path, *vars) : vars.status();
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    best_cpu = std::min(best_cpu, cpu_seconds() - c0);
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::remove(path.c_str());
  state.counters["best_s"] = best;
  state.counters["cpu_s"] = best_cpu;
  if (g_type2_best > 0.0) state.counters["mat_fraction"] = best / g_type2_best;
}

}  // namespace

BENCHMARK_CAPTURE(run_events, type2_normal_events_off, false)
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(run_events, type2_normal_events_on, true)
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(run, type2_normal_schur, LinearSolverKind::kSchur, ControllerKind::kType2,
                  "paper-normal")
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(run, type2_normal_eigen_dense, LinearSolverKind::kEigenDense,
                  ControllerKind::kType2, "paper-normal")
    ->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(run, type2_normal_sundials_dense, LinearSolverKind::kSundialsDense,
                  ControllerKind::kType2, "paper-normal")
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(run, type1_normal_schur, LinearSolverKind::kSchur, ControllerKind::kType1,
                  "paper-normal")
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(run, type2_noise_schur, LinearSolverKind::kSchur, ControllerKind::kType2,
                  "paper-noise")
    ->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_CAPTURE(csv_output, , false)->Name("csv_output")->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(csv_output, fmt, true)->Name("csv_output_fmt")->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(mat_output)->Unit(benchmark::kMillisecond)->Iterations(3);

int main(int argc, char** argv) {
  const std::optional<double> lsoda = lsoda_seconds_from_environment();
  if (!lsoda) {
    std::fprintf(stderr,
                 "bench_simulator: ERMCSI_LSODA_SECONDS: '%s' is not a number of seconds in "
                 "the allowed range (0, 1e6]\n",
                 std::getenv("ERMCSI_LSODA_SECONDS"));
    return 2;
  }
  g_lsoda_seconds = *lsoda;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
