// reports/paper/simulation.md: the claims of section IV-E with one verdict per controller and
// claim, the filter verdict of every run, what the actuators do, the metrics split by kind, and
// every run's figures; beside it simulation-metrics.csv (one row per run and joint).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <functional>

#include "ermcsi/report/markdown.h"
#include "ermcsi/report/simulation_report.h"
#include "ermcsi/studies/mrac_verdict.h"
#include "simulation_figures.h"
#include "simulation_tables.h"

namespace ermcsi {
namespace {

std::string dir_of(const std::string& path) {
  const std::string d = std::filesystem::path(path).parent_path().string();
  return d.empty() ? "." : d;
}
std::string stem_of(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

std::string list(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + fmt_sig(x, 4);
  return s;
}

bool usable(const PaperRun& r) { return r.simulated && r.error.empty(); }

bool is_windup(const PaperRun& r) { return r.id.rfind("fig9", 0) == 0; }

// The run lengths of the Fig. 9 runs (windup) or of the others, "20" or "20–30" (s).
std::string run_length(const PaperReproduction& paper, bool windup) {
  double lo = INFINITY, hi = -INFINITY;
  for (const PaperRun& r : paper.runs)
    if (is_windup(r) == windup) {
      lo = std::min(lo, r.scenario.duration);
      hi = std::max(hi, r.scenario.duration);
    }
  if (!(lo <= hi)) return "n/a";
  return lo == hi ? fmt_sig(lo) : fmt_sig(lo) + "–" + fmt_sig(hi);
}

// "fig5-pid (Fig. 5(a))", "fig7-pid (extra)".
std::string run_name(const PaperRun& r) {
  return r.id + " " + (r.figure.rfind("(", 0) == 0 ? r.figure : "(" + r.figure + ")");
}

std::string setup_text(const PaperReproduction& paper) {
  const SimulatorOptions& o = paper.options;
  std::string md = fmt::format(
      "All runs: the paper's two-link arm (section IV-A), reference model ω_n = 4/t_s, ζ = 1, "
      "C_E of eq. (20) with d = 1, square-wave references (2 s period, 0.5 rad amplitude about "
      "0.5 rad, joint 2 delayed 0.5 s), arm at rest at θ = 0. Run length: {} s for Figs. 5–8, "
      "{} s for Fig. 9. Torque limits u_L (joint 1 / joint 2): normal 30 / 11 N m (Figs. 5, 8 "
      "and 9), strict 20 / 7.3 N m (Figs. 6 and 7). Velocity noise (Figs. 8, 9): σ 2/3 rad/s, "
      "held 10 ms, clipped at ±2 rad/s, seed {}. CVODE BDF with rtol {}, atol θ {} rad, θ̇ {} "
      "rad/s, x_FE {}, gains {}. Each run's convergence error is the largest θ difference against "
      "a rerun with every tolerance 100x tighter; its sensitivity error the largest θ difference "
      "between that tighter rerun and one more with θ1(0) = {} rad (the dynamics' own "
      "amplification of a rounding-sized perturbation). Total wall time {:.1f} s.\n\n",
      run_length(paper, false), run_length(paper, true),
      paper.runs.empty() ? 1 : paper.runs.front().scenario.noise.seed, fmt_sig(o.rtol),
      fmt_sig(o.atol_angle), fmt_sig(o.atol_velocity), fmt_sig(o.atol_error_state),
      fmt_sig(o.atol_gain), fmt_sig(o.sensitivity_perturbation), paper.wall_seconds);
  md += "Notation: joint 1 is the shoulder, joint 2 the elbow; every per-joint column names its "
        "joint. e = θ̄ − θ is the model-following error (model output minus arm angle), u_cmd "
        "the commanded and sat(u) the applied torque, ε₀ the leak of x_FE (eq. (8)); the CSV "
        "and JSON outputs write ε₀ as eps0.\n\n";
  return md;
}

std::string pid_text(const PaperReproduction& paper) {
  std::string md = "**The PID.** The paper does not give its \"best tuned\" gains; these are "
                   "ours, per torque-limit regime (on θ̄ − θ):\n\n";
  std::vector<std::vector<std::string>> rows;
  for (const PaperRun& r : paper.runs) {
    if (r.controller.kind != ControllerKind::kPid) continue;
    const ControllerSpec& c = r.controller;
    rows.push_back({r.id, r.description, list(c.kp), list(c.ki), list(c.kd),
                    c.anti_windup ? "on" : "off"});
  }
  md += markdown_table({"run", "gains from", "k_p joint 1, 2 (N m/rad)",
                        "k_i joint 1, 2 (N m/(rad s))", "k_d joint 1, 2 (N m s/rad)",
                        "anti-windup"},
                       rows);
  return md + "\n";
}

std::string filters_text(const PaperReproduction& paper) {
  std::string md =
      "## Filter verdicts of the runs\n\nThe Proposition (section III-D) guarantees stability "
      "only when G_P and the K_F path (1/(q+ε₀))G_F are output strictly passive (OSP). Each run's "
      "own (α, β, γ, ε, ε₀) is checked exactly by the verify library (the method of "
      "filters-type1.md and filters-type2.md):\n\n";
  std::vector<std::vector<std::string>> rows;
  for (const PaperRun& r : paper.runs) {
    const RunOspVerdict& v = r.osp;
    if (!v.checked) continue;
    const FilterParameters& p = v.parameters;
    std::string negative;
    for (const auto& [lo, hi] : v.gp_negative_bands)
      negative += fmt::format("{}({}, {})", negative.empty() ? "" : ", ", fmt_sig(lo, 3),
                              std::isfinite(hi) ? fmt_sig(hi, 3) : "∞");
    rows.push_back({r.id, v.type == FilterType::kType1 ? "type 1" : "type 2", fmt_sig(p.alpha, 3),
                    fmt_sig(p.beta, 3), v.type == FilterType::kType2 ? fmt_sig(p.gamma, 3) : "–",
                    fmt_sig(p.eps, 3), fmt_sig(p.eps0, 3),
                    fmt::format("{} ({})", v.gp_osp ? "yes" : "**no**", rho_star_text(v.gp_index, 3)),
                    negative.empty() ? "none" : negative,
                    fmt::format("{} ({})", v.kf_osp ? "yes" : "**no**", rho_star_text(v.kf_index, 3)),
                    v.osp() ? "yes" : "**no**"});
  }
  md += markdown_table({"run", "filters", "α", "β", "γ (s)", "ε (1/s)", "ε₀ (1/s)",
                        "G_P OSP (ρ*)", "Re G_P(jω) < 0 on ω (rad/s)", "K_F path OSP (ρ*)",
                        "stability guarantee"},
                       rows);
  md += "\nType 2's G_P = β/(γ²q² + τγq + 1) has Re[1/G_P(jω)] = (1 − γ²ω²)/β → −∞, so it is "
        "not OSP for any γ > 0, at γ = 0.04 (Fig. 6(c)) as at γ = 0.01. **Every type-2 run below "
        "lacks the paper's stability guarantee**: its verdicts say what the simulation shows, "
        "not what the proof assures. Type 1 with ε = ε₀ = 0 (Fig. 9(a)) is not OSP either "
        "(ρ* = 0 at ω = 0): the wind-up runs are outside the Proposition by design.\n\n";
  return md;
}

std::string verdicts_text(const PaperReproduction& paper) {
  std::string md =
      "## Verdicts, per claim and controller\n\nEach verdict states the numbers it rests on, the "
      "test and its thresholds, and what measurement would change it. A verdict on a type-2 run "
      "(†) holds for this simulation only: its filters are not OSP (above). Differences smaller "
      "than a run's sensitivity error (see Numerics) decide nothing.\n\n";
  std::vector<std::vector<std::string>> rows;
  for (const ClaimVerdict& c : paper.claims) {
    const bool type2 = c.controller.rfind("type 2", 0) == 0;
    rows.push_back({c.claim, c.controller + (type2 ? " †" : ""), c.measured, c.test,
                    "**" + to_string(c.verdict) + "**", c.would_change});
  }
  md += markdown_table({"claim", "controller", "evidence", "test (thresholds)", "verdict",
                        "what would change it"},
                       rows);
  return md + "\n";
}

// What the extra MRAC runs were given that the Er-MCSI runs were not (studies/mrac_verdict.h).
std::string mrac_knowledge_text() {
  std::string md = "**What each controller is given.** ";
  for (const ControllerKnowledge& k : controller_knowledge()) {
    md += fmt::format("{}: ", k.controller);
    for (size_t i = 0; i < k.needs.size(); ++i) md += (i ? "; " : "") + k.needs[i];
    md += ". ";
  }
  return md + "\n\n";
}

std::vector<TableRun> table_runs(const PaperReproduction& paper) {
  std::vector<TableRun> runs;
  for (const PaperRun& r : paper.runs)
    if (usable(r))
      runs.push_back({run_name(r), &r.result, r.scenario.torque_limits, r.scenario.settling_time});
  return runs;
}

// The run of Figs. 5–8 whose joint 1 switches most often between its limits.
const PaperRun* most_switching(const PaperReproduction& paper) {
  const PaperRun* best = nullptr;
  double most = -1;
  for (const PaperRun& r : paper.runs) {
    if (!usable(r) || is_windup(r) || r.result.metrics.switching_rate.empty()) continue;
    const double n = r.result.metrics.switching_rate[0] * r.result.metrics.saturated_time[0];
    if (n > most) {
      most = n;
      best = &r;
    }
  }
  return best;
}


// Switches of joint 1 over the run: the range over the noise-free and over the noisy runs.
struct SwitchRange {
  double lo = INFINITY, hi = -INFINITY, rate_lo = INFINITY, rate_hi = -INFINITY;
  void add(const Metrics& m) {
    const double n = m.switching_rate[0] * m.saturated_time[0];
    lo = std::min(lo, n);
    hi = std::max(hi, n);
    rate_lo = std::min(rate_lo, m.switching_rate[0]);
    rate_hi = std::max(rate_hi, m.switching_rate[0]);
  }
};

std::string actuators_text(const PaperReproduction& paper, const std::string& figure_link,
                           const PaperRun* shown, const SwitchingWindow& w) {
  double peak = 0.0, limit = 0.0;
  SwitchRange clean, noisy;
  for (const PaperRun& r : paper.runs) {
    if (!usable(r) || r.result.metrics.switching_rate.empty()) continue;
    if (r.controller.kind != ControllerKind::kPid)
      for (double u : r.result.metrics.peak_commanded_torque) peak = std::max(peak, u);
    for (double l : r.scenario.torque_limits) limit = std::max(limit, l);
    (r.scenario.noise.enabled() ? noisy : clean).add(r.result.metrics);
  }
  std::string md = fmt::format(
      "## What the actuators do\n\nThe adaptive controllers command torques far beyond the "
      "limits (peak |u_cmd| up to {} N m against u_L <= {} N m) and the saturation clips them. "
      "A switch is u_cmd − sat(u) changing sign, i.e. the applied torque jumping from one limit "
      "to the other (a 2 u_L step); the switching rate counts them per second of saturated time "
      "on every accepted solver step, and the torque variation is ∑|Δsat(u)| over those steps "
      "divided by the run length. Without noise joint 1 switches {}–{} times per run, about once "
      "per reference step (bang-bang on each step, PID included); with velocity noise it "
      "switches {}–{} times per saturated second: there the loop acts as a saturated relay "
      "driven by the noise.\n\n",
      fmt_sig(peak, 3), fmt_sig(limit, 3), fmt_sig(clean.lo, 3), fmt_sig(clean.hi, 3),
      fmt_sig(noisy.rate_lo, 3), fmt_sig(noisy.rate_hi, 3));
  md += actuator_table(table_runs(paper));
  if (shown != nullptr && !figure_link.empty())
    md += fmt::format(
        "\n{} switches joint 1 most often of Figs. 5–8; the zoom shows its busiest {} ms ({} sign changes "
        "on the 1 ms output grid, t = {}–{} s; the grid shows only switching slower than 500 Hz, "
        "the table counts every solver step).\n\n![commanded and applied torque]({})\n",
        run_name(*shown), fmt::format("{:.0f}", 1e3 * (w.t1 - w.t0)), w.changes,
        fmt::format("{:.3f}", w.t0), fmt::format("{:.3f}", w.t1), figure_link);
  md += "\n**On a real drive.** A torque that jumps between ±u_L many times per second is "
        "torque ripple of amplitude 2 u_L at the switching rate: it excites the gear train and "
        "link flexibility the rigid model leaves out, heats the motor, and asks the drive's "
        "current loop for a bandwidth it does not have (typically 0.5–2 kHz; switching near or "
        "above it is filtered into an averaged torque different from the simulated one). The "
        "tracking shown here assumes an ideal, infinitely fast actuator; a hardware-relevant "
        "comparison needs a torque-rate limit or an actuator model (not part of the paper).\n\n";
  return md;
}

std::string metrics_text(const PaperReproduction& paper) {
  const std::vector<TableRun> runs = table_runs(paper);
  std::string md = "## Metrics of every run\n\nModel-following error integrals over the run "
                   "(e = θ̄ − θ):\n\n" + tracking_table(runs);
  md += "\nThe same arm against the reference input r (e = r − θ), independent of the reference "
        "model's t_s; the Fig. 7 verdicts compare these IAEs from t_s = 0.3 s (Fig. 6) to "
        "0.35 s (Fig. 7):\n\n" + reference_iae_table(runs);
  md += "\nPeak errors, θ1's sink and effort:\n\n" + error_effort_table(runs);
  md += fmt::format(
      "\nAdaptive gains (‖·‖_F mixes units: K_P entries are N m/rad on e and N m s/rad on ė, "
      "K_F entries N m/(rad s) on ∫e and N m/rad on ∫ė). Settle time: the time after which "
      "every entry stays within {} % of ‖K(T)‖_F of its final value (the run length when it "
      "never does):\n\n{}",
      fmt_sig(100 * kGainSettleBand), gains_table(runs));
  md += "\n### Numerics\n\n" + numerics_table(runs);
  std::string loose, sensitive;
  for (const PaperRun& r : paper.runs) {
    if (!usable(r) || !(r.result.convergence_error > 1e-6)) continue;
    const double c = r.result.convergence_error, s = r.result.sensitivity_error;
    std::string& l = (s >= 0.1 * c) ? sensitive : loose;
    l += fmt::format("{}{} ({} rad{})", l.empty() ? "" : ", ", r.id, fmt_sig(c, 2),
                     s >= 0.0 ? ", sensitivity " + fmt_sig(s, 2) + " rad" : "");
  }
  if (!loose.empty())
    md += fmt::format(
        "\n**Numerical accuracy.** These runs changed by more than 1e-6 rad when every tolerance "
        "was made 100x tighter, so their trajectories are not converged at the default tolerances "
        "and their metrics carry that uncertainty: {}.\n",
        loose);
  if (!sensitive.empty())
    md += fmt::format(
        "\n**Sensitive dynamics.** These runs changed by more than 1e-6 rad when every tolerance "
        "was made 100x tighter, and their tighter reruns changed by a similar amount when θ1(0) "
        "was moved by {} rad: {}. Their closed loop amplifies rounding-sized perturbations, so no "
        "tolerance makes the trajectory converge; each run is reproducible bit for bit from its "
        "inputs, but its curves and metrics are meaningful only to about that size, and a claim "
        "must not rest on smaller differences.\n",
        fmt_sig(paper.options.sensitivity_perturbation), sensitive);
  return md;
}

// simulation-metrics.csv: one row per run and joint, units in the header, eps0 spelled out.
std::string metrics_csv(const PaperReproduction& paper) {
  std::string s =
      "run,figure,controller,alpha,beta,gamma [s],eps [1/s],eps0 [1/s],joint,torque_limit [N m],"
      "iae [rad s],ise [rad^2 s],itae [rad s^2],max_abs_error [rad],max_sink_theta1 [rad],"
      "peak_commanded_torque [N m],saturated_time [s],saturated_fraction,switching_rate [1/s],"
      "torque_variation_rate [N m/s],control_effort [N^2 m^2 s],osp_guarantee\n";
  const auto g = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; };
  for (const PaperRun& r : paper.runs) {
    if (!usable(r)) continue;
    const Metrics& m = r.result.metrics;
    const FilterParameters& f = r.controller.filters;
    const bool pid = r.controller.kind == ControllerKind::kPid;
    for (size_t j = 0; j < m.iae.size(); ++j)
      s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.id,
                       r.figure, to_string(r.controller.kind), pid ? "" : g(f.alpha),
                       pid ? "" : g(f.beta),
                       r.controller.kind == ControllerKind::kType2 ? g(f.gamma) : "",
                       pid ? "" : g(f.eps), pid ? "" : g(f.eps0), j + 1,
                       j < r.scenario.torque_limits.size() ? g(r.scenario.torque_limits[j]) : "",
                       g(m.iae[j]), g(m.ise[j]), g(m.itae[j]), g(m.max_abs_error[j]),
                       g(m.max_sink_theta1), g(m.peak_commanded_torque[j]), g(m.saturated_time[j]),
                       g(m.saturated_fraction[j]), g(m.switching_rate[j]),
                       g(m.torque_variation_rate[j]), g(m.control_effort[j]),
                       r.osp.checked ? (r.osp.osp() ? "yes" : "no") : "n/a");
  }
  return s;
}

using FigureSink = std::function<std::string(const std::string&, const std::string&)>;

// One run's section: description, filter verdict, figures (joints, error, torques or gains).
std::string run_text(const PaperRun& r, const FigureSink& figure) {
  std::string md = fmt::format("### {} — {}\n\n{}; scenario `{}`, {} s, torque limits {} N m "
                               "(joint 1 / joint 2).\n\n",
                               r.figure, r.id, r.description, r.scenario.name,
                               fmt_sig(r.scenario.duration), [&] {
                                 std::string l;
                                 for (double x : r.scenario.torque_limits)
                                   l += (l.empty() ? "" : " / ") + fmt_sig(x, 3);
                                 return l;
                               }());
  if (const std::string v = osp_sentence(r.osp); !v.empty()) md += v + "\n\n";
  if (!usable(r)) return md + fmt::format("This run failed: {}\n\n", r.error);
  const std::string title = r.figure + " " + r.id;
  const auto add = [&](const std::string& suffix, const std::string& svg, const char* alt) {
    const std::string link = figure(r.id + "-" + suffix, svg);
    if (!link.empty()) md += fmt::format("![{}]({})\n\n", alt, link);
  };
  add("joints", joints_figure(r.result, title), "joints");
  add("error", tracking_error_figure(r.result, title), "tracking error");
  if (r.id.rfind("fig9", 0) == 0) {
    add("kf", gains_figure(r.result, 1, title), "K_F");
    add("kf-integrator", gains_figure(r.result, 2, title), "integrator part of K_F");
    add("kp", gains_figure(r.result, 0, title), "K_P");
  } else {
    add("torques", torques_figure(r.result, r.scenario.torque_limits, title), "torques");
  }
  return md;
}

std::string runs_text(const PaperReproduction& paper, const FigureSink& figure) {
  std::string md = "\n## Runs and figures\n\nEvery figure shows the whole run beside a zoom on "
                   "its first 4 s; joint 1 is blue, joint 2 red; r is dashed, θ̄ dotted, θ "
                   "solid.\n\n";
  for (const PaperRun& r : paper.runs) md += run_text(r, figure);
  md += "### Fig. 9 — ε = ε₀ = 0 against 0.1 on one log scale\n\n";
  for (const char* type : {"type1", "type2"}) {
    const PaperRun* z = paper.find(fmt::format("fig9-{}-eps0", type));
    const PaperRun* e = paper.find(fmt::format("fig9-{}-eps01", type));
    if (z == nullptr || e == nullptr || !usable(*z) || !usable(*e)) continue;
    const std::string link =
        figure(fmt::format("fig9-{}-overlay", type),
               windup_overlay_figure(z->result, e->result,
                                     fmt::format("Fig. 9 {}", type[4] == '1' ? "type 1" : "type 2")));
    md += fmt::format("![Fig. 9 {} overlay]({})\n\n", type, link);
  }
  return md;
}

}  // namespace

