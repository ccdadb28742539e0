#include "tuning_report_sections.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "ermcsi/report/markdown.h"

namespace ermcsi {

std::string cost_text(double c) { return std::isfinite(c) ? fmt_sig(c, 5) : "failed"; }

namespace {

// A tuned quantity counts as a regression when it is worse than the paper's by more than this
// (relative): differences below it are at the level of the simulations' own accuracy.
constexpr double kRegression = 1e-3;

std::string pipe_free(std::string s) {
  for (char& c : s)
    if (c == '|') c = '/';
  return s;
}

double sum_iae(const Metrics& m) {
  double s = 0;
  for (double v : m.iae) s += v;
  return s;
}

std::string percent(double now, double before) {
  if (!(before > 0) || !std::isfinite(now)) return "n/a";
  return fmt::format("{:+.2f} %", 100.0 * (now / before - 1.0));
}

/// "**worse**" when `now` exceeds `before` by more than kRegression (lower is better).
std::string mark(double now, double before) {
  return now > before * (1 + kRegression) + 1e-12 ? " **worse**" : "";
}

// In prose: "type 1", "type 2", "PID" (to_string's "type1" stays in file names and JSON).
std::string kind_name(ControllerKind k) {
  switch (k) {
    case ControllerKind::kPid: return "PID";
    case ControllerKind::kType1: return "type 1";
    case ControllerKind::kType2: return "type 2";
    default: return to_string(k);
  }
}

/// What the start point is called: the paper's parameters, or (PID) our hand-picked gains.
std::string start_name(const TunedController& tc) {
  return tc.kind == ControllerKind::kPid ? "start gains" : "paper";
}

/// "−2.33 %", or for a start point that fails badly (J > 10: e.g. gains that let the arm fall
/// over) a statement of that instead of a meaningless percentage.
std::string change_text(double tuned, double start) {
  if (start > 10.0) return fmt::format("the start point fails badly, J = {}", fmt_sig(start, 4));
  return percent(tuned, start);
}

/// Mean Σ IAE over the variants of each tuning scenario, for two outcome lists of one task set.
struct ScenarioSums {
  std::string scenario;
  double paper = 0, tuned = 0;
  bool ok = true;
};
std::vector<ScenarioSums> scenario_sums(const std::vector<VariantOutcome>& paper,
                                        const std::vector<VariantOutcome>& tuned) {
  std::vector<ScenarioSums> out;
  std::map<std::string, int> count;
  for (std::size_t i = 0; i < tuned.size() && i < paper.size(); ++i) {
    const std::string& s = tuned[i].scenario;
    auto it = std::find_if(out.begin(), out.end(), [&](const ScenarioSums& x) { return x.scenario == s; });
    if (it == out.end()) {
      out.push_back({s});
      it = out.end() - 1;
    }
    if (!paper[i].ok || !tuned[i].ok) {
      it->ok = false;
      continue;
    }
    it->paper += sum_iae(paper[i].metrics);
    it->tuned += sum_iae(tuned[i].metrics);
    ++count[s];
  }
  for (auto& s : out)
    if (count[s.scenario] > 0) {
      s.paper /= count[s.scenario];
      s.tuned /= count[s.scenario];
    }
  return out;
}

/// Held-out mean variant cost of column `c` (NaN when a run failed) and how many variants the
/// column is worse / better than the paper's column 0 on.
struct HeldOut {
  double mean = 0;
  int worse = 0, better = 0, rows = 0;
  bool failed = false;
};
HeldOut held_out(const TuningRunResult& run, std::size_t c) {
  HeldOut h;
  for (const auto& r : run.validation) {
    if (c >= r.outcomes.size()) continue;
    const VariantOutcome& o = r.outcomes[c];
    const VariantOutcome& p = r.outcomes[0];
    if (!o.ok || !std::isfinite(o.cost)) {
      h.failed = true;
      continue;
    }
    h.mean += o.cost;
    ++h.rows;
    if (p.ok && o.cost > p.cost * (1 + kRegression)) ++h.worse;
    if (p.ok && o.cost < p.cost * (1 - kRegression)) ++h.better;
  }
  if (h.rows) h.mean /= h.rows;
  return h;
}

std::string requirements_verdict(const TunedController& tc) {
  int checks = 0, violated = 0;
  const RequirementCheck* tightest = nullptr;
  std::string where;
  for (const auto& o : tc.tuned_outcomes)
    for (const auto& c : o.checks) {
      ++checks;
      if (!c.met()) ++violated;
      if (!tightest || c.margin < tightest->margin) {
        tightest = &c;
        where = o.scenario + " [" + o.variant + "]";
      }
    }
  if (checks == 0) return "No requirement applies.";
  if (violated)
    return fmt::format("**{} of {} requirement checks are violated** (see Requirements).", violated,
                       checks);
  return fmt::format("**Every requirement is met** on every tuning variant ({} checks; the "
                     "tightest: {} on {}, margin {}).",
                     checks, tightest->requirement, where, fmt_sig(tightest->margin, 3));
}

/// "[a, b]", or "within one step" when J leaves the band at the first step both ways.
std::string range_text(const ParameterProfile& p) {
  if (p.range_lower == p.range_upper) return "J leaves the band within one step";
  return fmt::format("[{}, {}]", fmt_sig(p.range_lower, 4), fmt_sig(p.range_upper, 4));
}

std::string parameter_table(const TunedController& tc) {
  const OptimizationResult& o = tc.optimization;
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < o.names.size(); ++i) {
    const auto& ps = tc.parameters[i];
    std::string range = "not profiled", rec = "";
    for (const auto& p : tc.profiles)
      if (p.name == o.names[i]) {
        range = range_text(p) + (p.undetermined ? " **not determined**" : " determined");
        rec = fmt_sig(p.recommended, 4);
      }
    std::string tuned = fmt_sig(o.best_x[i], 6);
    if (o.best_x[i] <= ps.lower || o.best_x[i] >= ps.upper) tuned += " **at a bound**";
    rows.push_back({o.names[i], fmt_sig(o.start_x[i], 6), tuned, range, rec,
                    fmt::format("[{}, {}] {}", fmt_sig(ps.lower, 3), fmt_sig(ps.upper, 3),
                                to_string(ps.scale))});
  }
  return markdown_table({"parameter", start_name(tc), "tuned", "range of J within the band",
                         "recommended", "bounds, scale"},
                        rows);
}

std::string sums_sentence(const TunedController& tc) {
  std::string s;
  for (const auto& x : scenario_sums(tc.paper_outcomes, tc.tuned_outcomes)) {
    if (!s.empty()) s += "; ";
    s += x.ok ? fmt::format("{} {} → {} rad s ({}{})", x.scenario, fmt_sig(x.paper, 4),
                            fmt_sig(x.tuned, 4), percent(x.tuned, x.paper), mark(x.tuned, x.paper))
              : x.scenario + " failed";
  }
  return s;
}

std::string held_out_sentence(const TuningRunResult& run, std::size_t col,
                              const TunedController& tc) {
  if (run.validation.empty() || col >= run.validation_labels.size()) return "";
  const HeldOut p = held_out(run, 0), t = held_out(run, col);
  if (t.failed || p.failed)
    return "**The tuned parameters are not validated: some held-out simulations failed** (see "
           "Held-out validation); treat the tuned values as provisional.\n";
  // Mean c per held-out scenario, and the scenarios where the tuned parameters lose.
  std::vector<std::pair<std::string, std::pair<double, int>>> per;
  for (const auto& r : run.validation) {
    auto it = std::find_if(per.begin(), per.end(), [&](const auto& x) { return x.first == r.scenario; });
    if (it == per.end()) {
      per.push_back({r.scenario, {0.0, 0}});
      it = per.end() - 1;
    }
    it->second.first += r.outcomes[col].cost;
    ++it->second.second;
  }
  std::string list, worse;
  for (const auto& [name, acc] : per) {
    const double c = acc.first / acc.second;
    list += fmt::format("{}{} {}", list.empty() ? "" : ", ", name, cost_text(c));
    if (c > 1 + kRegression) worse += (worse.empty() ? "" : ", ") + name;
  }
  std::string s = fmt::format(
      "On the {} held-out runs (full length; payloads and noise seeds the tuning set does not "
      "contain), {}'s mean variant cost is {} ({} against {}'s {}; c = 1 is the reference "
      "controller on the same run): better than {} on {}, worse on {}; per scenario {}.",
      t.rows, run.validation_labels[col], cost_text(t.mean), percent(t.mean, p.mean),
      run.validation_labels[0], cost_text(p.mean), run.validation_labels[0], t.better, t.worse,
      list);
  const bool tuning_better = tc.tuned_cost < tc.paper_cost * (1 - kRegression);
  const bool held_better = t.mean < p.mean * (1 - kRegression) && worse.empty();
  if (tuning_better && !held_better)
    s += fmt::format(" **The held-out runs do not confirm the tuning-set gain**{}.",
                     worse.empty() ? "" : ": the tuned parameters cost more than the reference (c > 1) on " + worse);
  else if (tuning_better)
    s += " The held-out runs confirm the tuning-set gain on every held-out scenario.";
  return s + "\n";
}

/// Where the gain comes from: the scenarios that improved and those that did not, and any
/// joint that is worse on every tuning variant.
std::string gain_sentence(const TunedController& tc) {
  std::string better, worse;
  for (const auto& x : scenario_sums(tc.paper_outcomes, tc.tuned_outcomes)) {
    if (!x.ok) continue;
    if (x.tuned < x.paper * (1 - kRegression)) better += (better.empty() ? "" : ", ") + x.scenario;
    if (x.tuned > x.paper * (1 + kRegression)) worse += (worse.empty() ? "" : ", ") + x.scenario;
  }
  std::string s;
  if (!better.empty() && !worse.empty())
    s = fmt::format("The gain comes from {} only; {} {} worse. ", better, worse,
                    worse.find(',') == std::string::npos ? "is" : "are");
  const std::size_t m = tc.tuned_outcomes.empty() ? 0 : tc.tuned_outcomes.front().metrics.iae.size();
  for (std::size_t j = 0; j < m; ++j) {
    double lo = INFINITY, hi = -INFINITY;
    bool all_worse = !tc.tuned_outcomes.empty();
    for (std::size_t i = 0; i < tc.tuned_outcomes.size() && i < tc.paper_outcomes.size(); ++i) {
      const auto& a = tc.paper_outcomes[i];
      const auto& b = tc.tuned_outcomes[i];
      if (!a.ok || !b.ok || !(b.metrics.iae[j] > a.metrics.iae[j] * (1 + kRegression))) {
        all_worse = false;
        break;
      }
      const double r = 100.0 * (b.metrics.iae[j] / a.metrics.iae[j] - 1.0);
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    if (all_worse)
      s += fmt::format("IAE θ{} is worse on every tuning variant (+{:.1f} % to +{:.1f} %); the cost "
                       "accepts it because θ{}'s error is small in rad s. ",
                       j + 1, lo, hi, j + 1);
  }
  return s;
}

}  // namespace

std::string tuning_title(const TuningRunResult& run) {
  std::string md = fmt::format("# Tuning {} parameters over simulated trajectories\n\n",
                               kind_name(run.main.kind));
  if (run.partial)
    md += "> **PARTIAL RESULT** (" + run.partial_reason +
          "): the optimiser was stopped early; the numbers below are the best found so far.\n\n";
  if (run.problem.waive_osp)
    md += "> **WARNING: the OSP condition was waived (`--waive-osp`).** The stability "
          "Proposition of section III-D does not cover these parameters.\n\n";
  return md + "Generated by `" + run.command + "`.\n\n";
}

std::string tuning_headline(const TuningRunResult& run) {
  const TunedController& tc = run.main;
  std::string md = "## Result\n\n";
  if (!tc.optimization.found_feasible)
    md += "**No candidate met every requirement**; the table shows the start point.\n\n";
  md += parameter_table(tc);
  md += fmt::format(
      "\nΣ IAE (the joints' model-following IAE added, in rad s, averaged over each scenario's "
      "variants), {} → tuned: {}. J, the mean over scenarios of the per-variant ratios tuned/paper "
      "(lower is better): {} {} → **tuned {} ({})**. {}{}\n\n",
      start_name(tc), sums_sentence(tc), start_name(tc), cost_text(tc.paper_cost),
      cost_text(tc.tuned_cost), change_text(tc.tuned_cost, tc.paper_cost), gain_sentence(tc),
      requirements_verdict(tc));
  md += held_out_sentence(run, 1, tc);
  if (run.pid) {
    const TunedController& p = *run.pid;
    if (!p.optimization.found_feasible)
      md += "\n**The PID baseline found no gains meeting the requirements** with the same budget.\n";
    else
      md += fmt::format(
          "\n**The PID baseline**, tuned with the same scenarios, requirements, budget and cost, "
          "scores J = {}: {} the tuned {} ({}). ",
          cost_text(p.tuned_cost),
          p.tuned_cost < tc.tuned_cost * (1 - kRegression)   ? "**better than**"
          : p.tuned_cost > tc.tuned_cost * (1 + kRegression) ? "worse than"
                                                              : "level with",
          kind_name(tc.kind), cost_text(tc.tuned_cost));
    if (p.optimization.found_feasible && run.validation_labels.size() > 2)
      md += held_out_sentence(run, 2, p);
  }
  if (!tc.skipped.empty()) {
    md += "\nSkipped for the time limit:";
    for (const auto& s : tc.skipped) md += " " + s + ";";
    md += "\n";
  }
  return md + "\n";
}

std::string tuning_requirements_section(const TuningRunResult& run) {
  if (run.problem.requirements.empty()) return "";
  std::string md = "## Requirements\n\n";
  md += "Constraints on every tuning variant: a candidate that violates one is infeasible and "
        "never chosen. Margin = bound − value (negative = violated). A \"reference\" bound is "
        "the value of the paper's " + kind_name(run.problem.reference_controller) +
        " parameters on the same variant, raised to the floor where that value is below it: one "
        "yardstick for every controller tuned here, the PID baseline included. Where the paper's "
        "parameters do not sink at all, the margin is the floor itself. The sink is θ1's (the "
        "joint gravity pulls down; Figs. 6–8).\n\n";
  const auto table = [&](const TunedController& t) {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t i = 0; i < t.tuned_outcomes.size(); ++i) {
      const VariantOutcome& o = t.tuned_outcomes[i];
      for (std::size_t k = 0; k < o.checks.size(); ++k) {
        const RequirementCheck& c = o.checks[k];
        std::string start = "";
        if (i < t.paper_outcomes.size() && k < t.paper_outcomes[i].checks.size())
          start = fmt_sig(t.paper_outcomes[i].checks[k].value, 4);
        else if (i < t.paper_outcomes.size() && !t.paper_outcomes[i].ok)
          start = "no value: the run did not complete";  // e.g. a start PID that falls over
        rows.push_back({pipe_free(c.requirement), o.scenario + " [" + o.variant + "]",
                        c.joint ? std::to_string(c.joint) : "", start, fmt_sig(c.value, 4),
                        fmt_sig(c.bound, 4), fmt_sig(c.margin, 3),
                        c.met() ? "met" : "**violated**"});
      }
    }
    return markdown_table({"requirement", "variant", "joint", start_name(t), "tuned", "bound",
                           "margin", "verdict"},
                          rows);
  };
  md += "### " + kind_name(run.main.kind) + "\n\n" + table(run.main) + "\n";
  if (run.pid) md += "### PID baseline\n\n" + table(*run.pid) + "\n";
  return md;
}

