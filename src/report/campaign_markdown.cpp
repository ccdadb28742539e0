// The Markdown report of a campaign: settings, outcomes, a statistics table per controller,
// requirement-violation probabilities, paired differences, and a histogram and an ECDF per metric
// with every controller overlaid (svg_plot.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ermcsi/report/campaign_report.h"
#include "ermcsi/report/markdown.h"
#include "ermcsi/report/svg_plot.h"
#include "ermcsi/sim/step_info.h"

namespace ermcsi {

namespace {

// The sorted values of a metric over controller k's completed samples; none when the metric does
// not apply to the controller (the gain metrics of PID).
std::vector<double> completed_values(const CampaignSpec& spec, const CampaignResult& r, int k,
                                     int metric) {
  std::vector<double> x;
  if (!sample_metric_applies(metric, spec.controllers[k].nominal)) return x;
  for (const SampleRecord& s : r.records)
    if (s.controller == k && s.termination == Termination::kCompleted) x.push_back(s.metrics[metric]);
  std::sort(x.begin(), x.end());
  return x;
}

// A metric's unit as the reports write it ("rad² s"); the dimensionless ones say what they are.
std::string unit_text(int metric) {
  const std::string& name = sample_metric_names()[metric];
  if (name == "saturated_fraction") return "fraction of the run";
  if (name == "kf_norm_max") return "‖K_F‖_F, entries N m/(rad s) and N m/rad";
  if (name == "kf_norm_slope") return "‖K_F‖_F per s";
  return markdown_symbols(sample_metric_units()[metric]);
}

// "iae (rad s)": the name as --require spells it, with its unit.
std::string axis_label(int metric) {
  const std::string unit = unit_text(metric);
  return unit.empty() ? sample_metric_names()[metric]
                      : fmt::format("{} ({})", sample_metric_names()[metric], unit);
}

std::string axis_label(const std::string& metric) {
  const int i = sample_metric_index(metric);
  return i < 0 ? metric : axis_label(i);
}

// " rad s" after a requirement's threshold; nothing for the dimensionless metrics.
std::string threshold_unit(const std::string& metric) {
  const int i = sample_metric_index(metric);
  const std::string u = i < 0 ? "" : markdown_symbols(sample_metric_units()[i]);
  return u.empty() ? u : " " + u;
}

// The shortest and longest window between reference steps of the nominal scenario, s (both 0
// when it has no steps). Every sample shares the reference, so these are every sample's windows.
std::pair<double, double> step_windows(const ClosedLoopSpec& nominal) {
  const Scenario& sc = nominal.scenario;
  double lo = INFINITY, hi = 0.0;
  for (size_t i = 0; i < sc.reference.joints.size(); ++i) {
    const double y0 = i < sc.initial_theta.size() ? sc.initial_theta[i] : 0.0;
    for (const StepSpec& st : reference_steps(sc.reference.joints[i], y0, sc.duration)) {
      lo = std::min(lo, st.end_time - st.start_time);
      hi = std::max(hi, st.end_time - st.start_time);
    }
  }
  return std::isfinite(lo) ? std::make_pair(lo, hi) : std::make_pair(0.0, 0.0);
}

// Samples whose rise or settling time is pinned at a step window (sample_metric_names(): a step
// that never rises or settles counts as its whole window), said in words, not left as a number
// that reads like a time. A value equal to the longest window can only be an unsettled step of
// that window; one between the shortest and the longest window is either.
std::string pinned_step_note(const CampaignSpec& spec, const CampaignResult& r, int k) {
  const auto [w_lo, w_hi] = step_windows(spec.controllers[k].nominal);
  if (!(w_lo > 0.0)) return "";
  const StepInfoOptions o;
  std::string md;
  for (const char* name : {"rise_time", "settling_time"}) {
    const int i = sample_metric_index(name);
    const auto x = completed_values(spec, r, k, i);
    const auto at_least = [&](double w) {
      return std::count_if(x.begin(), x.end(), [&](double v) { return v >= w * (1 - 1e-9); });
    };
    const long longest = at_least(w_hi), shorter = at_least(w_lo) - longest;
    if (longest == 0 && shorter == 0) continue;
    const std::string what =
        i == sample_metric_index("rise_time")
            ? fmt::format("never rises from {} % to {} % of it", fmt_sig(100 * o.rise_low, 3),
                          fmt_sig(100 * o.rise_high, 3))
            : fmt::format("never settles into the {} % band", fmt_sig(100 * o.settling_band, 3));
    md += fmt::format("- **{}**: ", name);
    if (longest > 0)
      md += fmt::format("{} of {} completed samples have a step that {} before the next "
                        "reference step; such a step counts as its whole window, so {} s here "
                        "means *not within {} s*, not a measured time.",
                        longest, x.size(), what, fmt_sig(w_hi, 4), fmt_sig(w_hi, 4));
    if (shorter > 0)
      md += fmt::format("{}{} {}{} a shorter step window ({} s to {} s): each has a step that "
                        "{} within its window, or one that takes that long.",
                        longest > 0 ? " " : "", shorter,
                        longest > 0 ? "more " : fmt::format("of {} completed samples ", x.size()),
                        shorter == 1 ? "reaches" : "reach", fmt_sig(w_lo, 4), fmt_sig(w_hi, 4),
                        what);
    md += "\n";
  }
  return md;
}

// When the worst overshoot is θ1's swing below 0 after its step down to r1 = 0, it is
// max_sink_theta1 in per cent of that step: say so instead of presenting it as a second finding.
std::string overshoot_note(const CampaignSpec& spec, const CampaignResult& r, int k) {
  const int o = sample_metric_index("overshoot"), s = sample_metric_index("max_sink_theta1");
  if (!sample_metric_applies(o, spec.controllers[k].nominal)) return "";
  double ratio = NAN;
  long n = 0;
  for (const SampleRecord& rec : r.records) {
    if (rec.controller != k || rec.termination != Termination::kCompleted) continue;
    const double ov = rec.metrics[o], sink = rec.metrics[s];
    if (!(sink > 0.0)) return "";
    const double q = ov / sink;
    if (std::isnan(ratio)) ratio = q;
    // 0.1 %: the sink comes from every solver step, the overshoot from the 1 ms trajectory.
    if (!(std::abs(q - ratio) <= 1e-3 * ratio)) return "";
    ++n;
  }
  if (n == 0 || !(ratio > 0.0)) return "";
  return fmt::format("- **overshoot** = max_sink_theta1 × {} %/rad (to 0.1 %) in all {} completed "
                     "samples: the worst overshoot is θ1's swing below 0 after its step down to "
                     "r1 = 0, a step of {} rad, which is the sink itself. The row repeats "
                     "max_sink_theta1 in per cent of that step and is no separate finding.\n",
                     fmt_sig(ratio, 4), n, fmt_sig(100.0 / ratio, 3));
}

bool heavy_tailed(double lo, double hi) { return lo > 0 && hi / lo > 50; }

// Smallest and largest completed value over every controller; *n = the largest sample count.
std::pair<double, double> pooled_range(const CampaignSpec& spec, const CampaignResult& r,
                                       int metric, size_t* n) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t k = 0; k < spec.controllers.size(); ++k) {
    const auto x = completed_values(spec, r, static_cast<int>(k), metric);
    if (x.empty()) continue;
    lo = std::min(lo, x.front());
    hi = std::max(hi, x.back());
    *n = std::max(*n, x.size());
  }
  return {lo, hi};
}

