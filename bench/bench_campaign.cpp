// Costs behind the campaign scaling table (README): one campaign task (a perturbed paper-noise
// sample, type 1 and PID, 20 s) and rank 0's own work per task of an MPI campaign apart from the
// message itself (render the record line as a worker does, parse it, append it to the results
// file). bench/campaign_scaling.sh measures samples per second end to end.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <unistd.h>

#include "ermcsi/campaign/campaign.h"
#include "ermcsi/campaign/results_file.h"

namespace {

using namespace ermcsi;

void task(benchmark::State& state, ControllerKind kind) {
  auto loop = paper_closed_loop(*builtin_scenario("paper-noise"), ControllerSpec::paper(kind));
  SampleValues v;
  v.payload = 1.3;
  v.mass_scale = 1.05;
  v.torque_limit_scale = 0.9;
  v.noise_seed = 7;
  SimulatorOptions o;
  o.record_trajectory = false;
  for (auto _ : state) {
    auto r = simulate(*perturbed_loop(*loop, true, v), o);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK_CAPTURE(task, type1_paper_noise_20s, ControllerKind::kType1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(task, pid_paper_noise_20s, ControllerKind::kPid)->Unit(benchmark::kMillisecond);

void master_record(benchmark::State& state) {
  SampleRecord r;
  r.sample = 1234;
  r.values.payload = 1.2345678901234;
  r.values.mass_scale = 0.98765432101;
  r.values.torque_limit_scale = 0.876543210987;
  r.values.noise_seed = 1235;
  r.detail = "";
  r.final_time = 20;
  for (size_t i = 0; i < sample_metric_names().size(); ++i) r.metrics.push_back(0.123456789 * (i + 1));
  const std::vector<std::string> names = {"type1", "pid"};
  const int fd = ::open("/dev/null", O_WRONLY);
  for (auto _ : state) {
    const std::string line = results_record_line(r, "type1");
    auto back = parse_results_record(line, names);
    const std::string again = results_record_line(*back, "type1") + "\n";
    benchmark::DoNotOptimize(::write(fd, again.data(), again.size()));
  }
  ::close(fd);
}
BENCHMARK(master_record)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