std::string tuning_per_joint_section(const TuningRunResult& run) {
  const TunedController& tc = run.main;
  if (tc.tuned_outcomes.empty()) return "";
  std::string md = "## Per scenario and joint on the tuning set\n\n";
  const bool pid = run.pid && run.pid->tuned_outcomes.size() == tc.tuned_outcomes.size();
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < tc.tuned_outcomes.size() && i < tc.paper_outcomes.size(); ++i) {
    const VariantOutcome& a = tc.paper_outcomes[i];
    const VariantOutcome& b = tc.tuned_outcomes[i];
    const std::string where = b.scenario + " [" + b.variant + "]";
    if (!a.ok || !b.ok) {
      rows.push_back({where, "", "failed", "", "", ""});
      continue;
    }
    const auto row = [&](const std::string& q, double pa, double tu, double pi) {
      rows.push_back({where, q, fmt_sig(pa, 4), fmt_sig(tu, 4), percent(tu, pa) + mark(tu, pa),
                      pid ? fmt_sig(pi, 4) : ""});
    };
    const VariantOutcome* p = pid ? &run.pid->tuned_outcomes[i] : nullptr;
    const bool pok = p && p->ok;
    for (std::size_t j = 0; j < b.metrics.iae.size(); ++j)
      row(fmt::format("IAE θ{} (rad s)", j + 1), a.metrics.iae[j], b.metrics.iae[j],
          pok ? p->metrics.iae[j] : NAN);
    row("Σ IAE (rad s)", sum_iae(a.metrics), sum_iae(b.metrics), pok ? sum_iae(p->metrics) : NAN);
    rows.push_back({where, "sink θ1 (rad)", fmt_sig(a.metrics.max_sink_theta1, 4),
                    fmt_sig(b.metrics.max_sink_theta1, 4),
                    b.metrics.max_sink_theta1 > a.metrics.max_sink_theta1 + 1e-6 ? "**deeper**"
                                                                                 : "no deeper",
                    pok ? fmt_sig(p->metrics.max_sink_theta1, 4) : ""});
  }
  md += markdown_table({"variant", "quantity", start_name(tc), "tuned", "change", "tuned PID"}, rows);
  return md + "\n\"worse\" marks a tuned value more than 0.1 % above the paper's.\n\n";
}

