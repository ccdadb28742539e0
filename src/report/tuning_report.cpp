#include "ermcsi/report/tuning_report.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ermcsi/report/svg_plot.h"
#include "ermcsi/report/json_values.h"
#include "tuning_report_sections.h"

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
  j["peak_applied_torque"] = arr(m.peak_applied_torque);
  j["max_abs_error"] = arr(m.max_abs_error);
  json checks = json::array();
  for (const auto& c : o.checks)
    checks.push_back({{"requirement", c.requirement},
                      {"joint", c.joint},
                      {"value", json_number(c.value)},
                      {"bound", json_number(c.bound)},
                      {"margin", json_number(c.margin)},
                      {"met", c.met()}});
  j["requirements"] = checks;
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
  json profiles = json::array();
  for (const ParameterProfile& pr : tc.profiles) {
    json pts = json::array();
    for (const auto& pt : pr.points)
      pts.push_back({{"value", json_number(pt.value)},
                     {"cost", json_number(pt.cost)},
                     {"feasible", pt.feasible}});
    profiles.push_back({{"name", pr.name},
                        {"tuned", json_number(pr.tuned)},
                        {"tuned_at_bound", pr.tuned_at_bound},
                        {"range", {json_number(pr.range_lower), json_number(pr.range_upper)}},
                        {"undetermined", pr.undetermined},
                        {"recommended", json_number(pr.recommended)},
                        {"points", pts}});
  }
  j["profiles"] = profiles;
  if (!tc.recommended_x.empty()) {
    j["recommended_cost"] = json_number(tc.recommended_cost);
    j["recommended_feasible"] = tc.recommended_feasible;
  }
  j["feasible"] = o.found_feasible;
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
  const FigureSink figure = [&](const std::string& name, const Plot& plot) {
    const std::string path = (dir / "figures" / (stem + "-" + name + ".svg")).string();
    files.push_back({path, render_svg(plot)});
    return relative_link(markdown_path, path);
  };
  std::string md = tuning_title(run);
  md += tuning_headline(run);
  md += tuning_requirements_section(run);
  md += tuning_per_joint_section(run);
  md += tuning_validation_section(run);
  md += tuning_profiles_section(run);
  md += tuning_problem_section(run);
  md += tuning_optimizer_section(run, figure);
  md += tuning_steps_section(run, figure);
  md += tuning_stability_section(run);
  md += tuning_reproducibility_section(run);
  md += provenance_footer(run.command);
  files.push_back({markdown_path, md});
  return files;
}

}  // namespace ermcsi
