// [design] TOML table → DesignOptions, layering (flags over file), and refusals.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "ermcsi/config/design_config.h"

using namespace ermcsi;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "ermcsi-design-config-test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST_CASE("an empty [design] table gives the paper's options", "[config][design]") {
  auto o = load_design_config(write_temp("empty.toml", "[design]\n"));
  REQUIRE(o.ok());
  CHECK(o->model.dof == 2);
  CHECK(o->model.order == 2);
  REQUIRE(o->model.joints.size() == 1);
  CHECK(*o->model.joints[0].settling_time == 0.3);
  CHECK(o->q == QChoice::kPaper);
  CHECK(o->d == std::vector<double>{1.0});
}

TEST_CASE("per-joint lists and tables", "[config][design]") {
  auto o = load_design_config(
      write_temp("lists.toml", "[design]\ndof = 3\nsettling_time = [0.3, 0.35, 0.4]\nzeta = 0.9\nd = [1, 2, 3]\n"));
  REQUIRE(o.ok());
  REQUIRE(o->model.joints.size() == 3);
  CHECK(*o->model.joints[2].settling_time == 0.4);
  CHECK(o->model.joints[1].zeta == 0.9);
  CHECK(o->d.size() == 3);

  auto t = load_design_config(write_temp(
      "tables.toml", "[design]\ndof = 2\norder = 3\nq = \"identity\"\n[[design.joint]]\ncoeffs = [6, 11, 6]\n"
                     "[[design.joint]]\ncoeffs = [1, 3, 3]\n"));
  REQUIRE(t.ok());
  CHECK(t->model.joints[1].coeffs == std::vector<double>{1, 3, 3});
  CHECK(t->q == QChoice::kIdentity);
}

TEST_CASE("matrix files are resolved relative to the config file", "[config][design]") {
  write_temp("abar.txt", "0 1\n-4 -4\n");
  auto o = load_design_config(write_temp("abar.toml", "[design]\ndof = 1\nabar = \"abar.txt\"\nq = \"identity\"\n"));
  REQUIRE(o.ok());
  REQUIRE(o->model.abar.has_value());
  CHECK((*o->model.abar)(1, 0) == -4.0);
}

TEST_CASE("a later layer overrides the file, and zeta alone keeps the model", "[config][design]") {
  auto o = load_design_config(write_temp("base.toml", "[design]\nsettling_time = 0.5\nzeta = 0.7\n"));
  REQUIRE(o.ok());
  DesignOverrides flags;
  flags.field_prefix = "--";
  flags.settling_time = std::vector<double>{0.2};
  REQUIRE(apply_design_overrides(flags, &*o).ok());
  CHECK(*o->model.joints[0].settling_time == 0.2);
  CHECK(o->model.joints[0].zeta == 0.7);  // ζ from the file survives a new t_s
  DesignOverrides z;
  z.zeta = std::vector<double>{0.6, 0.8};
  REQUIRE(apply_design_overrides(z, &*o).ok());
  REQUIRE(o->model.joints.size() == 2);
  CHECK(o->model.joints[1].zeta == 0.8);
  CHECK(*o->model.joints[1].settling_time == 0.2);
}

TEST_CASE("config refusals name the key", "[config][design]") {
  auto refuse = [](const std::string& name, const std::string& text, const std::string& what) {
    auto o = load_design_config(write_temp(name, text));
    REQUIRE_FALSE(o.ok());
    CHECK_THAT(o.message(), Catch::Contains(what));
    CHECK(o.message().find('\n') == std::string::npos);
  };
  refuse("typo.toml", "[design]\nzeeta = 1\n", "zeeta");
  refuse("type.toml", "[design]\ndof = \"two\"\n", "design.dof");
  refuse("both.toml", "[design]\nsettling_time = 0.3\nwn = 4\n", "not both");
  refuse("zeta.toml", "[design]\nzeta = -1\n", "zeta: value -1");
  refuse("nofile.toml", "[design]\nq = \"missing.txt\"\n", "design.q:");
  refuse("syntax.toml", "[design\n", "syntax.toml");
  refuse("d.toml", "[design]\nd = 0.4\n", "d: value 0.4");
}