std::string tuning_validation_section(const TuningRunResult& run) {
  if (run.validation.empty()) return "";
  std::string md =
      "## Held-out validation (full-length scenarios, unseen noise seeds and payloads)\n\n";
  std::vector<std::string> header = {"scenario", "variant"};
  for (const auto& l : run.validation_labels) {
    header.push_back(l + " Σ IAE (rad s)");
    header.push_back(l + " sink θ1 (rad)");
    header.push_back(l + " c");
  }
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : run.validation) {
    std::vector<std::string> cells = {r.scenario, r.variant};
    const VariantOutcome& p = r.outcomes[0];
    for (std::size_t c = 0; c < r.outcomes.size(); ++c) {
      const auto& oc = r.outcomes[c];
      if (!oc.ok) {
        cells.insert(cells.end(), {"failed: " + pipe_free(oc.failure), "", ""});
        continue;
      }
      const bool cmp = c > 0 && p.ok;
      cells.push_back(fmt_sig(sum_iae(oc.metrics), 4) +
                      (cmp ? mark(sum_iae(oc.metrics), sum_iae(p.metrics)) : ""));
      cells.push_back(fmt_sig(oc.metrics.max_sink_theta1, 3) +
                      (cmp && oc.metrics.max_sink_theta1 > p.metrics.max_sink_theta1 + 1e-6
                           ? " **deeper**" : ""));
      cells.push_back(fmt_sig(oc.cost, 4));
    }
    rows.push_back(cells);
  }
  std::vector<std::string> mrow = {"**mean c**", ""};
  for (std::size_t c = 0; c < run.validation_labels.size(); ++c) {
    const HeldOut h = held_out(run, c);
    mrow.insert(mrow.end(), {"", "", "**" + (h.failed ? std::string("failed") : cost_text(h.mean)) + "**"});
  }
  rows.push_back(mrow);
  md += markdown_table(header, rows);
  return md + "\nc is the variant cost normalised by the paper's " +
         kind_name(run.problem.reference_controller) +
         " parameters on that variant (1 = as good as the paper); \"worse\"/\"deeper\" compare "
         "with the paper column.\n\n";
}

