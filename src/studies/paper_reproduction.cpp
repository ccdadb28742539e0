#include "ermcsi/studies/paper_reproduction.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <utility>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"
#include "ermcsi/studies/mrac_verdict.h"
#include "ermcsi/tune/thread_pool.h"
#include "ermcsi/verify/passivity.h"

namespace ermcsi {

Status PaperReproductionOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit("threads", threads, 1,
                                                          limits::kMaxThreads, "kMaxThreads"));
  for (const auto* pid : {&pid_normal, &pid_strict})
    if (*pid) {
      if ((*pid)->kind != ControllerKind::kPid)
        return invalid_input("pid gains: the controller is " + to_string((*pid)->kind) + ", not pid");
      ERMCSI_RETURN_IF_ERROR((*pid)->Validate(2));
    }
  return Status::Ok();
}

const PaperRun* PaperReproduction::find(const std::string& id) const {
  for (const PaperRun& r : runs)
    if (r.id == id) return &r;
  return nullptr;
}

RunOspVerdict run_osp_verdict(const ControllerSpec& spec) {
  RunOspVerdict v;
  if (spec.kind != ControllerKind::kType1 && spec.kind != ControllerKind::kType2) return v;
  v.type = spec.kind == ControllerKind::kType1 ? FilterType::kType1 : FilterType::kType2;
  v.parameters = spec.filters;
  auto pair = paper_filter_pair(v.type, v.parameters);
  if (!pair) {
    v.error = pair.message();
    return v;
  }
  auto gp = check_filter(pair->G_P);
  auto kf = check_filter(kf_path(pair->G_F, v.parameters.eps0));
  if (!gp || !kf) {
    v.error = !gp ? gp.message() : kf.message();
    return v;
  }
  v.checked = true;
  v.gp_osp = gp->osp;
  v.kf_osp = kf->osp;
  v.gp_index = gp->output_index.value;
  v.kf_index = kf->output_index.value;
  v.gp_reason = gp->reason;
  v.kf_reason = kf->reason;
  for (const FrequencyBand& b : gp->negative_real_bands) v.gp_negative_bands.push_back({b.low, b.high});
  return v;
}

