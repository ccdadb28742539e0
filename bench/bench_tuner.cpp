// Tuning throughput: candidate evaluations per second of the default `ermcsi-tune run` problem
// (full-length paper-normal nominal and 1.5 kg, paper-strict, paper-strict-slow) at 1 and 2
// threads. Two shapes:
//   - one candidate at a time (its tasks on the pool, longest first): the NLopt stages;
//   - two candidates at the same time from two callers sharing the pool: the default run, which
//     tunes the PID baseline beside the main controller. Both are type-1 candidates (the paper's
//     d and the tuned d = 1.25): the PID's start gains let the arm fall over on paper-strict, one
//     simulation far longer than the rest, which would measure that run rather than the pool.
// The whole default run (`ermcsi-tune run --threads 1|2`) is the figure the README quotes.
#include <benchmark/benchmark.h>

#include <thread>

#include "ermcsi/tune/tuning_problem.h"

namespace {

using namespace ermcsi;

const TuningObjective& objective(ControllerKind kind) {
  static const auto type1 = *TuningObjective::create(TuningProblem::paper_default(kind), 2);
  return *type1;
}

/// All tasks of the candidate at the start point (with d moved to `d` when > 0), as the
/// optimiser's evaluator runs them.
double evaluate(const TuningObjective& obj, ThreadPool& pool, double d = 0.0) {
  ControllerSpec spec = obj.spec_for(obj.space().start());
  if (d > 0) spec.d = d;
  double cost = 0;
  obj.evaluate_spec(spec, pool, &cost);
  return cost;
}

void BM_OneCandidate(benchmark::State& state) {
  const TuningObjective& obj = objective(ControllerKind::kType1);
  ThreadPool pool(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(evaluate(obj, pool));
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OneCandidate)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);

void BM_TwoCandidatesSharedPool(benchmark::State& state) {
  const TuningObjective& t1 = objective(ControllerKind::kType1);
  const int threads = static_cast<int>(state.range(0));
  ThreadPool pool(threads);
  for (auto _ : state) {
    if (threads > 1) {
      std::thread other([&] { benchmark::DoNotOptimize(evaluate(t1, pool, 1.25)); });
      benchmark::DoNotOptimize(evaluate(t1, pool));
      other.join();
    } else {
      benchmark::DoNotOptimize(evaluate(t1, pool));
      benchmark::DoNotOptimize(evaluate(t1, pool, 1.25));
    }
  }
  state.counters["evals_per_s"] = benchmark::Counter(2.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TwoCandidatesSharedPool)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5.0);

}  // namespace

BENCHMARK_MAIN();