std::string tuning_profiles_section(const TuningRunResult& run) {
  const TunedController& tc = run.main;
  if (tc.profiles.empty()) return "";
  std::string md = "## How well the cost determines each parameter\n\n";
  md += fmt::format(
      "A profile walks each parameter from the tuned value in steps of {} of its (log or linear) "
      "range, the others fixed, until J rises more than {} % above the tuned J = {} or a "
      "requirement fails. The range is where J stayed in that band; a parameter whose range "
      "spans three steps or more is **not determined** by this cost (one step either side is the "
      "profile's resolution): any value in the range serves as well, and the recommendation says "
      "which one to take and why. The profiles move one parameter at a time, so they do not show "
      "how parameters trade against each other.\n\n",
      fmt_sig(run.options.profile_step, 2), fmt_sig(100 * run.options.profile_tolerance, 2),
      cost_text(tc.tuned_cost));
  std::vector<std::vector<std::string>> rows;
  for (const ParameterProfile& p : tc.profiles) {
    std::string pts;
    for (const auto& pt : p.points) {
      if (!pts.empty()) pts += ", ";
      pts += fmt_sig(pt.value, 3) + ": " +
             (std::isfinite(pt.cost) ? percent(pt.cost, tc.tuned_cost) : std::string("—")) +
             (pt.feasible || !std::isfinite(pt.cost) ? "" : " (violates)");
    }
    rows.push_back({p.name, fmt_sig(p.tuned, 4) + (p.tuned_at_bound ? " **at a bound**" : ""),
                    range_text(p),
                    p.undetermined ? "**not determined**" : "determined", pts,
                    fmt_sig(p.recommended, 4) + ": " + pipe_free(p.recommendation)});
  }
  md += markdown_table({"parameter", "tuned", "range", "verdict", "profile (value: J change)",
                        "recommended, why"},
                       rows);
  if (!tc.recommended_x.empty())
    md += fmt::format(
        "\nAll recommended values together: J = {} ({} vs the tuned J), requirements {} on the "
        "tuning set (not run on the held-out set). {}\n",
        cost_text(tc.recommended_cost), percent(tc.recommended_cost, tc.tuned_cost),
        tc.recommended_feasible ? "met" : "**violated**",
        tc.recommended_feasible &&
                tc.recommended_cost <= tc.tuned_cost * (1 + run.options.profile_tolerance)
            ? "They are a sound choice with more room on the undetermined parameters."
            : "Together they leave the band, so **take the tuned values** (the parameters interact).");
  return md + "\n";
}

