#include "ermcsi/report/mat_export.h"

#include <fmt/format.h>

namespace ermcsi {

Expected<std::vector<MatVariable>> simulation_mat_variables(const SimulationResult& r) {
  const Trajectory& tr = r.trajectory;
  const std::vector<TrajectoryColumn> cols = trajectory_columns(tr);
  const auto n = static_cast<Eigen::Index>(tr.t.size());
  if (n == 0) return invalid_input("trajectory: not recorded (no samples)");
  const std::size_t nkf = static_cast<std::size_t>(tr.kf_rows) * tr.kf_cols;
  if (nkf > 0 && tr.kf.size() != tr.t.size())
    return numerical_failure(fmt::format("trajectory: K_F recorded for {} of {} samples",
                                         tr.kf.size(), tr.t.size()));
  Eigen::MatrixXd table(n, static_cast<Eigen::Index>(cols.size()));
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index c = 0;
    table(k, c++) = tr.t[k];
    for (const auto* v : {&tr.r, &tr.theta_bar, &tr.theta, &tr.dtheta, &tr.u_cmd, &tr.u})
      for (Eigen::Index j = 0; j < (*v)[k].size(); ++j) table(k, c++) = (*v)[k](j);
    if (nkf > 0)
      for (Eigen::Index i = 0; i < tr.kf[k].size(); ++i) table(k, c++) = tr.kf[k](i);
  }
  std::vector<std::string> names, units;
  for (const TrajectoryColumn& col : cols) {
    names.push_back(col.name);
    units.push_back(col.unit);
  }
  return std::vector<MatVariable>{{"trajectory", std::move(table)},
                                  {"columns", std::move(names)},
                                  {"units", std::move(units)}};
}

std::vector<MatVariable> design_mat_variables(const DesignResult& d) {
  return {{"Abar", d.model.Abar}, {"Bbar", d.model.Bbar}, {"B_E", d.model.B_E},
          {"Q", d.Q},             {"P", d.P},             {"C_E", d.C_E}};
}

}  // namespace ermcsi
