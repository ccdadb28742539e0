#include "ermcsi/report/tuning_report.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ermcsi/report/svg_plot.h"
#include "ermcsi/report/json_values.h"

namespace ermcsi {

namespace {
using nlohmann::json;


json metrics_json(const VariantOutcome& o) {
  json j;
  j["ok"] = o.ok;
  if (!o.ok) {
    j["failure"] = o.failure;
    return j;
  }
  const Metrics& m = o.metrics;
  auto arr = [](const std::vector<double>& v) {
    json a = json::array();
    for (double x : v) a.push_back(json_number(x));
    return a;
  };
  j["cost"] = json_number(o.cost);
  j["iae"] = arr(m.iae);
  j["ise"] = arr(m.ise);
  j["itae"] = arr(m.itae);
  j["max_sink_theta1"] = json_number(m.max_sink_theta1);
  j["peak_commanded_torque"] = arr(m.peak_commanded_torque);
  j["saturated_fraction"] = arr(m.saturated_fraction);
  j["control_effort"] = arr(m.control_effort);
  j["kf_norm_final"] = json_number(m.kf_norm_final);
  j["kf_norm_slope_last_third"] = json_number(m.kf_norm_slope_last_third);
  return j;
}

json controller_json(const TunedController& tc) {
  const OptimizationResult& o = tc.optimization;
  json j;
  j["controller"] = to_string(tc.kind);
  json best = json::object();
  json paper = json::object();
  for (std::size_t i = 0; i < o.names.size(); ++i) {
    best[o.names[i]] = json_number(o.best_x[i]);
    paper[o.names[i]] = json_number(o.start_x[i]);
  }
  j["best"] = best;
  j["paper"] = paper;
  j["best_cost"] = json_number(o.found_feasible ? o.best_eval.cost : INFINITY);
  j["baseline_cost"] = json_number(o.start_eval.cost);
  j["evaluations"] = o.evaluations;
  j["rejected"] = o.rejected;
  j["infeasible"] = o.infeasible;
  j["computed"] = o.computed;
  j["cache_hits"] = o.cache_hits;
  j["replayed"] = o.replayed;
  j["wall_seconds"] = json_number(o.wall_seconds);
  j["seed"] = o.seed;
  j["threads"] = o.threads;
  j["partial"] = o.partial;
  j["osp_ok"] = tc.tuned_stability.ok && !tc.tuned_stability.waived;
  json stages = json::array();
  for (const auto& s : o.stages) {
    json st;
    st["name"] = s.name;
    st["algorithm"] = s.algorithm;
    st["evaluations"] = s.evaluations;
    st["budget"] = s.budget;
    st["cost_before"] = json_number(s.cost_before);
    st["cost_after"] = json_number(s.cost_after);
    st["improved"] = s.improved();
    st["stop_reason"] = s.stop_reason;
    st["wall_seconds"] = json_number(s.wall_seconds);
    stages.push_back(st);
  }
  j["stages"] = stages;
  json probes = json::array();
  for (const ParameterProbe& pr : tc.probes)
    probes.push_back({{"name", pr.name},
                      {"tuned", json_number(pr.tuned)},
                      {"minus", json_number(pr.minus)},
                      {"plus", json_number(pr.plus)},
                      {"cost_minus", json_number(pr.cost_minus)},
                      {"cost_plus", json_number(pr.cost_plus)}});
  j["probes"] = probes;
  json scen = json::array();
  for (std::size_t i = 0; i < tc.tuned_outcomes.size(); ++i) {
    json s;
    s["scenario"] = tc.tuned_outcomes[i].scenario;
    s["variant"] = tc.tuned_outcomes[i].variant;
    if (i < tc.paper_outcomes.size()) s["baseline"] = metrics_json(tc.paper_outcomes[i]);
    s["tuned"] = metrics_json(tc.tuned_outcomes[i]);
    scen.push_back(s);
  }
  j["scenarios"] = scen;
  return j;
}

std::string cost_text(double c) { return std::isfinite(c) ? fmt_sig(c, 5) : "failed"; }

std::string short_reason(std::string s) {
  for (char& c : s)
    if (c == '|') c = '/';
  return s;
}

std::string params_text(const TunedController& tc, const std::vector<double>& x) {
  std::string s;
  for (std::size_t i = 0; i < tc.optimization.names.size() && i < x.size(); ++i)
    s += fmt::format("{}{} = {}", i ? ", " : "", tc.optimization.names[i], fmt_sig(x[i], 4));
  return s;
}

Plot cost_plot(const TunedController& tc, const std::string& title) {
  Plot p;
  p.title = title;
  p.x_label = "objective call";
  p.y_label = "cost J (paper parameters = 1 for type 1)";
  p.log_y = true;
  PlotSeries all{"evaluated candidates", {}, {}, "#9ecae1", false, false, true};
  PlotSeries best{"best so far", {}, {}, "#d62728", false, true, false};
  for (const auto& t : tc.optimization.trace) {
    if (std::isfinite(t.cost)) {
      all.x.push_back(static_cast<double>(t.index));
      all.y.push_back(t.cost);
    }
    if (std::isfinite(t.best)) {
      best.x.push_back(static_cast<double>(t.index));
      best.y.push_back(t.best);
    }
  }
  p.series = {all, best};
  // Stage boundaries as vertical lines.
  long at = 0;
  for (const auto& s : tc.optimization.stages) {
    at += s.evaluations;
    p.vlines.push_back(static_cast<double>(at) - 0.5);
  }
  if (!p.vlines.empty()) p.vlines.pop_back();
  return p;
}

}  // namespace

std::string render_tuning_json(const TuningRunResult& run) {
  json j = controller_json(run.main);
  j["paper_cost"] = json_number(run.main.paper_cost);
  j["tuned_cost"] = json_number(run.main.tuned_cost);
  j["osp_waived"] = run.problem.waive_osp;
  j["partial"] = run.partial;
  if (run.partial) j["partial_reason"] = run.partial_reason;
  j["wall_seconds"] = json_number(run.wall_seconds);
  j["tuning_wall_seconds"] = json_number(run.main.optimization.wall_seconds);
  if (run.pid) j["pid"] = controller_json(*run.pid);
  json val = json::array();
  for (const auto& r : run.validation) {
    json v;
    v["scenario"] = r.scenario;
    v["variant"] = r.variant;
    for (std::size_t c = 0; c < r.outcomes.size() && c < run.validation_labels.size(); ++c)
      v[run.validation_labels[c]] = metrics_json(r.outcomes[c]);
    val.push_back(v);
  }
  j["validation"] = val;
  json warnings = json::array();
  for (const auto& w : run.warnings) warnings.push_back(w);
  j["warnings"] = warnings;
  j["versions"] = run.versions;
  return j.dump(2) + "\n";
}

std::string render_tuning_text(const TuningRunResult& run) {
  std::string s;
  if (run.partial) s += "PARTIAL RESULT (" + run.partial_reason + ")\n";
  if (run.problem.waive_osp) s += "WARNING: OSP condition waived (--waive-osp)\n";
  s += to_string(run.main.kind) + ": " + run.main.optimization.FullReport();
  s += fmt::format("J on the tuning set: paper {} -> tuned {}\n", cost_text(run.main.paper_cost),
                   cost_text(run.main.tuned_cost));
  if (run.pid) {
    s += "pid baseline: " + run.pid->optimization.FullReport();
    s += fmt::format("J on the tuning set: default pid {} -> tuned pid {}\n",
                     cost_text(run.pid->paper_cost), cost_text(run.pid->tuned_cost));
  }
  for (const auto& w : run.warnings) s += "warning: " + w + "\n";
  s += fmt::format("wall time {:.1f} s\n", run.wall_seconds);
  return s;
}

std::vector<ReportFile> render_tuning_report(const TuningRunResult& run,
                                             const std::string& markdown_path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(markdown_path).parent_path();
  const std::string stem = fs::path(markdown_path).stem().string();
  std::vector<ReportFile> files;
  auto figure = [&](const std::string& name, const Plot& plot) {
    const std::string path = (dir / "figures" / (stem + "-" + name + ".svg")).string();
    files.push_back({path, render_svg(plot)});
    return relative_link(markdown_path, path);
  };
  const TunedController& tc = run.main;
  const OptimizationResult& o = tc.optimization;
  const std::string kind = to_string(tc.kind);
  std::string md = fmt::format("# Tuning {} Er-MCSI parameters over simulated trajectories\n\n",
                               kind == "pid" ? std::string("PID") : kind);
  if (run.partial)
    md += "> **PARTIAL RESULT** (" + run.partial_reason +
          "): the optimiser was stopped early; the numbers below are the best found so far.\n\n";
  if (run.problem.waive_osp)
    md += "> **WARNING: the OSP condition was waived (`--waive-osp`).** The stability "
          "Proposition of section III-D does not cover these parameters.\n\n";
  md += "Generated by `" + run.command + "`.\n\n";

  // Summary.
  md += "## Result\n\n";
  std::vector<std::vector<std::string>> prow;
  for (std::size_t i = 0; i < o.names.size(); ++i) {
    const auto& ps = tc.parameters[i];
    prow.push_back({o.names[i], fmt_sig(o.start_x[i], 6), fmt_sig(o.best_x[i], 6),
                    fmt::format("[{}, {}] {}", fmt_sig(ps.lower, 3), fmt_sig(ps.upper, 3),
                                to_string(ps.scale))});
  }
  md += markdown_table({"parameter", "paper", "tuned", "bounds, scale"}, prow);
  md += fmt::format(
      "\nCost J on the tuning set (lower is better; the paper's type-1 parameters score 1 by "
      "construction): **paper {} → tuned {}** ({:+.2f} %).\n",
      cost_text(tc.paper_cost), cost_text(tc.tuned_cost),
      100.0 * (tc.tuned_cost / tc.paper_cost - 1.0));
  if (run.pid) {
    md += fmt::format(
        "The PID baseline, tuned with the same scenarios, budget and cost: default gains {} → "
        "tuned {} ({}).\n",
        cost_text(run.pid->paper_cost), cost_text(run.pid->tuned_cost),
        params_text(*run.pid, run.pid->optimization.best_x));
    const double diff = 100.0 * (run.pid->tuned_cost / tc.tuned_cost - 1.0);
    md += fmt::format("On this cost the tuned PID is {:.2f} % {} than the tuned {}.\n",
                      std::abs(diff), diff >= 0 ? "worse" : "better", kind);
  }
  md += "\n";

  // Problem.
  md += "## Problem\n\n";
  md += fmt::format("Controller **{}**; fixed parameters: α = {}, β = {}, ε = {}, ε0 = {}, γ = {}, "
                    "τ = {}, d = {} (the paper's unless free above).\n\n",
                    kind, fmt_sig(tc.paper_spec.filters.alpha), fmt_sig(tc.paper_spec.filters.beta),
                    fmt_sig(tc.paper_spec.filters.eps), fmt_sig(tc.paper_spec.filters.eps0),
                    fmt_sig(tc.paper_spec.filters.gamma), fmt_sig(tc.paper_spec.filters.tau),
                    fmt_sig(tc.paper_spec.d));
  std::vector<std::vector<std::string>> srow;
  for (const auto& s : run.problem.scenarios) {
    std::string vars;
    for (const auto& v : s.variants) vars += (vars.empty() ? "" : "; ") + v.name;
    srow.push_back({s.scenario, s.duration ? fmt_sig(*s.duration) + " s" : "full",
                    vars.empty() ? "nominal" : vars, to_string(s.aggregation), fmt_sig(s.weight)});
  }
  md += markdown_table({"scenario", "window", "variants", "over variants", "weight"}, srow);
  const auto& w = run.problem.weights;
  md += fmt::format(
      "\nCost of one variant: c = {}·(1/m)Σᵢ IAEᵢ/IAEᵢʳᵉᶠ + {}·sink/max(sinkʳᵉᶠ, {} rad) + "
      "{}·|K_F slope|/max(|slopeʳᵉᶠ|, {}) + {}·Σ effort/Σ effortʳᵉᶠ, where ʳᵉᶠ is the same "
      "variant simulated with the paper's {} parameters. A scenario aggregates its variants, J "
      "is the weighted mean over scenarios. IAE is of the model-following error θ̄ − θ (true "
      "angles).\n\n",
      fmt_sig(w.iae), fmt_sig(w.sink), fmt_sig(w.sink_floor), fmt_sig(w.windup),
      fmt_sig(w.windup_floor), fmt_sig(w.effort), to_string(run.problem.reference_controller));
  md += fmt::format(
      "Stability conditions, checked on every candidate *before* it is simulated: d > 0.5 "
      "(Q ≻ 0), ε, ε0 > 0, and the exact OSP check (`ermcsi-verify filter`) of G_P and "
      "(1/(q+ε0))G_F (eqs. (18)–(19)){}. Simulations: CVODE at rtol {}, at most {} times the "
      "integrator steps the reference needed on the same variant (more = infeasible, \"too "
      "slow\"); residuals for the Ceres "
      "refinement: θ̄ − θ every {} s, scaled by the reference ISE.\n\n",
      run.problem.waive_osp ? " — **G_P condition waived**" : "", fmt_sig(run.problem.sim.rtol),
      fmt_sig(run.problem.max_steps_factor), fmt_sig(run.problem.residual_interval));

  // Optimiser.
  const OptimizerOptions& oo = run.options.optimizer;
  md += "## Optimiser\n\n";
  md += fmt::format(
      "Global `{}` → local `{}` → Ceres refinement `{}` in the unit box (log scale for α, β, γ, "
      "ε; linear for d, τ). Budget {} objective calls (global {} %, local {} %, rest to the "
      "refinement), time limit {}, seed {} (`nlopt::srand` before every stage), {} thread(s), "
      "local xtol {}, local initial step {}, refinement relative step {}.\n\n",
      to_string(oo.global), to_string(oo.local), to_string(oo.refine), oo.max_evals,
      fmt_sig(100 * oo.global_fraction, 3), fmt_sig(100 * oo.local_fraction, 3),
      oo.max_time > 0 ? fmt_sig(oo.max_time) + " s" : std::string("none"), oo.seed, oo.threads,
      fmt_sig(oo.local_xtol), fmt_sig(oo.local_initial_step), fmt_sig(oo.refine_step));
  auto stage_table = [&](const TunedController& t) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& s : t.optimization.stages) {
      std::string extra;
      if (s.name == "refine" && s.ssq_before > 0)
        extra = fmt::format(" (½‖r‖² {} → {})", fmt_sig(s.ssq_before, 4), fmt_sig(s.ssq_after, 4));
      rows.push_back({s.name, s.algorithm, fmt::format("{}/{}", s.evaluations, s.budget),
                      std::isfinite(s.cost_before) ? cost_text(s.cost_before) : "none",
                      cost_text(s.cost_after),
                      s.improved() ? "yes" : "no", short_reason(s.stop_reason) + extra,
                      fmt_sig(s.wall_seconds, 3)});
    }
    std::string out = markdown_table(
        {"stage", "algorithm", "calls/budget", "best before", "best after", "improved", "stop",
         "wall s"},
        rows);
    const auto& op = t.optimization;
    out += fmt::format(
        "\n{} objective calls: {} simulated, {} cache hits, {} replayed from a checkpoint, **{} "
        "rejected** by the stability pre-check, **{} infeasible** (diverged or too slow); {:.1f} "
        "s, {:.2f} simulated candidates per second (wall time on a shared machine).\n\n",
        op.evaluations, op.computed, op.cache_hits, op.replayed, op.rejected, op.infeasible,
        op.wall_seconds, op.wall_seconds > 0 ? op.computed / op.wall_seconds : 0.0);
    return out;
  };
  md += "### " + kind + "\n\n" + stage_table(tc);
  md += "![cost over evaluations](" + figure("cost-" + kind, cost_plot(tc, "Cost over objective calls, " + kind)) + ")\n\n";
  if (run.pid) {
    md += "### PID baseline\n\n" + stage_table(*run.pid);
    md += "![cost over evaluations](" + figure("cost-pid", cost_plot(*run.pid, "Cost over objective calls, PID")) + ")\n\n";
  }

  // How well the cost determines each tuned parameter.
  if (!tc.probes.empty()) {
    md += "## How well the cost determines each parameter\n\n";
    md += fmt::format(
        "J at the tuned point (J = {}) with one parameter moved by ±{} of its log or linear range "
        "in the optimiser's unit box, the others fixed. A change below 0.1 % either way means this "
        "cost does not determine the parameter: other values would serve as well.\n\n",
        cost_text(tc.tuned_cost), fmt_sig(run.options.probe_step, 2));
    const auto change = [&tc](double cost) { return cost / tc.tuned_cost - 1.0; };
    const auto cost_cell = [&](double cost, const std::string& note) {
      if (!std::isfinite(cost)) return note;
      return fmt::format("{} ({:+.3g} %){}", cost_text(cost), 100.0 * change(cost),
                         note.empty() ? "" : ", " + note);
    };
    std::vector<std::vector<std::string>> rows;
    for (const ParameterProbe& pr : tc.probes) {
      double spread = 0.0;
      bool probed = false;
      for (const double c : {pr.cost_minus, pr.cost_plus})
        if (std::isfinite(c)) {
          probed = true;
          spread = std::max(spread, std::abs(change(c)));
        }
      rows.push_back({pr.name, fmt_sig(pr.tuned, 6), fmt_sig(pr.minus, 4),
                      cost_cell(pr.cost_minus, pr.note_minus), fmt_sig(pr.plus, 4),
                      cost_cell(pr.cost_plus, pr.note_plus),
                      !probed ? "not probed" : spread < 1e-3 ? "**not determined**" : "determined"});
    }
    md += markdown_table({"parameter", "tuned", "moved down to", "J there", "moved up to",
                          "J there", "verdict"},
                         rows);
    md += "\n";
  }

  // Per-scenario metrics on the tuning set.
  md += "## Per-scenario metrics on the tuning set\n\n";
  {
    std::vector<std::string> header = {"scenario", "variant"};
    std::vector<std::pair<std::string, const std::vector<VariantOutcome>*>> cols = {
        {"paper", &tc.paper_outcomes}, {"tuned", &tc.tuned_outcomes}};
    if (run.pid) cols.push_back({"tuned PID", &run.pid->tuned_outcomes});
    for (const auto& c : cols) {
      header.push_back(c.first + " IAE₁");
      header.push_back(c.first + " IAE₂");
      header.push_back(c.first + " sink θ₁");
      header.push_back(c.first + " c");
    }
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < tc.tuned_outcomes.size(); ++i) {
      std::vector<std::string> r = {tc.tuned_outcomes[i].scenario, tc.tuned_outcomes[i].variant};
      for (const auto& c : cols) {
        if (i >= c.second->size() || !(*c.second)[i].ok) {
          r.insert(r.end(), {"failed", "", "", ""});
          continue;
        }
        const auto& m = (*c.second)[i].metrics;
        r.push_back(fmt_sig(m.iae.at(0), 4));
        r.push_back(fmt_sig(m.iae.size() > 1 ? m.iae[1] : NAN, 4));
        r.push_back(fmt_sig(m.max_sink_theta1, 3));
        r.push_back(fmt_sig((*c.second)[i].cost, 4));
      }
      rows.push_back(r);
    }
    md += markdown_table(header, rows);
    md += "\nIAE in rad·s, sink in rad, c = variant cost (see Problem).\n\n";
  }

  // Validation.
  if (!run.validation.empty()) {
    md += "## Held-out validation (full-length scenarios, unseen noise seeds and payloads)\n\n";
    std::vector<std::string> header = {"scenario", "variant"};
    for (const auto& l : run.validation_labels) {
      header.push_back(l + " IAE₁+IAE₂");
      header.push_back(l + " sink θ₁");
      header.push_back(l + " c");
    }
    std::vector<std::vector<std::string>> rows;
    std::vector<double> mean(run.validation_labels.size(), 0.0);
    for (const auto& r : run.validation) {
      std::vector<std::string> cells = {r.scenario, r.variant};
      for (std::size_t c = 0; c < r.outcomes.size(); ++c) {
        const auto& oc = r.outcomes[c];
        if (!oc.ok) {
          cells.insert(cells.end(), {"failed: " + short_reason(oc.failure), "", ""});
          mean[c] = INFINITY;
          continue;
        }
        double iae = 0;
        for (double v : oc.metrics.iae) iae += v;
        cells.push_back(fmt_sig(iae, 4));
        cells.push_back(fmt_sig(oc.metrics.max_sink_theta1, 3));
        cells.push_back(fmt_sig(oc.cost, 4));
        mean[c] += oc.cost / static_cast<double>(run.validation.size());
      }
      rows.push_back(cells);
    }
    std::vector<std::string> mrow = {"**mean c**", ""};
    for (double m : mean) mrow.insert(mrow.end(), {"", "", "**" + cost_text(m) + "**"});
    rows.push_back(mrow);
    md += markdown_table(header, rows);
    md += "\nc is normalised per variant by the paper's " +
          to_string(run.problem.reference_controller) +
          " parameters on that variant, so 1 = as good as the paper.\n\n";
  }

  // Step responses.
  if (!run.steps.empty()) {
    md += "## Step responses of the tuned controller\n\n";
    const double t_show = 6.0;
    for (const auto& sr : run.steps) {
      if (sr.traces.empty() || sr.traces.front().theta.empty()) continue;
      const int m = static_cast<int>(sr.traces.front().theta.size());
      for (int i = 0; i < m; ++i) {
        Plot p;
        p.title = fmt::format("{}: joint {} (first {} s)", sr.scenario, i + 1, fmt_sig(t_show));
        p.x_label = "t [s]";
        p.y_label = fmt::format("θ{} [rad]", i + 1);
        p.x_min = 0.0;
        p.x_max = t_show;
        const StepTrace& first = sr.traces.front();
        p.series.push_back({"r", first.t, first.r[static_cast<std::size_t>(i)], "#7f7f7f", true, true, false});
        p.series.push_back({"θ̄ (reference model)", first.t, first.theta_bar[static_cast<std::size_t>(i)], "#000000", true, false, false});
        const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c"};
        for (std::size_t c = 0; c < sr.traces.size(); ++c) {
          if (sr.traces[c].theta.empty()) continue;
          p.series.push_back({sr.traces[c].label, sr.traces[c].t,
                              sr.traces[c].theta[static_cast<std::size_t>(i)], colors[c % 3], false,
                              false, false});
        }
        p.hlines = {0.0};
        md += "![" + p.title + "](" + figure(fmt::format("step-{}-joint{}", sr.scenario, i + 1), p) + ")\n\n";
      }
    }
  }

  // OSP verdicts.
  md += "## Stability conditions of the tuned parameters\n\n";
  md += fmt::format("Pre-check verdict of the tuned {}: **{}** — {}.\n\n", kind,
                    tc.tuned_stability.ok ? (tc.tuned_stability.waived ? "passes with waiver" : "passes")
                                          : "FAILS",
                    tc.tuned_stability.reason);
  if (tc.gp_verdict || tc.kf_verdict) {
    std::vector<std::vector<std::string>> rows;
    for (const auto* v : {tc.gp_verdict ? &*tc.gp_verdict : nullptr,
                          tc.kf_verdict ? &*tc.kf_verdict : nullptr}) {
      if (!v) continue;
      rows.push_back({v->filter.name, v->stable ? "yes" : "no", v->osp ? "**yes**" : "**no**",
                      fmt_sig(v->output_index.value, 6), fmt_sig(v->input_index.value, 6),
                      short_reason(v->reason)});
    }
    md += markdown_table({"filter", "stable", "OSP", "ρ*", "ν*", "reason"}, rows);
    md += "\n";
  }

  // Reproducibility.
  md += "## Reproducibility\n\n";
  md += fmt::format("- seed: {}\n- threads: {} (the result does not depend on it)\n- versions: {}\n"
                    "- wall time: {:.1f} s (tuning {:.1f} s{})\n- command: `{}`\n",
                    oo.seed, oo.threads, run.versions, run.wall_seconds, o.wall_seconds,
                    run.pid ? fmt::format(", PID baseline {:.1f} s", run.pid->optimization.wall_seconds)
                            : std::string(),
                    run.command);
  if (!run.warnings.empty()) {
    md += "\n## Warnings\n\n";
    for (const auto& wn : run.warnings) md += "- " + wn + "\n";
  }
  files.push_back({markdown_path, md});
  return files;
}

}  // namespace ermcsi