std::string tuning_problem_section(const TuningRunResult& run) {
  const TunedController& tc = run.main;
  const ControllerSpec& b = tc.paper_spec;
  std::string md = "## Problem\n\n";
  std::string fixed;
  const auto add = [&](const char* name, const char* shown, double v) {
    const auto& names = tc.optimization.names;
    if (std::find(names.begin(), names.end(), name) != names.end()) return;
    fixed += fmt::format("{}{} = {}", fixed.empty() ? "" : ", ", shown, fmt_sig(v));
  };
  if (tc.kind != ControllerKind::kPid) {
    add("alpha", "α", b.filters.alpha);
    add("beta", "β", b.filters.beta);
    add("eps", "ε", b.filters.eps);
    add("eps0", "ε₀", b.filters.eps0);
    if (tc.kind == ControllerKind::kType2) {
      add("gamma", "γ", b.filters.gamma);
      add("tau", "τ", b.filters.tau);
    }
    add("d", "d", b.d);
  }
  md += fmt::format("Controller **{}**{}.{}\n\n", kind_name(tc.kind),
                    fixed.empty() ? "" : "; the parameters not tuned stay at the paper's: " + fixed,
                    tc.kind == ControllerKind::kPid
                        ? " The start gains are ours: the paper gives no PID gains."
                        : "");
  std::vector<std::vector<std::string>> srow;
  for (const auto& s : run.problem.scenarios) {
    std::string vars;
    for (const auto& v : s.variants) vars += (vars.empty() ? "" : "; ") + v.name;
    srow.push_back({s.scenario, s.duration ? fmt_sig(*s.duration) + " s" : "full length",
                    vars.empty() ? "nominal" : vars, to_string(s.aggregation), fmt_sig(s.weight)});
  }
  md += markdown_table({"scenario", "window", "variants", "over variants", "weight"}, srow);
  const auto& w = run.problem.weights;
  std::string weights = "1 for every joint";
  if (!w.joint_weights.empty()) {
    weights.clear();
    for (double v : w.joint_weights) weights += (weights.empty() ? "" : ", ") + fmt_sig(v);
  }
  const std::string iae =
      w.iae_form == IaeForm::kSum
          ? fmt::format("Σᵢ wᵢ IAEᵢ / Σᵢ wᵢ IAEᵢʳᵉᶠ (w = {})", weights)
          : std::string("(1/m) Σᵢ IAEᵢ/IAEᵢʳᵉᶠ (mean of per-joint ratios)");
  md += fmt::format(
      "\nCost of one variant: c = {}·{} + {}·sink/max(sinkʳᵉᶠ, {} rad) + {}·|K_F slope|/max(|slopeʳᵉᶠ|, "
      "{}) + {}·Σ effort/Σ effortʳᵉᶠ, where ʳᵉᶠ is the same variant simulated with the paper's {} "
      "parameters. A scenario aggregates its variants, J is the weighted mean over scenarios. IAE "
      "is of the model-following error θ̄ − θ (true angles), over the whole run. The sink is the "
      "largest −θ1 while r1 = 0 (how far the arm falls below the horizontal; Figs. 6–8). The "
      "scenarios are the paper's (section IV-E): paper-normal 30/11 N m limits, paper-strict "
      "20/7.3 N m, paper-strict-slow the same with t_s = 0.35 s, paper-noise paper-normal with "
      "velocity noise (σ 2/3 rad/s, held 10 ms); the arm's own payload is 1 kg.\n\n",
      fmt_sig(w.iae), iae, fmt_sig(w.sink), fmt_sig(w.sink_floor), fmt_sig(w.windup),
      fmt_sig(w.windup_floor), fmt_sig(w.effort), kind_name(run.problem.reference_controller));
  md += fmt::format(
      "Stability conditions, checked on every candidate *before* it is simulated: d > 0.5 "
      "(Q ≻ 0), ε, ε₀ > 0, and the exact OSP check (`ermcsi-verify filter`) of G_P and "
      "(1/(q+ε₀))G_F (eqs. (18)–(19)){}. Simulations: CVODE at rtol {}, at most {} times the "
      "integrator steps the reference needed on the same variant (more = infeasible, \"too "
      "slow\"); residuals for the Ceres refinement: θ̄ − θ every {} s, scaled by the reference "
      "ISE.\n\n",
      run.problem.waive_osp ? " — **G_P condition waived**" : "", fmt_sig(run.problem.sim.rtol),
      fmt_sig(run.problem.max_steps_factor), fmt_sig(run.problem.residual_interval));
  return md;
}

