// The trajectory CSV of `simulate --csv`: the output path of every recorded run, so it is written
// for speed. A 20 s run at 1 ms is 20,001 rows × 21 columns (420,000 numbers); formatting each
// with fmt::format("{:.17g}") into a temporary string cost 60 % of the solve. Here every number
// goes through fmt's compiled shortest round-trip formatter (Dragonbox) straight into one buffer
// sized for the worst case up front: no allocation per row or value, one string for one write.
#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>

#include "ermcsi/report/simulation_report.h"

namespace ermcsi {
namespace {

// The longest shortest-round-trip double, "-2.2250738585072014e-308", is 24 characters; with
// its separator a value never needs more than this.
constexpr std::size_t kMaxValueChars = 25;

}  // namespace

std::string simulation_csv(const SimulationResult& r, int stride) {
  const Trajectory& tr = r.trajectory;
  const int m = tr.theta.empty() ? 0 : static_cast<int>(tr.theta[0].size());
  std::string s;
  for (const TrajectoryColumn& c : simulation_columns(r))
    fmt::format_to(std::back_inserter(s), "{}{} [{}]", s.empty() ? "" : ",", c.name, c.unit);
  s += '\n';
  const std::size_t step = stride < 1 ? 1 : static_cast<std::size_t>(stride);
  const std::size_t rows = tr.t.empty() ? 0 : (tr.t.size() - 1) / step + 1;
  std::size_t kf = 0;  // gain entries per row (the same in every row of a run)
  for (const Eigen::VectorXd& g : tr.kf) kf = std::max(kf, static_cast<std::size_t>(g.size()));
  const std::size_t cols = 1 + 6 * static_cast<std::size_t>(m) + kf;
  const std::size_t header = s.size();
  s.resize(header + rows * cols * kMaxValueChars);
  char* p = s.data() + header;
  for (std::size_t k = 0; k < tr.t.size(); k += step) {
    p = fmt::format_to(p, FMT_COMPILE("{}"), tr.t[k]);
    for (const auto* v : {&tr.r, &tr.theta_bar, &tr.theta, &tr.dtheta, &tr.u_cmd, &tr.u}) {
      const double* x = (*v)[k].data();
      for (int j = 0; j < m; ++j) p = fmt::format_to(p, FMT_COMPILE(",{}"), x[j]);
    }
    if (k < tr.kf.size())
      for (const double g : tr.kf[k]) p = fmt::format_to(p, FMT_COMPILE(",{}"), g);
    *p++ = '\n';
  }
  s.resize(static_cast<std::size_t>(p - s.data()));
  return s;
}

}  // namespace ermcsi
