// ermcsi.tune: run_tuning on the default problem (tune stage). Deliberately thin: the entry point
// and a few result fields, so that the tuner's internals can change underneath.
#include <pybind11/stl.h>

#include "bindings.h"
#include "ermcsi/tune/tuning_run.h"

namespace ermcsi::python {
namespace {

py::dict tuned_dict(const TunedController& t) {
  py::dict parameters;
  const OptimizationResult& o = t.optimization;
  for (std::size_t k = 0; k < o.names.size() && k < o.best_x.size(); ++k)
    parameters[py::str(o.names[k])] = o.best_x[k];
  py::dict d;
  d["controller"] = to_string(t.kind);
  d["parameters"] = parameters;
  d["paper_cost"] = t.paper_cost;
  d["tuned_cost"] = t.tuned_cost;
  d["found_feasible"] = o.found_feasible;
  d["evaluations"] = o.evaluations;
  return d;
}

py::dict tune_py(long max_evals, const std::string& controller, py::object window,
                 bool pid_baseline, bool validation, int threads, unsigned long seed) {
  const ControllerKind kind = value_or_throw(parse_controller_kind(controller, "controller"));
  TuningProblem problem = TuningProblem::paper_default(kind);
  if (!window.is_none()) {
    const double w = cast_arg<double>(window, "window", "a number of seconds");
    for (TuningScenario& s : problem.scenarios) s.duration = w;  // validated by run_tuning
  }
  TuningRunOptions options;
  options.optimizer.max_evals = max_evals;
  options.optimizer.threads = threads;
  options.optimizer.seed = seed;
  options.pid_baseline = pid_baseline;
  if (!validation) {
    options.validation.clear();
    options.step_scenarios.clear();
  }
  Expected<TuningRunResult> result = [&] {
    py::gil_scoped_release release;
    return run_tuning(problem, options);
  }();
  const TuningRunResult r = value_or_throw(std::move(result));
  py::dict d = tuned_dict(r.main);
  d["pid"] = r.pid ? py::object(tuned_dict(*r.pid)) : py::object(py::none());
  d["partial"] = r.partial;
  d["warnings"] = r.warnings;
  d["wall_seconds"] = r.wall_seconds;
  d["report"] = r.BriefReport();
  return d;
}

}  // namespace

void bind_tune(py::module_& m) {
  m.def("tune", &tune_py, py::kw_only(), py::arg("max_evals") = 300,
        py::arg("controller") = "type1", py::arg("window") = py::none(),
        py::arg("pid_baseline") = true, py::arg("validation") = true, py::arg("threads") = 1,
        py::arg("seed") = 1,
        R"(Tune the controller on the default problem (`ermcsi-tune run` without a config).

max_evals: objective evaluations of the optimizer; controller: type1 (default) | type2 | pid |
...; window: simulated seconds of each tuning scenario (default 4 s); pid_baseline: also tune
the PID baseline; validation: run the held-out validation and step-response scenarios; threads,
seed: as the optimizer's. Returns a dict: controller, parameters (tuned value by name),
paper_cost and tuned_cost (J on the tuning set), found_feasible, evaluations, pid (the same for
the tuned PID, or None), partial, warnings, wall_seconds, report (the text summary).)");
}

}  // namespace ermcsi::python
