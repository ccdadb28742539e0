// ermcsi.lyap and ermcsi.synthesize (design stage, eqs. 14, 15, 20).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "ermcsi/config/design_config.h"
#include "ermcsi/design/compensator.h"
#include "ermcsi/design/lyapunov.h"
#include "ermcsi/report/design_report.h"

namespace ermcsi::python {
namespace {

py::object lyap(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, int refinement_steps,
                bool full_output) {
  LyapunovOptions options;
  options.refinement_steps = refinement_steps;
  check(options.Validate());
  const LyapunovSolution s = value_or_throw(solve_lyapunov(A, Q, options));
  if (!full_output) return py::cast(s.P);
  py::dict info;
  info["residual"] = s.residual;
  info["relative_residual"] = s.relative_residual;
  info["symmetry_error"] = s.symmetry_error;
  info["sep"] = s.sep;
  info["condition"] = s.condition;
  info["condition_method"] = s.condition_method;
  info["refinement_steps"] = s.refinement_steps;
  return py::make_tuple(s.P, info);
}

// The keyword arguments as one override layer (the same rules and messages as the CLI flags and
// the TOML [design] table), field names as the Python keywords.
DesignOverrides keyword_layer(py::object dof, py::object order, py::object settling_time,
                              py::object wn, py::object zeta, py::object coeffs, py::object d,
                              py::object condition_warning) {
  DesignOverrides layer;
  if (!dof.is_none()) layer.dof = cast_arg<int>(dof, "dof", "an integer");
  if (!order.is_none()) layer.order = cast_arg<int>(order, "order", "an integer");
  layer.settling_time = number_list(settling_time, "settling_time");
  layer.wn = number_list(wn, "wn");
  layer.zeta = number_list(zeta, "zeta");
  layer.coeffs = number_list(coeffs, "coeffs");
  layer.d = number_list(d, "d");
  if (!condition_warning.is_none())
    layer.condition_warning = cast_arg<double>(condition_warning, "condition_warning", "a number");
  return layer;
}

// abar / q given as arrays (not as the file names the layer reads).
void apply_matrices(const DesignOverrides& layer, const py::object& abar, const py::object& q,
                    DesignOptions* options) {
  if (!abar.is_none() && !py::isinstance<py::str>(abar)) {
    if (layer.settling_time || layer.wn || layer.coeffs || layer.zeta)
      throw py::value_error("abar: a full Ā matrix replaces settling_time / wn / zeta / coeffs; "
                            "give only one");
    options->model.abar = cast_arg<Eigen::MatrixXd>(abar, "abar", "a 2-D array of numbers");
    options->model.joints.clear();
  }
  if (!q.is_none() && !py::isinstance<py::str>(q)) {
    options->q = QChoice::kExplicit;
    options->q_matrix = cast_arg<Eigen::MatrixXd>(q, "q", "'paper', 'identity', a file or a 2-D array");
  }
}

py::dict synthesize_py(py::object dof, py::object order, py::object settling_time, py::object wn,
                       py::object zeta, py::object coeffs, py::object abar, py::object q,
                       py::object d, py::object condition_warning) {
  DesignOptions options = DesignOptions::paper();
  DesignOverrides layer =
      keyword_layer(dof, order, settling_time, wn, zeta, coeffs, d, condition_warning);
  // Strings are file names (a text matrix file or FILE.mat:VARIABLE) or, for q, a choice word.
  if (py::isinstance<py::str>(abar)) layer.abar_path = abar.cast<std::string>();
  if (py::isinstance<py::str>(q)) layer.q = q.cast<std::string>();
  check(apply_design_overrides(layer, &options));
  apply_matrices(layer, abar, q, &options);
  Expected<DesignResult> result = [&] {
    py::gil_scoped_release release;
    return synthesize(options);
  }();
  const DesignResult r = value_or_throw(std::move(result));
  py::dict out = to_python(design_result_json(r));
  out["Abar"] = r.model.Abar;
  out["Bbar"] = r.model.Bbar;
  out["B_E"] = r.model.B_E;
  out["Q"] = r.Q;
  out["P"] = r.P;
  out["C_E"] = r.C_E;
  out["report"] = r.FullReport();
  return out;
}

}  // namespace

void bind_design(py::module_& m) {
  m.def("lyap", &lyap, py::arg("A"), py::arg("Q"), py::kw_only(), py::arg("refinement_steps") = 1,
        py::arg("full_output") = false,
        R"(Solve Aᵀ P + P A = −Q for P (eq. 14; MATLAB's lyap(A', Q)).

A: n x n with λ_i + λ_j ≠ 0 (any Hurwitz A); Q: n x n symmetric. Returns P (numpy array), or
(P, info) with full_output=True; info holds residual, relative_residual, symmetry_error, sep,
condition, condition_method, refinement_steps. ValueError for invalid input, RuntimeError for a
(numerically) singular equation.)");
  m.def("synthesize", &synthesize_py, py::kw_only(), py::arg("dof") = py::none(),
        py::arg("order") = py::none(), py::arg("settling_time") = py::none(),
        py::arg("wn") = py::none(), py::arg("zeta") = py::none(), py::arg("coeffs") = py::none(),
        py::arg("abar") = py::none(), py::arg("q") = py::none(), py::arg("d") = py::none(),
        py::arg("condition_warning") = py::none(),
        R"(Synthesize C_E (eqs. 14, 15, 20) as `ermcsi-design synthesize` does.

Keywords as the CLI flags: dof (m), order (n), settling_time [s] / wn [rad/s] / zeta (one value
or one per joint), coeffs (descending powers, leading 1: [1, 2, 100] is s² + 2s + 100), abar
(an mn x mn array, a matrix file or 'FILE.mat:VAR'), q ('paper', 'identity', an array or a file),
d (> 0.5, q='paper' only), condition_warning. Defaults reproduce the paper. Returns a dict: the
fields of `--json` with Abar, Bbar, B_E, Q, P, C_E as numpy arrays, plus 'report' (the text
summary). A design whose checks fail is returned (spr / all_checks_passed False), not raised.)");
}

}  // namespace ermcsi::python