namespace {

PaperRun make_run(const std::string& id, const std::string& figure, const std::string& scenario,
                  ControllerKind kind, std::string description) {
  PaperRun r;
  r.id = id;
  r.figure = figure;
  r.scenario = *builtin_scenario(scenario);
  r.controller = ControllerSpec::paper(kind);
  r.description = std::move(description);
  return r;
}

// Figs. 5–8: the paper's controllers under normal and strict limits, slower model, noise.
void add_tracking_runs(std::vector<PaperRun>* runs) {
  runs->push_back(make_run("fig5-pid", "Fig. 5(a)", "paper-normal", ControllerKind::kPid,
                           "PID (our gains), normal limits 30/11 N m"));
  runs->push_back(make_run("fig5-type1", "Fig. 5(b)", "paper-normal", ControllerKind::kType1,
                           "type 1, α 1e7, β 1e9, ε 0.1, normal limits"));
  runs->push_back(make_run("fig5-type2", "Fig. 5(c)", "paper-normal", ControllerKind::kType2,
                           "type 2, γ 0.01, τ √2, normal limits"));
  runs->push_back(make_run("fig5-mrac", "(extra)", "paper-normal", ControllerKind::kMrac,
                           "MRAC (eq. 3): fixed gains from the arm's inertia M(θ(0)), δ laws α "
                           "1e3, β 100, normal limits"));
  runs->push_back(make_run("fig5-mrac-half-model", "(extra)", "paper-normal",
                           ControllerKind::kMrac,
                           "MRAC with an a-priori model at half the arm's inertia (model scale "
                           "0.5), normal limits"));
  runs->back().controller.mrac.model_scale = 0.5;
  runs->push_back(make_run("fig6-pid", "Fig. 6(a)", "paper-strict", ControllerKind::kPid,
                           "PID (same gains, anti-windup on), strict limits 20/7.3 N m"));
  runs->back().controller.anti_windup = true;
  runs->push_back(make_run("fig6-type1", "Fig. 6(b)", "paper-strict", ControllerKind::kType1,
                           "type 1, strict limits"));
  runs->push_back(make_run("fig6-type2", "Fig. 6(c)", "paper-strict", ControllerKind::kType2,
                           "type 2 with γ = 0.04, strict limits"));
  runs->back().controller.filters.gamma = 0.04;
  runs->push_back(make_run("fig6-type2-g001", "(extra)", "paper-strict", ControllerKind::kType2,
                           "type 2 with γ = 0.01, strict limits (to isolate the effect of γ)"));
  runs->push_back(make_run("fig7-type1", "Fig. 7(a)", "paper-strict-slow", ControllerKind::kType1,
                           "type 1, strict limits, t_s = 0.35 s"));
  runs->push_back(make_run("fig7-type2", "Fig. 7(b)", "paper-strict-slow", ControllerKind::kType2,
                           "type 2 (γ 0.01), strict limits, t_s = 0.35 s"));
  runs->push_back(make_run("fig7-pid", "(extra)", "paper-strict-slow", ControllerKind::kPid,
                           "PID (our gains, anti-windup on), strict limits, t_s = 0.35 s: Fig. 7's "
                           "reference model, so that IAEs compare like with like"));
  runs->back().controller.anti_windup = true;
  runs->push_back(make_run("fig8-type1", "Fig. 8(a)", "paper-noise", ControllerKind::kType1,
                           "type 1, velocity noise σ 2/3 rad/s, hold 10 ms, clip ±2"));
  runs->push_back(make_run("fig8-type2", "Fig. 8(b)", "paper-noise", ControllerKind::kType2,
                           "type 2, velocity noise"));
}

// Fig. 9(a)–(d): 60 s with noise, ε = ε0 = 0 (wind-up) and 0.1 (suppressed), type 1 and 2.
void add_windup_runs(std::vector<PaperRun>* runs) {
  const char* figures[] = {"Fig. 9(a)", "Fig. 9(b)", "Fig. 9(c)", "Fig. 9(d)"};
  int f = 0;
  for (ControllerKind kind : {ControllerKind::kType1, ControllerKind::kType2})
    for (double e : {0.0, 0.1}) {
      const std::string type = to_string(kind);
      runs->push_back(make_run(fmt::format("fig9-{}-eps{}", type, e == 0.0 ? "0" : "01"),
                               figures[f++], "paper-windup", kind,
                               fmt::format("{}, ε = ε₀ = {}, noise, 60 s",
                                           kind == ControllerKind::kType1 ? "type 1" : "type 2", e)));
      runs->back().controller.filters.eps = e;
      runs->back().controller.filters.eps0 = e;
    }
}

// Indices of `runs`, most expensive first (duration, noise 5x), so that the threads finish
// together; ties keep the report order.
std::vector<size_t> longest_first(const std::vector<PaperRun>& runs) {
  std::vector<size_t> order(runs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  const auto cost = [&](size_t i) {
    return runs[i].scenario.duration * (runs[i].scenario.noise.enabled() ? 5.0 : 1.0);
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return cost(a) > cost(b); });
  return order;
}

void simulate_run(const SimulatorOptions& options, PaperRun* r) {
  auto res = simulate_paper(r->scenario, r->controller, options);
  if (!res) {
    r->error = res.message();
    return;
  }
  if (!res->completed()) r->error = res->termination_detail;
  r->result = std::move(*res);
  r->simulated = true;
}

// The result of run `id` for a judge: nullptr when missing or when the simulator returned an
// error; a run that ended early is passed on (the judge reports its termination).
const SimulationResult* result_of(const std::vector<PaperRun>& runs, const std::string& id) {
  for (const PaperRun& r : runs)
    if (r.id == id) return r.simulated ? &r.result : nullptr;
  return nullptr;
}

}  // namespace

