// run_campaign(): the samples, their simulations on threads (or MPI ranks), the results file and
// the statistics.
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <optional>

#include "ermcsi/campaign/campaign.h"
#include "ermcsi/campaign/results_file.h"
#include "ermcsi/core/interrupt.h"
#include "ermcsi/sim/step_info.h"
#include "task_runner.h"

namespace ermcsi {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the calling thread, s: with wall time, it separates a slow task (CPU) from a
// thread that waited (load, contention).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::vector<std::string> controller_names(const CampaignSpec& spec) {
  std::vector<std::string> n;
  for (const auto& c : spec.controllers) n.push_back(c.name);
  return n;
}

// Reads the finished tasks of an interrupted run into `done`.
Expected<long> read_resumed(const CampaignSpec& spec, const CampaignOptions& o,
                            std::vector<std::optional<SampleRecord>>* done) {
  std::vector<std::string> warnings;
  auto recs = read_results_file(o.results_path, campaign_fingerprint(spec), controller_names(spec),
                                &warnings);
  if (!recs) return recs.error();
  for (const auto& w : warnings) std::fprintf(stderr, "ermcsi: warning: %s\n", w.c_str());
  long n = 0;
  const long k = static_cast<long>(spec.controllers.size());
  for (SampleRecord& r : *recs) {
    if (r.sample < 0 || r.sample >= spec.samples)
      return invalid_input(fmt::format("--resume: '{}' has sample {} outside 0..{}",
                                       o.results_path, r.sample, spec.samples - 1));
    auto& slot = (*done)[r.sample * k + r.controller];
    if (!slot) ++n;
    slot = std::move(r);
  }
  return n;
}

}  // namespace

namespace detail {

SampleRecord evaluate_task(const CampaignSpec& spec, const std::vector<SampleValues>& values,
                           long task) {
  const long k = static_cast<long>(spec.controllers.size());
  SampleRecord r;
  r.sample = task / k;
  r.controller = static_cast<int>(task % k);
  r.values = values[r.sample];
  const auto t0 = Clock::now();
  const double cpu0 = thread_cpu_seconds();
  auto loop = perturbed_loop(spec.controllers[r.controller].nominal, spec.paper_arm, r.values);
  SimulatorOptions o = sample_simulator_options(spec.simulator, r.values);
  // The trajectory only for the stepinfo metrics, on the simulator's output grid.
  o.record_trajectory = loop && step_metrics_apply(*loop);
  auto sim = loop ? simulate(*loop, o) : Expected<SimulationResult>(loop.error());
  if (sim) {
    r.termination = sim->termination;
    r.detail = sim->termination_detail;
    r.final_time = sim->final_time;
    std::optional<std::vector<JointStepResponse>> steps;
    if (o.record_trajectory && !sim->trajectory.t.empty())
      if (auto s = trajectory_step_response(sim->trajectory, loop->scenario.reference); s)
        steps = std::move(*s);
    r.metrics = sample_metrics(sim->metrics, steps ? &*steps : nullptr);
  } else {  // validated up front, so only a failed convergence or sensitivity rerun lands here
    r.termination = Termination::kDiverged;
    r.detail = sim.message();
    r.metrics.assign(sample_metric_names().size(), 0.0);
  }
  r.wall_seconds = seconds_since(t0);
  r.cpu_seconds = thread_cpu_seconds() - cpu0;
  return r;
}

}  // namespace detail

Expected<CampaignResult> run_campaign(const CampaignSpec& spec, const CampaignOptions& options) {
  ERMCSI_RETURN_IF_ERROR(spec.Validate());
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  const auto t0 = Clock::now();
  auto values = campaign_samples(spec);
  if (!values) return values.error();
  const long k = static_cast<long>(spec.controllers.size()), total = spec.samples * k;
  std::vector<std::optional<SampleRecord>> done(total);
  CampaignResult result;
  result.samples = spec.samples;
  ResultsWriter writer;
  const Status ready = [&]() -> Status {
    if (options.resume) {
      auto n = read_resumed(spec, options, &done);
      if (!n) return n.error();
      result.resumed = *n;
    }
    if (options.results_path.empty()) return Status::Ok();
    return writer.open(options.results_path, campaign_fingerprint(spec), options.resume);
  }();
  if (!ready.ok()) {  // the other ranks wait for tasks: tell them to stop
    if (options.distributed) detail::run_tasks_distributed({}, 0, {}, {});
    return ready.error();
  }
  std::vector<long> pending;
  for (long t = 0; t < total; ++t)
    if (!done[t]) pending.push_back(t);
  long finished = total - static_cast<long>(pending.size());
  Status io = Status::Ok();  // written under the runner's lock; `failed` mirrors it for stop()
  std::atomic<bool> failed{false}, timed_out{false};
  detail::TaskHooks hooks;
  hooks.evaluate = [&](long task) { return detail::evaluate_task(spec, *values, task); };
  hooks.finished = [&](SampleRecord&& r) {
    if (io.ok()) io = writer.append(results_record_line(r, spec.controllers[r.controller].name));
    if (!io.ok()) failed = true;
    const long idx = r.sample * k + r.controller;
    done[idx] = std::move(r);
    ++finished;
    if (options.progress) options.progress(finished, total);
  };
  hooks.stop = [&]() {
    if (options.max_time > 0 && seconds_since(t0) > options.max_time) timed_out = true;
    return failed || timed_out || interrupt_requested();
  };
  if (options.distributed)
    detail::run_tasks_distributed(pending, options.threads, hooks, controller_names(spec));
  else
    detail::run_tasks_on_threads(pending, static_cast<int>(k), options.threads, hooks);
  if (!io.ok()) return io.error();
  for (long s = 0; s < spec.samples; ++s) {
    bool all = true;
    for (long c = 0; c < k; ++c) all = all && done[s * k + c].has_value();
    if (!all) continue;
    ++result.finished;
    for (long c = 0; c < k; ++c) result.records.push_back(*done[s * k + c]);
  }
  result.partial = result.finished < spec.samples;
  if (result.partial) result.stop_reason = timed_out ? "time limit" : "interrupted";
  BootstrapOptions b = options.bootstrap;
  b.seed = spec.seed;
  compute_statistics(spec, b, &result);
  result.wall_seconds = seconds_since(t0);
  return result;
}

}  // namespace ermcsi
