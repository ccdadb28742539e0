#include "simulation_tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ermcsi/report/markdown.h"
#include "ermcsi/studies/paper_claims.h"

namespace ermcsi {
namespace {

size_t joints(const std::vector<TableRun>& runs) {
  size_t m = 0;
  for (const TableRun& r : runs) m = std::max(m, r.result->metrics.iae.size());
  return m;
}

// "name joint 1 (unit)", "name joint 2 (unit)", …
void per_joint(std::vector<std::string>* header, const std::string& name, const std::string& unit,
               size_t m) {
  for (size_t j = 0; j < m; ++j)
    header->push_back(fmt::format("{} joint {} ({})", name, j + 1, unit));
}

void cells(std::vector<std::string>* row, const std::vector<double>& v, size_t m, int digits = 4) {
  for (size_t j = 0; j < m; ++j) row->push_back(j < v.size() ? fmt_sig(v[j], digits) : "n/a");
}

}  // namespace

std::string tracking_table(const std::vector<TableRun>& runs) {
  const size_t m = joints(runs);
  std::vector<std::string> header{"run"};
  per_joint(&header, "IAE", "rad s", m);
  per_joint(&header, "ISE", "rad² s", m);
  per_joint(&header, "ITAE", "rad s²", m);
  std::vector<std::vector<std::string>> rows;
  for (const TableRun& r : runs) {
    const Metrics& x = r.result->metrics;
    std::vector<std::string> row{r.name};
    cells(&row, x.iae, m);
    cells(&row, x.ise, m);
    cells(&row, x.itae, m);
    rows.push_back(std::move(row));
  }
  return markdown_table(header, rows);
}

std::string reference_iae_table(const std::vector<TableRun>& runs) {
  const size_t m = joints(runs);
  std::vector<std::string> header{"run", "t_s of θ̄ (s)"};
  per_joint(&header, "IAE of r − θ", "rad s", m);
  std::vector<std::vector<std::string>> rows;
  for (const TableRun& r : runs) {
    std::vector<std::string> row{r.name, r.settling_time > 0 ? fmt_sig(r.settling_time, 3) : "–"};
    std::vector<double> iae;
    for (size_t j = 0; j < m; ++j) iae.push_back(iae_against_reference(*r.result, static_cast<int>(j)));
    cells(&row, iae, m);
    rows.push_back(std::move(row));
  }
  return markdown_table(header, rows);
}

std::string error_effort_table(const std::vector<TableRun>& runs) {
  const size_t m = joints(runs);
  std::vector<std::string> header{"run"};
  per_joint(&header, "max |θ̄ − θ|", "rad", m);
  header.push_back("θ1 sink while r1 = 0 (rad)");
  per_joint(&header, "effort ∫sat(u)² dt", "N² m² s", m);
  std::vector<std::vector<std::string>> rows;
  for (const TableRun& r : runs) {
    const Metrics& x = r.result->metrics;
    std::vector<std::string> row{r.name};
    cells(&row, x.max_abs_error, m);
    row.push_back(fmt_sig(x.max_sink_theta1, 3));
    cells(&row, x.control_effort, m);
    rows.push_back(std::move(row));
  }
  return markdown_table(header, rows);
}

std::string actuator_table(const std::vector<TableRun>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const TableRun& r : runs) {
    const Metrics& x = r.result->metrics;
    for (size_t j = 0; j < x.iae.size(); ++j) {
      const auto at = [&](const std::vector<double>& v, int digits = 3) {
        return j < v.size() ? fmt_sig(v[j], digits) : std::string("n/a");
      };
      const double fraction = j < x.saturated_fraction.size() ? x.saturated_fraction[j] : 0.0;
      rows.push_back({j == 0 ? r.name : "", fmt::format("{}", j + 1),
                      j < r.limits.size() ? fmt_sig(r.limits[j], 3) : "n/a",
                      at(x.peak_commanded_torque), at(x.saturated_time),
                      fmt_sig(100.0 * fraction, 3), at(x.switching_rate),
                      at(x.torque_variation_rate),
                      j < x.switching_rate.size() && j < x.saturated_time.size()
                          ? fmt::format("{:.0f}", x.switching_rate[j] * x.saturated_time[j])
                          : "n/a"});
    }
  }
  return markdown_table({"run", "joint", "limit u_L (N m)", "peak commanded |u_cmd| (N m)",
                         "time saturated (s)", "time saturated (% of run)",
                         "switching rate (1/s saturated)", "torque variation ∑|Δsat(u)|/T (N m/s)",
                         "limit-to-limit switches"},
                        rows);
}

