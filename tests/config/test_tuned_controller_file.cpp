// A tuning result read back as the controller the paper reproduction simulates.
#include <catch2/catch.hpp>

#include "ermcsi/config/tuned_controller_file.h"
#include "ermcsi/report/tuning_report.h"

using namespace ermcsi;

TEST_CASE("a tuned controller round-trips through the JSON of ermcsi-tune run", "[config]") {
  const std::string text = R"({"controller": "pid", "feasible": true, "partial": false,
    "best": {"kp1": 9067.5, "kp2": 11751.25, "ki1": 54.75, "ki2": 10, "kd1": 872.5, "kd2": 1151}})";
  auto spec = parse_tuned_controller_json(text, "t.json");
  REQUIRE(spec.ok());
  CHECK(spec->kind == ControllerKind::kPid);
  CHECK(spec->kp == std::vector<double>{9067.5, 11751.25});
  CHECK(spec->ki == std::vector<double>{54.75, 10});
  CHECK(spec->kd == std::vector<double>{872.5, 1151});
  auto t1 = parse_tuned_controller_json(R"({"controller": "type1", "best": {"d": 1.25, "alpha": 3000}})", "t");
  REQUIRE(t1.ok());
  CHECK(t1->d == 1.25);
  CHECK(t1->filters.alpha == 3000);
  CHECK(t1->filters.beta == ControllerSpec::paper(ControllerKind::kType1).filters.beta);
}

TEST_CASE("a tuning result that cannot be used is refused, naming why", "[config]") {
  CHECK_THAT(parse_tuned_controller_json("[1,2]", "t.json").message(), Catch::Contains("not a tuning result"));
  CHECK_THAT(parse_tuned_controller_json("{", "t.json").message(), Catch::Contains("not JSON"));
  CHECK_THAT(parse_tuned_controller_json(R"({"controller": "pid", "best": {}, "partial": true})", "t").message(),
             Catch::Contains("interrupted"));
  CHECK_THAT(parse_tuned_controller_json(R"({"controller": "pid", "best": {}, "feasible": false})", "t").message(),
             Catch::Contains("no candidate"));
  CHECK_THAT(parse_tuned_controller_json(R"({"controller": "pid", "best": {"kp9": 3}})", "t").message(),
             Catch::Contains("kp9"));
  CHECK_THAT(parse_tuned_controller_json(R"({"controller": "pid", "best": {"kp1": "inf"}})", "t").message(),
             Catch::Contains("best.kp1"));
  CHECK_THAT(parse_tuned_controller_json(R"({"controller": "pidd", "best": {}})", "t").message(),
             Catch::Contains("pidd"));
}
