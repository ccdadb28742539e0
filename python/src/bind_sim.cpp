// ermcsi.simulate: one closed-loop run as `ermcsi-tune simulate` makes it (sim stage).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "ermcsi/config/scenario_config.h"
#include "ermcsi/report/mat_export.h"
#include "ermcsi/report/simulation_report.h"

namespace ermcsi::python {
namespace {

struct SimulateArgs {
  std::optional<std::string> controller, scenario, robot, config;
  std::optional<double> duration;
  std::optional<unsigned long long> seed;
};

// The same layers as the CLI: built-ins, the TOML file, then the arguments.
SimulationConfig build_config(const SimulateArgs& a) {
  SimulationConfig c;
  if (a.config) check(load_simulation_config(*a.config, &c));
  if (a.robot) check(set_robot(*a.robot, ChainOptions{}, false, &c));
  if (a.scenario)
    c.scenario = c.robot ? value_or_throw(builtin_robot_scenario(*a.scenario, *c.robot, "scenario"))
                         : value_or_throw(builtin_scenario(*a.scenario, "scenario"));
  if (a.controller)
    c.controller.kind = value_or_throw(parse_controller_kind(*a.controller, "controller"));
  if (a.duration) c.scenario.duration = *a.duration;
  if (a.seed) c.scenario.noise.seed = *a.seed;
  if (!c.robot) check(c.scenario.Validate());
  check(c.controller.filters.Validate());
  c.simulator.record_trajectory = true;
  check(c.simulator.Validate());
  return c;
}

Eigen::MatrixXd stack(const std::vector<Eigen::VectorXd>& rows, Eigen::Index cols) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), cols);
  for (std::size_t k = 0; k < rows.size(); ++k) m.row(static_cast<Eigen::Index>(k)) = rows[k];
  return m;
}

py::dict trajectory_dict(const Trajectory& tr) {
  const Eigen::Index m = tr.theta.empty() ? 0 : tr.theta[0].size();
  const std::vector<TrajectoryColumn> columns = trajectory_columns(tr);
  py::dict d, units;
  d["t"] = Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
      tr.t.data(), static_cast<Eigen::Index>(tr.t.size())));
  units["t"] = columns[0].unit;
  const std::pair<const char*, const std::vector<Eigen::VectorXd>*> signals[] = {
      {"r", &tr.r},           {"theta_bar", &tr.theta_bar}, {"theta", &tr.theta},
      {"dtheta", &tr.dtheta}, {"u_cmd", &tr.u_cmd},         {"u", &tr.u}};
  Eigen::Index column = 1;
  for (const auto& [name, rows] : signals) {
    d[name] = stack(*rows, m);
    units[name] = columns[static_cast<std::size_t>(column)].unit;
    column += m;
  }
  const Eigen::Index nkf = static_cast<Eigen::Index>(tr.kf_rows) * tr.kf_cols;
  d["kf"] = tr.kf.size() == tr.t.size() ? stack(tr.kf, nkf) : Eigen::MatrixXd(0, nkf);
  d["kf_shape"] = py::make_tuple(tr.kf_rows, tr.kf_cols);
  if (nkf > 0) units["kf"] = columns[static_cast<std::size_t>(column)].unit;
  d["units"] = units;
  return d;
}

py::tuple simulate_py(py::object controller, py::object scenario, py::object robot,
                      py::object config, py::object duration, py::object seed) {
  SimulateArgs a;
  if (!controller.is_none()) a.controller = cast_arg<std::string>(controller, "controller", "a name");
  if (!scenario.is_none()) a.scenario = cast_arg<std::string>(scenario, "scenario", "a name");
  if (!robot.is_none()) a.robot = cast_arg<std::string>(robot, "robot", "a URDF file path");
  if (!config.is_none()) a.config = cast_arg<std::string>(config, "config", "a TOML file path");
  if (!duration.is_none()) a.duration = cast_arg<double>(duration, "duration", "a number of seconds");
  if (!seed.is_none()) {
    if (cast_arg<long long>(seed, "seed", "an integer") < 0)
      throw py::value_error("seed: expected an integer >= 0");
    a.seed = cast_arg<unsigned long long>(seed, "seed", "an integer >= 0");
  }
  const SimulationConfig c = build_config(a);
  const ClosedLoopSpec spec = value_or_throw(closed_loop_spec(c));
  Expected<SimulationResult> result = [&] {
    py::gil_scoped_release release;
    return simulate(spec, c.simulator);
  }();
  const SimulationResult r = value_or_throw(std::move(result));
  check(r.outcome());
  const nlohmann::json j = simulation_json(r);
  py::dict metrics = to_python(j["metrics"]);
  metrics["solver"] = to_python(j["solver"]);
  return py::make_tuple(trajectory_dict(r.trajectory), metrics);
}

}  // namespace

void bind_sim(py::module_& m) {
  m.def("simulate", &simulate_py, py::kw_only(), py::arg("controller") = py::none(),
        py::arg("scenario") = py::none(), py::arg("robot") = py::none(),
        py::arg("config") = py::none(), py::arg("duration") = py::none(),
        py::arg("seed") = py::none(),
        R"(Simulate the closed loop once, as `ermcsi-tune simulate` does; returns (trajectory, metrics).

controller: type2 (default) | type1 | ermcsi | mcs | mrac | pid | off (mrac: eq. (3), [controller.mrac]
in config). scenario: paper-normal (default) |
paper-strict | paper-strict-slow | paper-noise | paper-windup, or with robot (a URDF path):
point-to-point (default) | point-to-point-noise | hold. config: a TOML file as --config, applied
first. duration [s] and seed override the scenario's.
trajectory: dict of numpy arrays sampled every 1 ms: t (N,), r, theta_bar, theta [rad], dtheta
[rad/s], u_cmd, u [N m] (N, m), kf (N, rows*cols, row-major) with kf_shape, and units (signal
name -> unit). metrics: the `--json` metrics (per joint lists) plus 'solver' (step counts, wall
time). A run that diverges or hits a limit raises RuntimeError with the reason.)");
}

}  // namespace ermcsi::python
