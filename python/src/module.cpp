// The `ermcsi` Python module (compiled part ermcsi._ermcsi, re-exported by ermcsi/__init__.py).
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "ermcsi/version.h"

PYBIND11_MODULE(_ermcsi, m) {
  m.doc() = "ermcsi: design, verify, simulate and tune the generalized Er-MCSI controller";
  m.attr("__version__") = ERMCSI_VERSION_STRING;
  m.attr("commit") = ERMCSI_GIT_COMMIT;
  ermcsi::python::bind_design(m);
  ermcsi::python::bind_verify(m);
  ermcsi::python::bind_sim(m);
  ermcsi::python::bind_tune(m);
}