namespace {
Plot cost_plot(const TunedController& tc, const std::string& title) {
  Plot p;
  p.title = title;
  p.width = 820;  // the legend names every stage; the data keep their width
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
  // A log axis only when the costs span a decade; headroom so no point sits on the frame.
  double lo = INFINITY, hi = -INFINITY;
  for (double v : all.y) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (std::isfinite(lo) && hi > lo) {
    p.log_y = hi / lo > 10.0;
    const double pad = p.log_y ? 0.0 : 0.08 * (hi - lo);
    p.y_min = p.log_y ? lo / 1.2 : lo - pad;
    p.y_max = p.log_y ? hi * 1.2 : hi + pad;
  } else if (std::isfinite(lo)) {
    p.y_min = lo * 0.9;
    p.y_max = lo * 1.1;
  } else {  // no finite cost at all: the row of failed calls alone
    p.y_min = 0.9;
    p.y_max = 1.1;
  }
  // Calls without a finite cost (rejected by the stability check, diverged, too slow or
  // infeasible; the start point too, when it fails) have no place on the cost axis: they get a
  // row of their own above the data, so the axis starts at call 0 and every call is shown.
  PlotSeries failed{"no finite cost (above the line)", {}, {}, "#7f7f7f", false, false, true};
  for (const auto& t : tc.optimization.trace)
    if (!std::isfinite(t.cost)) failed.x.push_back(static_cast<double>(t.index));
  if (!failed.x.empty() && p.y_min && p.y_max) {
    const double top = *p.y_max;
    const double row = p.log_y ? top * std::pow(*p.y_max / *p.y_min, 0.08)
                               : top + 0.08 * (*p.y_max - *p.y_min);
    p.y_max = p.log_y ? row * std::pow(*p.y_max / *p.y_min, 0.06)
                      : row + 0.06 * (*p.y_max - *p.y_min);
    failed.y.assign(failed.x.size(), row);
    p.hlines.push_back(top);
  }
  p.series = {all, best};
  if (!failed.y.empty()) p.series.push_back(failed);
  if (!tc.optimization.trace.empty()) {
    p.x_min = -0.5;
    p.x_max = static_cast<double>(tc.optimization.trace.back().index) + 0.5;
  }
  // Each stage's calls shaded and named in the legend (outside the data).
  long at = 0;
  for (const auto& s : tc.optimization.stages) {
    if (s.evaluations <= 0) continue;
    const char* color = s.name == "global" ? "#2ca02c"
                        : s.name == "local" ? "#ff7f0e"
                        : s.name == "refine" ? "#9467bd"
                                             : "#7f7f7f";
    p.xbands.push_back({static_cast<double>(at) - 0.5, static_cast<double>(at + s.evaluations) - 0.5,
                        color,
                        s.evaluations == 1 ? fmt::format("{}: call {}", s.name, at)
                                           : fmt::format("{}: calls {}–{}", s.name, at,
                                                         at + s.evaluations - 1),
                        0.10});
    at += s.evaluations;
  }
  return p;
}

std::string stage_table(const TunedController& t) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& s : t.optimization.stages) {
    std::string extra;
    if (s.name == "refine" && s.ssq_before > 0)
      extra = fmt::format(" (½‖r‖² {} → {})", fmt_sig(s.ssq_before, 4), fmt_sig(s.ssq_after, 4));
    rows.push_back({s.name, s.algorithm, fmt::format("{}/{}", s.evaluations, s.budget),
                    std::isfinite(s.cost_before) ? cost_text(s.cost_before) : "none",
                    cost_text(s.cost_after), s.improved() ? "yes" : "no",
                    pipe_free(s.stop_reason) + extra, fmt_sig(s.wall_seconds, 3)});
  }
  std::string out = markdown_table({"stage", "algorithm", "calls/budget", "best before",
                                    "best after", "improved", "stop", "wall (s)"},
                                   rows);
  const auto& op = t.optimization;
  return out + fmt::format(
                   "\n{} objective calls: {} simulated, {} cache hits, {} replayed from a "
                   "checkpoint, **{} rejected** by the stability pre-check, **{} infeasible** "
                   "(diverged, too slow or violating a requirement); {:.1f} s (wall time on a "
                   "shared machine).\n\n",
                   op.evaluations, op.computed, op.cache_hits, op.replayed, op.rejected,
                   op.infeasible, op.wall_seconds);
}
}  // namespace