// Histogram with a common bin grid over the pooled samples, as staircases.
Plot histogram(const CampaignSpec& spec, const CampaignResult& r, int metric) {
  Plot p;
  p.title = "Histogram of " + sample_metric_names()[metric];
  p.x_label = axis_label(metric);
  p.y_label = "samples";
  size_t n = 0;
  auto [lo, hi] = pooled_range(spec, r, metric, &n);
  if (n == 0) return p;
  if (hi <= lo) hi = lo + (lo == 0 ? 1.0 : std::abs(lo) * 1e-6);
  // Heavy tails (a few samples far out) get logarithmic bins, or everything sits in one bin.
  p.log_x = heavy_tailed(lo, hi);
  const auto scale = [&](double v) { return p.log_x ? std::log(v) : v; };
  // Sturges' rule, but at least 2 sqrt(n) bins (Sturges is coarse for skewed samples), at most 40.
  const double nn = static_cast<double>(n);
  const int bins = std::min(40, static_cast<int>(std::max(std::ceil(std::log2(nn)) + 1,
                                                          std::ceil(2.0 * std::sqrt(nn)))));
  const double a = scale(lo), w = (scale(hi) - a) / bins;
  for (size_t k = 0; k < spec.controllers.size(); ++k) {
    const auto x = completed_values(spec, r, static_cast<int>(k), metric);
    if (x.empty()) continue;
    std::vector<double> count(bins, 0.0);
    for (double v : x) count[std::clamp(static_cast<int>((scale(v) - a) / w), 0, bins - 1)] += 1.0;
    PlotSeries s;
    s.label = spec.controllers[k].name;
    s.step = true;
    for (int b = 0; b <= bins; ++b) {
      s.x.push_back(p.log_x ? std::exp(a + b * w) : a + b * w);
      s.y.push_back(count[std::min(b, bins - 1)]);
    }
    p.series.push_back(std::move(s));
  }
  p.y_min = 0.0;
  return p;
}

