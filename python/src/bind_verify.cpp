// ermcsi.passivity_index and ermcsi.check_filter (verify stage: OSP of a SISO filter, the
// condition of the Proposition of section III-D on eqs. 18-19).
#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "ermcsi/verify/passivity.h"

namespace ermcsi::python {
namespace {

FilterVerdict run_check(const std::vector<double>& num, const std::vector<double>& den,
                        const std::optional<std::pair<double, double>>& band,
                        const std::string& name) {
  TransferFunction g = value_or_throw(make_transfer_function(num, den, name, "num/den"));
  FilterCheckOptions options;
  options.band = band;
  check(options.Validate());
  return value_or_throw(check_filter(g, options));
}

py::dict index_dict(const IndexResult& r) {
  py::dict d;
  d["value"] = r.value;
  d["frequency"] = r.frequency;
  d["boundary"] = r.boundary;
  return d;
}

py::dict verdict_dict(const FilterVerdict& v) {
  py::dict d;
  d["name"] = v.filter.name;
  d["num"] = v.filter.num;
  d["den"] = v.filter.den;
  d["poles"] = v.poles;
  d["stable"] = v.stable;
  d["osp"] = v.osp;
  d["output_index"] = index_dict(v.output_index);
  d["input_index"] = index_dict(v.input_index);
  py::list bands;
  for (const FrequencyBand& b : v.negative_real_bands) bands.append(py::make_tuple(b.low, b.high));
  d["negative_real_bands"] = bands;
  if (v.band) {
    py::dict band;
    band["band"] = py::make_tuple(v.band->band.low, v.band->band.high);
    band["osp"] = v.band->osp;
    band["output_index"] = index_dict(v.band->output_index);
    band["input_index"] = index_dict(v.band->input_index);
    d["band"] = band;
  } else {
    d["band"] = py::none();
  }
  d["grid_consistent"] = v.grid.consistent;
  d["reason"] = v.reason;
  d["notes"] = v.notes;
  return d;
}

}  // namespace

void bind_verify(py::module_& m) {
  m.def(
      "passivity_index",
      [](const std::vector<double>& num, const std::vector<double>& den) {
        return run_check(num, den, std::nullopt, "G").output_index.value;
      },
      py::arg("num"), py::arg("den"),
      R"(Output passivity index ρ* = inf_ω Re[1/G(jω)] of G = num/den (coefficients in descending
powers of s, as MATLAB's tf). Exact (no frequency grid); −inf when unbounded below. G is output
strictly passive iff it is stable and ρ* > 0: see check_filter for the whole verdict.)");
  m.def(
      "check_filter",
      [](const std::vector<double>& num, const std::vector<double>& den,
         const std::optional<std::pair<double, double>>& band, const std::string& name) {
        return verdict_dict(run_check(num, den, band, name));
      },
      py::arg("num"), py::arg("den"), py::kw_only(), py::arg("band") = py::none(),
      py::arg("name") = "G",
      R"(Output strict passivity of G = num/den, as `ermcsi-verify filter`.

Returns a dict: osp, stable, poles, output_index and input_index ({value, frequency [rad/s],
boundary}), negative_real_bands [(low, high)], band (the verdict on band=(low, high) rad/s, or
None), grid_consistent, reason (one line), notes.)");
}

}  // namespace ermcsi::python