std::string tuning_optimizer_section(const TuningRunResult& run, const FigureSink& figure) {
  const OptimizerOptions& oo = run.options.optimizer;
  std::string md = "## Optimiser\n\n";
  md += fmt::format(
      "Global `{}` → local `{}` → Ceres refinement `{}` in the unit box (log scale for α, β, γ, "
      "ε; linear for d, τ). Budget {} objective calls (global {} %, local {} %, rest to the "
      "refinement), time limit {} for the whole run, seed {} (`nlopt::srand` before every stage), "
      "{} thread(s), local xtol {}, local initial step {}, refinement relative step {}. "
      "Requirements are an extreme barrier: an infeasible candidate is never the best, and NLopt "
      "sees it above every feasible cost seen, more so the larger the violation.\n\n",
      to_string(oo.global), to_string(oo.local), to_string(oo.refine), oo.max_evals,
      fmt_sig(100 * oo.global_fraction, 3), fmt_sig(100 * oo.local_fraction, 3),
      oo.max_time > 0 ? fmt_sig(oo.max_time) + " s" : std::string("none"), oo.seed, oo.threads,
      fmt_sig(oo.local_xtol), fmt_sig(oo.local_initial_step), fmt_sig(oo.refine_step));
  const std::string kind = to_string(run.main.kind);
  md += "### " + kind_name(run.main.kind) + "\n\n" + stage_table(run.main);
  md += "![cost over evaluations](" +
        figure("cost-" + kind, cost_plot(run.main, "Cost over objective calls, " + kind)) + ")\n\n";
  if (run.pid) {
    md += "### PID baseline\n\n" + stage_table(*run.pid);
    md += "![cost over evaluations](" +
          figure("cost-pid", cost_plot(*run.pid, "Cost over objective calls, PID")) + ")\n\n";
  }
  return md;
}

namespace {

// min and max of y over the samples with t <= t_end (NaN-free; {inf, -inf} when none).
std::pair<double, double> range_until(const std::vector<double>& t, const std::vector<double>& y,
                                      double t_end) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 0; k < t.size() && k < y.size() && t[k] <= t_end; ++k)
    if (std::isfinite(y[k])) {
      lo = std::min(lo, y[k]);
      hi = std::max(hi, y[k]);
    }
  return {lo, hi};
}