Plot ecdf(const CampaignSpec& spec, const CampaignResult& r, int metric) {
  Plot p;
  p.title = "Empirical CDF of " + sample_metric_names()[metric];
  p.x_label = axis_label(metric);
  p.y_label = "fraction of samples <= x";
  p.y_min = 0.0;
  p.y_max = 1.0;
  size_t n = 0;
  const auto [lo, hi] = pooled_range(spec, r, metric, &n);
  p.log_x = n > 0 && heavy_tailed(lo, hi);
  for (size_t k = 0; k < spec.controllers.size(); ++k) {
    const auto x = completed_values(spec, r, static_cast<int>(k), metric);
    if (x.empty()) continue;
    PlotSeries s;
    s.label = spec.controllers[k].name;
    s.step = true;
    s.x.push_back(x.front());  // the staircase starts at 0
    s.y.push_back(0.0);
    for (size_t i = 0; i < x.size(); ++i) {
      s.x.push_back(x[i]);
      s.y.push_back(static_cast<double>(i + 1) / static_cast<double>(x.size()));
    }
    p.series.push_back(std::move(s));
  }
  for (const MetricThreshold& q : spec.requirements)
    if (sample_metric_index(q.metric) == metric) p.vlines.push_back(q.threshold);
  return p;
}

std::string interval_cell(const Interval& i) {
  return fmt::format("{} [{}, {}]", fmt_sig(i.value, 4), fmt_sig(i.lower, 4), fmt_sig(i.upper, 4));
}

