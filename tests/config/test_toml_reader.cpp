#include <catch2/catch.hpp>

#include "ermcsi/config/toml_reader.h"

#include <optional>
#include <string>

using namespace ermcsi;

TEST_CASE("TableReader reads typed values and leaves defaults for absent keys", "[config][toml]") {
  auto doc = TomlDocument::parse("dof = 3\n[model]\nzeta = 1\nts = [0.3, 0.35]\nname = 'x'\n",
                                 "a.toml");
  REQUIRE(doc.ok());
  TableReader root(*doc);
  int dof = 2;
  REQUIRE(root.get_int("dof", &dof).ok());
  CHECK(dof == 3);
  std::optional<TableReader> model;
  REQUIRE(root.get_table("model", &model).ok());
  REQUIRE(model.has_value());
  double zeta = 0.5, wn = 7.0;
  std::vector<double> ts;
  std::string name;
  REQUIRE(model->get_number("zeta", &zeta).ok());
  REQUIRE(model->get_number("wn", &wn).ok());
  REQUIRE(model->get_number_or_list("ts", &ts).ok());
  REQUIRE(model->get_string("name", &name).ok());
  CHECK(zeta == 1.0);
  CHECK(wn == 7.0);
  CHECK(ts == std::vector<double>{0.3, 0.35});
  CHECK(name == "x");
  CHECK(root.finish().ok());
}

TEST_CASE("unknown keys are errors with location and suggestion", "[config][toml]") {
  auto doc = TomlDocument::parse("[model]\nzeeta = 1\n", "b.toml");
  REQUIRE(doc.ok());
  TableReader root(*doc);
  std::optional<TableReader> model;
  REQUIRE(root.get_table("model", &model).ok());
  double zeta = 1;
  REQUIRE(model->get_number("zeta", &zeta).ok());
  const Status s = root.finish();
  REQUIRE_FALSE(s.ok());
  CHECK(s.message() == "b.toml:2:1: unknown key 'model.zeeta' (did you mean 'zeta'?)");
}

TEST_CASE("wrong types, non-finite numbers and syntax errors are located", "[config][toml]") {
  auto doc = TomlDocument::parse("d = 'one'\nbeta = inf\nlist = [1, 'x']\n", "c.toml");
  REQUIRE(doc.ok());
  TableReader root(*doc);
  double d = 1, beta = 1;
  std::vector<double> list;
  CHECK(root.get_number("d", &d).message() == "c.toml:1:5: d: expected a number, got a string");
  CHECK(root.get_number("beta", &beta).message().find("c.toml:2:") == 0);
  CHECK(root.get_number_list("list", &list).message().find("entry 2 is a string") !=
        std::string::npos);
  CHECK(d == 1);
  auto bad = TomlDocument::parse("x = [1, 2\n", "d.toml");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.message().rfind("d.toml:", 0) == 0);
  CHECK(bad.message().find('\n') == std::string::npos);
  CHECK_FALSE(TomlDocument::parse_file("/nonexistent/x.toml").ok());
}

TEST_CASE("arrays of tables are tracked per entry", "[config][toml]") {
  auto doc = TomlDocument::parse("[[joint]]\nts = 0.3\n[[joint]]\nts = 0.4\ntypo = 1\n", "e.toml");
  REQUIRE(doc.ok());
  TableReader root(*doc);
  std::vector<TableReader> joints;
  REQUIRE(root.get_table_array("joint", &joints).ok());
  REQUIRE(joints.size() == 2);
  for (auto& j : joints) {
    double ts = 0;
    REQUIRE(j.get_number("ts", &ts).ok());
  }
  const Status s = root.finish();
  REQUIRE_FALSE(s.ok());
  CHECK(s.message().find("unknown key 'joint[2].typo'") != std::string::npos);
  CHECK(edit_distance("kitten", "sitting") == 3);
}

TEST_CASE("TableReader::locate puts a validation error at its value", "[config][toml]") {
  auto doc = ermcsi::TomlDocument::parse(
      "[scenario]\nduration = -2\ntorque_limits = [30, -1]\n[scenario.noise]\nhold = 0\n"
      "[[scenario.reference]]\nperiod = 0\n",
      "c.toml");
  REQUIRE(doc);
  ermcsi::TableReader root(*doc);
  std::optional<ermcsi::TableReader> sc;
  REQUIRE(root.get_table("scenario", &sc).ok());
  REQUIRE(sc);
  const auto at = [&](const std::string& message) {
    return sc->locate(ermcsi::invalid_input(message)).message;
  };
  CHECK(at("duration: value -2 is outside (0, 1e6]") ==
        "c.toml:2:12: scenario.duration: value -2 is outside (0, 1e6]");
  CHECK(at("torque_limits[2]: value -1 N m is outside (0, inf]") ==
        "c.toml:3:22: scenario.torque_limits[2]: value -1 N m is outside (0, inf]");
  CHECK(at("noise.hold: value 0 is outside (0, inf)") ==
        "c.toml:5:8: scenario.noise.hold: value 0 is outside (0, inf)");
  CHECK(at("reference[1].period: value 0 is outside (0, inf)") ==
        "c.toml:7:10: scenario.reference[1].period: value 0 is outside (0, inf)");
  // A field the file does not hold (a default, or a flag) is left as it is.
  CHECK(at("zeta: value 0 is outside (0, inf)") == "zeta: value 0 is outside (0, inf)");
  CHECK(at("torque_limits[3]: x") == "torque_limits[3]: x");
  CHECK(at("no field here") == "no field here");
}