std::string gains_table(const std::vector<TableRun>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const TableRun& r : runs) {
    const Metrics& x = r.result->metrics;
    if (!x.has_gains) continue;
    const bool recorded = !r.result->trajectory.kf.empty();
    rows.push_back({r.name, fmt_sig(x.kp_norm_final, 3), fmt_sig(x.kf_norm_final, 3),
                    fmt_sig(x.kf_integrator_norm_final, 3), fmt_sig(x.kf_norm_slope_last_third, 3),
                    recorded ? fmt_sig(gain_settle_time(*r.result, 0), 3) : "n/a",
                    recorded ? fmt_sig(gain_settle_time(*r.result, 1), 3) : "n/a",
                    recorded ? fmt_sig(gain_settle_time(*r.result, 2), 3) : "n/a"});
  }
  if (rows.empty()) return "";
  std::string md = markdown_table(
      {"run", "‖K_P(T)‖_F", "‖K_F(T)‖_F", "‖integrator part of K_F(T)‖_F",
       "‖K_F‖_F slope over the last third (per s)", "K_P settle time (s)", "K_F settle time (s)",
       "K_F integrator part settle time (s)"},
      rows);
  // MRAC's two gains share the columns but are eq. (3)'s, not Er-MCSI's K_P and K_F.
  for (const TableRun& r : runs)
    if (r.result->metrics.has_gains && r.result->controller == to_string(ControllerKind::kMrac))
      return md + "\nFor MRAC the K_P columns hold eq. (3)'s K − δK (on x) and the K_F columns "
                  "K_r + δK_r (on r, entries N m/rad); its integrator part is δK_r's.\n";
  return md;
}

std::string numerics_table(const std::vector<TableRun>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const TableRun& r : runs) {
    const SimulationResult& x = *r.result;
    rows.push_back({r.name,
                    x.convergence_error >= 0.0 ? fmt_sig(x.convergence_error, 2) : "not checked",
                    x.sensitivity_error >= 0.0 ? fmt_sig(x.sensitivity_error, 2) : "not checked",
                    fmt::format("{}", x.solver.steps), fmt::format("{:.2f}", x.solver.wall_seconds)});
  }
  return markdown_table({"run", "convergence error (rad)", "sensitivity error (rad)",
                         "solver steps", "wall time (s)"},
                        rows);
}

std::string osp_sentence(const RunOspVerdict& v) {
  if (!v.checked) return v.error.empty() ? "" : "Filter verdict not available: " + v.error + ".";
  const FilterParameters& p = v.parameters;
  std::string s = fmt::format(
      "Filter verdict at this run's α {}, β {}, ε {}, ε₀ {}{} (exact, verify library): G_P {} "
      "(ρ* = {}), K_F path (1/(q+ε₀))G_F {} (ρ* = {})",
      fmt_sig(p.alpha, 3), fmt_sig(p.beta, 3), fmt_sig(p.eps, 3), fmt_sig(p.eps0, 3),
      v.type == FilterType::kType2
          ? fmt::format(", γ {} s, τ {}", fmt_sig(p.gamma, 3), fmt_sig(p.tau, 3))
          : std::string(),
      v.gp_osp ? "OSP" : "**not OSP**", rho_star_text(v.gp_index, 3),
      v.kf_osp ? "OSP" : "**not OSP**", rho_star_text(v.kf_index, 3));
  for (const auto& [lo, hi] : v.gp_negative_bands)
    s += fmt::format("; Re G_P(jω) < 0 for ω in ({}, {}) rad/s", fmt_sig(lo, 3),
                     std::isfinite(hi) ? fmt_sig(hi, 3) : "∞");
  s += v.osp() ? ". The Proposition's conditions hold: the paper's stability guarantee applies."
               : ". **The Proposition's conditions fail: this run has no stability guarantee "
                 "from the paper**; what it shows is an observation, not a consequence of the "
                 "proof.";
  return s;
}

}  // namespace ermcsi