namespace {
// The PID runs take the gains tuned for their torque-limit regime when there are any.
void use_tuned_pid(const PaperReproductionOptions& o, std::vector<PaperRun>* runs) {
  for (PaperRun& r : *runs) {
    const bool normal = r.id == "fig5-pid", strict = r.id == "fig6-pid" || r.id == "fig7-pid";
    const auto& pid = normal ? o.pid_normal : o.pid_strict;
    if ((!normal && !strict) || !pid) continue;
    r.controller = *pid;
    r.description = fmt::format("PID tuned for the {} limits ({}), {}{}", normal ? "normal" : "strict",
                                normal ? o.pid_normal_source : o.pid_strict_source,
                                normal ? "30/11 N m" : "20/7.3 N m",
                                r.id == "fig7-pid" ? ", t_s = 0.35 s: Fig. 7's reference model, so "
                                                     "that IAEs compare like with like"
                                                   : "");
  }
}
}  // namespace

std::vector<PaperRun> paper_runs(std::uint64_t seed, const PaperReproductionOptions& options) {
  std::vector<PaperRun> runs;
  add_tracking_runs(&runs);
  add_windup_runs(&runs);
  use_tuned_pid(options, &runs);
  for (PaperRun& r : runs) r.scenario.noise.seed = seed;
  for (PaperRun& r : runs) r.osp = run_osp_verdict(r.controller);
  return runs;
}

std::vector<ClaimVerdict> judge_paper_claims(const std::vector<PaperRun>& runs) {
  const auto get = [&](const std::string& id) { return result_of(runs, id); };
  std::vector<ClaimVerdict> claims;
  const auto add = [&](std::vector<ClaimVerdict> v) {
    for (ClaimVerdict& c : v) claims.push_back(std::move(c));
  };
  add(judge_fig5_similarity(get("fig5-pid"), get("fig5-type1"), get("fig5-type2")));
  add(judge_fig5_coupling(get("fig5-pid"), get("fig5-type1"), get("fig5-type2")));
  claims.push_back(judge_fig6_sink(get("fig6-type1")));
  add(judge_fig6_early_sink(get("fig6-type1"), get("fig6-type2"), get("fig6-type2-g001")));
  // Fig. 7's type 2 runs at γ 0.01, so its Fig. 6 counterpart is the γ 0.01 extra run.
  add(judge_fig7_slower_model(get("fig6-pid"), get("fig7-pid"), get("fig6-type1"),
                              get("fig6-type2-g001"), get("fig7-type1"), get("fig7-type2")));
  add(judge_fig8_noise(get("fig5-type1"), get("fig8-type1"), get("fig5-type2"), get("fig8-type2")));
  for (ControllerKind kind : {ControllerKind::kType1, ControllerKind::kType2}) {
    const std::string type = to_string(kind);
    claims.push_back(
        judge_fig9_windup(kind, get("fig9-" + type + "-eps0"), get("fig9-" + type + "-eps01")));
  }
  for (ControllerKind kind : {ControllerKind::kType1, ControllerKind::kType2})
    claims.push_back(judge_gain_settling(kind, get("fig9-" + to_string(kind) + "-eps01")));
  claims.push_back(
      judge_mrac_knowledge(get("fig5-mrac"), get("fig5-mrac-half-model"), get("fig5-type1")));
  return claims;
}

Expected<PaperReproduction> reproduce_paper(const PaperReproductionOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  const auto start = std::chrono::steady_clock::now();
  PaperReproduction out;
  out.options.check_convergence = options.check_convergence;
  out.options.check_sensitivity = options.check_convergence;
  out.runs = paper_runs(options.seed, options);
  const std::vector<size_t> order = longest_first(out.runs);
  ThreadPool pool(options.threads);
  pool.run(static_cast<int>(order.size()),
           [&](int k) { simulate_run(out.options, &out.runs[order[static_cast<size_t>(k)]]); });
  out.claims = judge_paper_claims(out.runs);
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace ermcsi
