#include "controller_keys.h"

namespace ermcsi {

Status read_filter_keys(const TableReader& t, ControllerSpec* spec) {
  FilterParameters& f = spec->filters;
  ERMCSI_RETURN_IF_ERROR(t.get_number("alpha", &f.alpha));
  ERMCSI_RETURN_IF_ERROR(t.get_number("beta", &f.beta));
  ERMCSI_RETURN_IF_ERROR(t.get_number("eps", &f.eps));
  ERMCSI_RETURN_IF_ERROR(t.get_number("eps0", &f.eps0));
  ERMCSI_RETURN_IF_ERROR(t.get_number("gamma", &f.gamma));
  ERMCSI_RETURN_IF_ERROR(t.get_number("tau", &f.tau));
  ERMCSI_RETURN_IF_ERROR(t.get_number("d", &spec->d));
  return Status::Ok();
}

Status read_mrac_keys(const TableReader& t, MracParameters* mrac) {
  ERMCSI_RETURN_IF_ERROR(t.get_number("alpha", &mrac->alpha));
  ERMCSI_RETURN_IF_ERROR(t.get_number("beta", &mrac->beta));
  ERMCSI_RETURN_IF_ERROR(t.get_number_list("posture", &mrac->posture));
  ERMCSI_RETURN_IF_ERROR(t.get_number("model_scale", &mrac->model_scale));
  return Status::Ok();
}

}  // namespace ermcsi