std::vector<ReportFile> paper_simulation_report_files(const PaperReproduction& paper,
                                                      const std::string& md_path,
                                                      const std::string& command) {
  const std::string dir = dir_of(md_path), stem = stem_of(md_path);
  std::vector<ReportFile> files;
  const FigureSink figure = [&](const std::string& name, const std::string& svg) {
    if (svg.empty()) return std::string();
    const std::string p = dir + "/figures/" + stem + "-" + name + ".svg";
    files.push_back({p, svg});
    return relative_link(md_path, p);
  };
  std::string md = "# Paper reproduction: simulations of section IV-E (Figs. 5–9)\n\n";
  md += fmt::format("Regenerate with (from the repository root):\n\n```\n{}\n```\n\n", command);
  md += setup_text(paper) + pid_text(paper) + filters_text(paper) + verdicts_text(paper) +
        mrac_knowledge_text();
  const PaperRun* shown = most_switching(paper);
  SwitchingWindow w;
  std::string link;
  if (shown != nullptr) {
    w = busiest_switching_window(shown->result, 0, 0.1);
    link = figure(shown->id + "-actuator",
                  actuator_figure(shown->result, 0, shown->scenario.torque_limits[0], w,
                                  shown->figure + " " + shown->id));
  }
  md += actuators_text(paper, link, shown, w);
  md += metrics_text(paper);
  const std::string csv_path = dir + "/" + stem + "-metrics.csv";
  files.push_back({csv_path, metrics_csv(paper)});
  md += fmt::format("\nThe same metrics, one row per run and joint: [{0}]({0}).\n",
                    relative_link(md_path, csv_path));
  md += runs_text(paper, figure);
  md += provenance_footer(command);
  files.push_back({md_path, md});
  return files;
}

}  // namespace ermcsi
