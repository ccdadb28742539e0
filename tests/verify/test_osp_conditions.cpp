// The closed-form type-1/type-2/PI conditions (osp_conditions.h) against the exact numeric
// verdict (passivity.h), over a sweep that crosses beta*eps0 = alpha.
#include <catch2/catch.hpp>

#include <cmath>

#include "ermcsi/verify/osp_conditions.h"
#include "ermcsi/verify/passivity.h"

using namespace ermcsi;

TEST_CASE("closed-form OSP conditions agree with the numeric verdict", "[verify][conditions]") {
  for (FilterType type : {FilterType::kType1, FilterType::kType2, FilterType::kPi}) {
    for (double alpha : {1e5, 1e7, 9.9e7, 1e8, 1.01e8, 1e9}) {
      for (double eps : {1e-3, 0.1, 1.0}) {
        for (double eps0 : {1e-3, 0.1}) {
          FilterParameters p;
          p.alpha = alpha;
          p.eps = eps;
          p.eps0 = eps0;
          auto cf = closed_form_osp(type, p);
          auto pair = paper_filter_pair(type, p);
          REQUIRE(cf.ok());
          REQUIRE(pair.ok());
          auto gp = check_filter(pair->G_P);
          auto kf = check_filter(kf_path(pair->G_F, eps0));
          REQUIRE(gp.ok());
          REQUIRE(kf.ok());
          INFO("type " << to_string(type) << " alpha " << alpha << " eps " << eps << " eps0 " << eps0);
          CHECK(cf->gp.osp == gp->osp);
          CHECK(cf->kf.osp == kf->osp);
          // The formulas give ρ* itself (1e-9: both are exact up to rounding).
          if (std::isfinite(cf->gp.index))
            CHECK(gp->output_index.value == Approx(cf->gp.index).epsilon(1e-9).margin(1e-300));
          else
            CHECK(gp->output_index.value == cf->gp.index);
          CHECK(kf->output_index.value == Approx(cf->kf.index).epsilon(1e-9).margin(1e-300));
        }
      }
    }
  }
}

TEST_CASE("the issue's claim: for eps = eps0, K_F is OSP exactly when beta*eps0 > alpha",
          "[verify][conditions]") {
  // β = 1e9, ε = ε0 = 0.1: βε0 = 1e8. α = 1e8 is the exact boundary (ρ* = 0 as ω → ∞).
  FilterParameters p;
  p.alpha = 1e8;
  auto pair = paper_filter_pair(FilterType::kType1, p);
  REQUIRE(pair.ok());
  auto kf = check_filter(kf_path(pair->G_F, p.eps0));
  REQUIRE(kf.ok());
  CHECK_FALSE(kf->osp);
  CHECK(kf->output_index.value == 0.0);
  CHECK(kf->output_index.boundary);
  auto cf = closed_form_osp(FilterType::kType1, p);
  REQUIRE(cf.ok());
  CHECK_FALSE(cf->kf.osp);
  CHECK(cf->gp.osp);
}