// The y range of a step plot follows r, θ̄ and the tuned runs; the start point (traces[0], the
// paper's parameters or the hand-picked PID) is drawn but clipped, with its extent in its legend
// entry, when it leaves that range by more than half of it (a diverging start would otherwise
// flatten the runs the plot is about).
void fit_to_tuned(const StepResponse& sr, std::size_t joint, double t_show, Plot* p) {
  double lo = INFINITY, hi = -INFINITY;
  const auto widen = [&](const std::vector<double>& t, const std::vector<double>& y) {
    const auto [a, b] = range_until(t, y, t_show);
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  };
  const StepTrace& first = sr.traces.front();
  widen(first.t, first.r[joint]);
  widen(first.t, first.theta_bar[joint]);
  for (std::size_t c = 1; c < sr.traces.size(); ++c)
    if (!sr.traces[c].theta.empty()) widen(sr.traces[c].t, sr.traces[c].theta[joint]);
  if (first.theta.empty() || !(hi > lo)) return;
  const auto [s_lo, s_hi] = range_until(first.t, first.theta[joint], t_show);
  const double span = hi - lo;
  if (s_lo >= lo - 0.5 * span && s_hi <= hi + 0.5 * span) return;
  p->y_min = lo - 0.1 * span;
  p->y_max = hi + 0.1 * span;
  // The start trace is the first θ series, after r and θ̄ (pushed as it is not empty).
  p->series[2].label += fmt::format(", clipped ({}…{} rad)", fmt_sig(s_lo, 3), fmt_sig(s_hi, 3));
}

}  // namespace

std::string tuning_steps_section(const TuningRunResult& run, const FigureSink& figure) {
  if (run.steps.empty()) return "";
  std::string md = "## Step responses of the tuned controller\n\n";
  const double t_show = 6.0;
  for (const auto& sr : run.steps) {
    if (sr.traces.empty() || sr.traces.front().theta.empty()) continue;
    const int m = static_cast<int>(sr.traces.front().theta.size());
    for (int i = 0; i < m; ++i) {
      const std::size_t I = static_cast<std::size_t>(i);
      Plot p;
      p.title = fmt::format("{}: joint {} (first {} s)", sr.scenario, i + 1, fmt_sig(t_show));
      p.x_label = "t (s)";
      p.y_label = fmt::format("θ{} (rad)", i + 1);
      p.x_min = 0.0;
      p.x_max = t_show;
      const StepTrace& first = sr.traces.front();
      p.series.push_back({"r", first.t, first.r[I], "#7f7f7f", true, true, false});
      p.series.push_back({"θ̄ (reference model)", first.t, first.theta_bar[I], "#000000", true, false, false});
      const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c"};
      for (std::size_t c = 0; c < sr.traces.size(); ++c) {
        if (sr.traces[c].theta.empty()) continue;
        p.series.push_back({sr.traces[c].label, sr.traces[c].t, sr.traces[c].theta[I],
                            colors[c % 3], false, false, false});
      }
      p.hlines = {0.0};
      fit_to_tuned(sr, I, t_show, &p);
      md += "![" + p.title + "](" +
            figure(fmt::format("step-{}-joint{}", sr.scenario, i + 1), p) + ")\n\n";
    }
  }
  return md;
}

std::string tuning_stability_section(const TuningRunResult& run) {
  const TunedController& tc = run.main;
  std::string md = "## Stability conditions of the tuned parameters\n\n";
  md += fmt::format("Pre-check verdict of the tuned {}: **{}** — {}.\n\n", kind_name(tc.kind),
                    tc.tuned_stability.ok
                        ? (tc.tuned_stability.waived ? "passes with waiver" : "passes")
                        : "FAILS",
                    tc.tuned_stability.reason);
  if (!tc.gp_verdict && !tc.kf_verdict) return md;
  std::vector<std::vector<std::string>> rows;
  for (const auto* v : {tc.gp_verdict ? &*tc.gp_verdict : nullptr,
                        tc.kf_verdict ? &*tc.kf_verdict : nullptr}) {
    if (!v) continue;
    const double rho = v->output_index.value;
    rows.push_back({markdown_symbols(v->filter.name), v->stable ? "yes" : "no",
                    v->osp ? "**yes**" : "**no**",
                    rho_star_text(rho, 6),
                    fmt_sig(v->input_index.value, 6), pipe_free(v->reason)});
  }
  return md + markdown_table({"filter", "stable", "OSP", "ρ*", "ν*", "reason"}, rows) + "\n";
}

std::string tuning_reproducibility_section(const TuningRunResult& run) {
  const OptimizerOptions& oo = run.options.optimizer;
  std::string md = "## Reproducibility\n\n";
  md += fmt::format(
      "- seed: {}\n- threads: {} (the result does not depend on it: the same bits at 1 and 2 "
      "threads, tested)\n- versions: {}\n"
      "- wall time: {:.1f} s (tuning {:.1f} s{})\n- command: `{}`\n",
      oo.seed, oo.threads, run.versions, run.wall_seconds, run.main.optimization.wall_seconds,
      run.pid ? fmt::format(", PID baseline {:.1f} s{}", run.pid->optimization.wall_seconds, oo.threads > 1 ? ", at the same time" : "")
              : std::string(),
      run.command);
  if (!run.warnings.empty()) {
    md += "\n## Warnings\n\n";
    for (const auto& wn : run.warnings) md += "- " + wn + "\n";
  }
  return md;
}

}  // namespace ermcsi
