// `ermcsi-tune campaign`: a robustness campaign (campaign/campaign.h) over the built-in or a
// --config scenario, for one or more controllers on the same samples; the summary as text or
// JSON, the per-sample JSON-lines results file (the checkpoint of --resume), the worst sample per
// metric as a replayable simulate config, and a Markdown report.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli_common.h"
#include "ermcsi/campaign/mpi.h"
#include "ermcsi/config/campaign_config.h"
#include "ermcsi/core/checks.h"
#include "ermcsi/core/file_io.h"
#include "ermcsi/core/interrupt.h"
#include "ermcsi/core/progress.h"
#include "ermcsi/report/campaign_report.h"
#include "tune_commands.h"

namespace {

using namespace ermcsi;
constexpr const char* kTool = "ermcsi-tune";

struct CampaignFlags {
  std::string config, scenario, robot, base, tip, design, sampling, results, worst_dir, report,
      pid_normal, pid_strict;
  std::vector<std::string> controllers, require;
  long long samples = 0;
  unsigned long long seed = 1;
  double duration = 0, max_time = 0;
  int threads = 1;
  bool json = false, resume = false;
};

Expected<CampaignInputs> inputs_from_flags(const CampaignFlags& f, const CLI::App& sub) {
  CampaignInputs in;
  in.config_path = f.config;
  const auto opt = [&](const char* flag, const std::string& v, std::optional<std::string>* out) {
    if (sub.count(flag)) *out = v;
  };
  opt("--scenario", f.scenario, &in.scenario);
  opt("--robot", f.robot, &in.robot);
  opt("--base", f.base, &in.base);
  opt("--tip", f.tip, &in.tip);
  opt("--design", f.design, &in.design);
  opt("--sampling", f.sampling, &in.sampling);
  opt("--pid-normal", f.pid_normal, &in.pid_normal);
  opt("--pid-strict", f.pid_strict, &in.pid_strict);
  if (sub.count("--duration")) in.duration = f.duration;
  if (sub.count("--samples")) in.samples = f.samples;
  if (sub.count("--seed")) in.seed = f.seed;
  in.controllers = f.controllers;
  for (const std::string& r : f.require) {
    const auto eq = r.find('=');
    if (eq == std::string::npos || eq == 0)
      return invalid_input(fmt::format("--require: '{}' must be METRIC=THRESHOLD (e.g. iae=0.05)", r));
    double v = 0;
    try {
      size_t used = 0;
      v = std::stod(r.substr(eq + 1), &used);
      if (used != r.size() - eq - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      return invalid_input(fmt::format("--require: '{}': the threshold is not a number", r));
    }
    ERMCSI_RETURN_IF_ERROR(require_finite("--require " + r.substr(0, eq), v));
    in.requirements.emplace_back(r.substr(0, eq), v);
  }
  return in;
}

Status check_outputs(const CampaignFlags& f) {
  if (!f.results.empty() && !f.resume) ERMCSI_RETURN_IF_ERROR(check_writable(f.results));
  if (f.resume && f.results.empty())
    return invalid_input("--resume: needs --results FILE (the results file of the interrupted run)");
  if (f.resume && !std::filesystem::exists(f.results))
    return invalid_input("--resume: results file '" + f.results + "' does not exist");
  if (!f.worst_dir.empty()) ERMCSI_RETURN_IF_ERROR(check_writable(f.worst_dir + "/probe.toml"));
  if (!f.report.empty()) ERMCSI_RETURN_IF_ERROR(check_writable(f.report));
  return Status::Ok();
}

// The worst sample of each metric and controller as a simulate config.
Status write_worst(const CampaignConfig& cfg, const CampaignResult& r, const std::string& dir) {
  for (size_t k = 0; k < r.controllers.size(); ++k)
    for (const MetricResult& m : r.controllers[k].metrics) {
      if (m.worst_sample < 0) continue;
      const SampleRecord* rec = nullptr;
      for (const SampleRecord& s : r.records)
        if (s.sample == m.worst_sample && s.controller == static_cast<int>(k)) rec = &s;
      auto text = replay_toml(cfg, static_cast<int>(k), rec->values,
                              fmt::format("worst {} of controller '{}': sample {}, {} = {}\n"
                                          "replay: ermcsi-tune simulate --config THIS_FILE --json",
                                          m.metric, r.controllers[k].name, m.worst_sample,
                                          m.metric, format_number(m.worst_value)));
      if (!text) return text.error();
      ERMCSI_RETURN_IF_ERROR(write_file_atomic(
          fmt::format("{}/{}-{}.toml", dir, r.controllers[k].name, m.metric), *text));
    }
  return Status::Ok();
}

// Rank 0 (or the only process): the campaign, its outputs and the summary.
int run_main_rank(const CampaignFlags& f, const CampaignConfig& cfg, CampaignOptions o,
                  const std::string& command) {
  if (const Status s = check_outputs(f); !s.ok()) {
    if (o.distributed) mpi_release_workers();
    return cli::report_error(kTool, s.error());
  }
  ProgressLine progress;
  o.progress = [&](long done, long total) { progress.update("campaign", done, total, ""); };
  auto r = run_campaign(cfg.spec, o);
  progress.finish();
  if (!r) return cli::report_error(kTool, r.error());
  const long sims = static_cast<long>(r->records.size()) - r->resumed;
  std::fprintf(stderr, "%s: campaign: %ld simulations in %.1f s (%.2f per second, %d threads%s)\n",
               kTool, sims, r->wall_seconds, r->wall_seconds > 0 ? sims / r->wall_seconds : 0.0,
               f.threads, o.distributed ? " on rank 0 plus the other ranks" : "");
  if (!f.worst_dir.empty())
    if (const Status s = write_worst(cfg, *r, f.worst_dir); !s.ok())
      return cli::report_error(kTool, s.error());
  if (!f.report.empty())
    if (const Status s = write_report_bundle(campaign_report_files(cfg.spec, *r, f.report, command));
        !s.ok())
      return cli::report_error(kTool, s.error());
  std::cout << (f.json ? campaign_json(cfg.spec, *r).dump(2) + "\n" : campaign_text(cfg.spec, *r));
  if (!r->partial) return cli::kExitOk;
  const std::string hint = f.results.empty() ? "" : "; continue with the same flags plus --resume";
  std::fprintf(stderr, "%s: %s after %ld of %ld samples: partial result%s\n", kTool,
               r->stop_reason.c_str(), r->finished, r->samples, hint.c_str());
  return r->stop_reason == "interrupted" ? cli::kExitInterrupted : cli::kExitVerificationFailed;
}

int run_campaign_cmd(const CampaignFlags& f, const CLI::App& sub, const std::string& command) {
  auto world = mpi_start(nullptr, nullptr);
  if (!world) return cli::report_error(kTool, world.error());
  struct Finalize {
    ~Finalize() { mpi_stop(); }
  } finalize;
  const bool quiet = world->rank > 0;  // every rank reads the same input; rank 0 reports
  auto in = inputs_from_flags(f, sub);
  if (!in) return quiet ? cli::kExitBadInput : cli::report_error(kTool, in.error());
  auto cfg = load_campaign_config(*in);
  if (!cfg) return quiet ? cli::exit_code_for(cfg.error()) : cli::report_error(kTool, cfg.error());
  CampaignOptions o;
  o.threads = f.threads;
  o.results_path = f.results;
  o.resume = f.resume;
  o.max_time = f.max_time;
  o.distributed = world->size > 1;
  if (const Status s = o.Validate(); !s.ok())
    return quiet ? cli::kExitBadInput : cli::report_error(kTool, s.error());
  install_interrupt_handler();
  if (!quiet) return run_main_rank(f, *cfg, o, command);
  const Status s = run_campaign_worker(cfg->spec);
  return s.ok() ? cli::kExitOk : cli::exit_code_for(s.error());
}

}  // namespace

namespace ermcsi::cli {

std::function<int()> add_campaign_command(CLI::App& app, const std::string& command) {
  auto f = std::make_shared<CampaignFlags>();
  CLI::App* sub = app.add_subcommand(
      "campaign", "Robustness campaign: Monte Carlo over payload, link inertias, damping, torque limits, "
      "noise, initial posture, sample rate");
  sub->add_option("--config", f->config, "TOML file: a simulate config plus [campaign]");
  sub->add_option("--scenario", f->scenario,
                  "built-in scenario (as for simulate; default paper-normal, with --robot "
                  "point-to-point)");
  sub->add_option("--robot", f->robot, "URDF file of the arm (default: the paper's two-link arm)");
  sub->add_option("--base", f->base, "--robot: first link of the chain");
  sub->add_option("--tip", f->tip, "--robot: last link of the chain");
  sub->add_option("--design", f->design, "design JSON of 'ermcsi-design synthesize --json'");
  sub->add_option("--controller", f->controllers,
                  "controller kind(s), comma-separated, simulated on the same samples (type1 | "
                  "type2 | ermcsi | mcs | pid | off; default: [controller] or type2)")
      ->delimiter(',');
  sub->add_option("--pid-normal", f->pid_normal,
                  "tuned PID (JSON of 'ermcsi-tune run --controller pid --json') for a scenario "
                  "with the paper's normal torque limits: the PID controller takes its gains and "
                  "is named pid-tuned");
  sub->add_option("--pid-strict", f->pid_strict,
                  "the same for the paper's strict torque limits (paper-strict, -strict-slow)");
  sub->add_option("--samples", f->samples, "N, [1, 1000000] (default 64)");
  sub->add_option("--seed", f->seed, "design and bootstrap seed (default 1)");
  sub->add_option("--sampling", f->sampling, "sobol (default) | latin-hypercube | monte-carlo");
  sub->add_option("--duration", f->duration, "simulated time per sample in s, (0, 1e6]");
  sub->add_option("--require", f->require,
                  "METRIC=THRESHOLD: violated when the metric exceeds it (repeatable)");
  sub->add_option("--threads", f->threads, "concurrent simulations, [1, 256] (default 1)");
  sub->add_flag("--json", f->json, "print the summary as JSON (no wall times: comparable bytes)");
  sub->add_option("--results", f->results,
                  "JSON-lines file, one line per sample and controller as it finishes (the "
                  "checkpoint of --resume)");
  sub->add_flag("--resume", f->resume, "finish the campaign of --results FILE");
  sub->add_option("--max-time", f->max_time, "wall-time limit in s, [0, 1e9] (0 = none)");
  sub->add_option("--worst-dir", f->worst_dir,
                  "write the worst sample per metric and controller as simulate configs here");
  sub->add_option("--report", f->report, "write a Markdown report with histogram and ECDF plots");
  return [f, sub, command]() { return run_campaign_cmd(*f, *sub, command); };
}

}  // namespace ermcsi::cli