std::string statistics_section(const CampaignSpec& spec, const CampaignResult& r) {
  std::string md;
  for (const ControllerResult& c : r.controllers) {
    md += fmt::format("### {}\n\n{} completed, {} diverged, {} too slow; P(failure) = {}\n\n", c.name,
                      c.completed, c.diverged, c.too_slow, interval_cell(c.failure_probability));
    std::vector<std::vector<std::string>> rows;
    for (const MetricResult& m : c.metrics) {
      const DistributionSummary& s = m.summary;
      if (s.n == 0) continue;
      rows.push_back({axis_label(m.metric), interval_cell(s.mean), fmt_sig(s.sd, 4), interval_cell(s.q05),
                      interval_cell(s.q50), interval_cell(s.q95),
                      fmt::format("{} (#{})", fmt_sig(m.worst_value, 4), m.worst_sample)});
    }
    md += markdown_table({"metric (unit)", "mean [95 % CI]", "sd", "5 % [CI]", "50 % [CI]",
                          "95 % [CI]", "worst (sample)"}, rows) + "\n";
    const int k = static_cast<int>(&c - r.controllers.data());
    if (const std::string notes = pinned_step_note(spec, r, k) + overshoot_note(spec, r, k);
        !notes.empty())
      md += notes + "\n";
    rows.clear();
    for (const RequirementResult& q : c.requirements)
      rows.push_back({fmt::format("{} <= {}{}", q.requirement.metric,
                                  fmt_sig(q.requirement.threshold), threshold_unit(q.requirement.metric)),
                      fmt::format("{} of {}", q.violations, q.n), interval_cell(q.probability)});
    if (!rows.empty())
      md += markdown_table({"requirement", "violated", "P(violated) [Wilson 95 %]"}, rows) + "\n";
  }
  return md;
}

std::string differences_section(const CampaignResult& r) {
  std::vector<std::vector<std::string>> rows;
  for (const PairedDifference& d : r.differences)
    if (d.n > 0)
      rows.push_back({fmt::format("{} − {}", d.controller, d.baseline), axis_label(d.metric),
                      std::to_string(d.n), interval_cell(d.mean_difference),
                      interval_cell(d.median_difference), interval_cell(d.probability_better)});
  if (rows.empty()) return "";
  return "## Paired differences (same samples)\n\n" +
         markdown_table({"pair", "metric", "pairs", "mean difference [CI]", "median difference [CI]",
                         "P(better) [Wilson]"}, rows) + "\n";
}

}  // namespace

std::vector<ReportFile> campaign_report_files(const CampaignSpec& spec, const CampaignResult& r,
                                              const std::string& path, const std::string& command) {
  const ClosedLoopSpec& nominal = spec.controllers.at(0).nominal;
  std::string md = fmt::format("# Robustness campaign: {} on {}\n\n", nominal.scenario.name,
                               nominal.robot.name());
  md += fmt::format("Regenerate with `{}`.\n\n", command);
  md += fmt::format("{} of {} samples ({} design, seed {}), {} s simulated each, {} controller(s) "
                    "on the same samples; wall time {:.0f} s on this machine.\n\n",
                    r.finished, r.samples, to_string(spec.sampling), spec.seed,
                    fmt_sig(nominal.scenario.duration), spec.controllers.size(), r.wall_seconds);
  md += "Uncertain quantities:\n\n";
  for (const Uncertainty& u : spec.uncertainties) md += "- " + u.describe() + "\n";
  md += "\nStatistics are over the completed samples; intervals are 95 % percentile-bootstrap "
        "(1000 resamples) for the mean and quantiles and Wilson score intervals for "
        "probabilities. A sample that did not complete violates every requirement.\n\n"
        "## Statistics per controller\n\n" + statistics_section(spec, r) + differences_section(r) +
        "## Distributions\n\n";
  std::vector<ReportFile> files;
  const std::filesystem::path base(path);
  const std::string stem = (base.parent_path() / "figures" / base.stem()).string();
  for (int i = 0; i < static_cast<int>(sample_metric_names().size()); ++i) {
    const auto x0 = completed_values(spec, r, 0, i);
    if (!sample_metric_applies(i, nominal) || x0.empty() || x0.front() == x0.back()) continue;
    for (const char* which : {"hist", "ecdf"}) {
      const std::string file = fmt::format("{}-{}-{}.svg", stem, sample_metric_names()[i], which);
      files.push_back({file, render_svg(which[0] == 'h' ? histogram(spec, r, i) : ecdf(spec, r, i))});
      md += fmt::format("![{} {}]({})\n", sample_metric_names()[i], which, relative_link(path, file));
    }
    md += "\n";
  }
  md += provenance_footer(command);
  files.push_back({path, md});
  return files;
}

}  // namespace ermcsi
