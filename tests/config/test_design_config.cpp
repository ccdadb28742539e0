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
      "tables.toml", "[design]\ndof = 2\norder = 3\nq = \"identity\"\n[[design.joint]]\ncoeffs = [1, 6, 11, 6]\n"
                     "[[design.joint]]\ncoeffs = [1, 3, 3, 1]\n"));
  REQUIRE(t.ok());
  CHECK(t->model.joints[1].coeffs == std::vector<double>{1, 3, 3, 1});
  CHECK(t->q == QChoice::kIdentity);
}

TEST_CASE("coeffs are descending powers of s with the leading 1, and the order is their length - 1",
          "[config][design]") {
  auto o = load_design_config(
      write_temp("coeffs.toml", "[design]\ndof = 1\ncoeffs = [1, 2, 100]\n"));
  REQUIRE(o.ok());
  CHECK(o->model.order == 2);
  CHECK(o->model.joints[0].coeffs == std::vector<double>{1, 2, 100});
  auto third = load_design_config(write_temp(
      "coeffs3.toml", "[design]\ndof = 1\ncoeffs = [1, 6, 11, 6]\nq = \"identity\"\n"));
  REQUIRE(third.ok());
  CHECK(third->model.order == 3);
  auto tables = load_design_config(write_temp(
      "coeffs-tables.toml", "[design]\nq = \"identity\"\n[[design.joint]]\ncoeffs = [1, 3, 3, 1]\n"
                            "[[design.joint]]\ncoeffs = [1, 6, 11, 6]\n"));
  REQUIRE(tables.ok());
  CHECK(tables->model.order == 3);

  // A flag layer names the flag; the order follows the flag's list.
  DesignOverrides flags;
  flags.field_prefix = "--";
  flags.coeffs = std::vector<double>{1, 1};
  REQUIRE(apply_design_overrides(flags, &*o).ok());
  CHECK(o->model.order == 1);
  flags.coeffs = std::vector<double>{6, 11, 6};
  const Status s = apply_design_overrides(flags, &*o);
  REQUIRE_FALSE(s.ok());
  CHECK(s.message().rfind("--coeffs: the leading coefficient is 6, not 1", 0) == 0);
}

TEST_CASE("a coefficient list that is not monic is refused at its file, line and key",
          "[config][design]") {
  const std::string path =
      write_temp("nonmonic.toml", "[design]\ndof = 1\n\ncoeffs = [6, 11, 6]\n");
  auto o = load_design_config(path);
  REQUIRE_FALSE(o.ok());
  CHECK(o.error().code == ErrorCode::kInvalidInput);
  CHECK(o.message().rfind(path + ":4:", 0) == 0);
  CHECK_THAT(o.message(), Catch::Contains("design.coeffs: the leading coefficient is 6, not 1"));
  CHECK(o.message().find('\n') == std::string::npos);

  const std::string joints = write_temp(
      "nonmonic-joint.toml", "[design]\n[[design.joint]]\ncoeffs = [1, 2, 100]\n"
                             "[[design.joint]]\ncoeffs = [2, 100]\n");
  auto j = load_design_config(joints);
  REQUIRE_FALSE(j.ok());
  CHECK(j.message().rfind(joints + ":5:", 0) == 0);
  CHECK_THAT(j.message(), Catch::Contains("coeffs: the leading coefficient is 2, not 1"));

  auto one = load_design_config(write_temp("one.toml", "[design]\ncoeffs = [1]\n"));
  REQUIRE_FALSE(one.ok());
  CHECK_THAT(one.message(), Catch::Contains("design.coeffs: has 1 entry"));
}

TEST_CASE("matrix files are resolved relative to the config file", "[config][design]") {
  write_temp("abar.txt", "0 1\n-4 -4\n");
  auto o = load_design_config(write_temp("abar.toml", "[design]\ndof = 1\nabar = \"abar.txt\"\nq = \"identity\"\n"));
  REQUIRE(o.ok());
  REQUIRE(o->model.abar.has_value());
  CHECK((*o->model.abar)(1, 0) == -4.0);
  // The same matrix as MATLAB writes it.
  write_temp("abar-matlab.txt", "[0 1; -4 -4]\n");
  auto m = load_design_config(
      write_temp("abar-matlab.toml", "[design]\ndof = 1\nabar = \"abar-matlab.txt\"\nq = \"identity\"\n"));
  REQUIRE(m.ok());
  CHECK(*m->model.abar == *o->model.abar);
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

TEST_CASE("defaults follow the model: Q = I off n = 2, a bare order says what to give",
          "[config][design]") {
  DesignOptions o = DesignOptions::paper();
  DesignOverrides flags;
  flags.field_prefix = "--";
  flags.coeffs = std::vector<double>{1, 6, 11, 6};
  REQUIRE(apply_design_overrides(flags, &o).ok());
  std::vector<std::string> notes;
  REQUIRE(resolve_design_defaults({&flags}, &o, &notes).ok());
  CHECK(o.q == QChoice::kIdentity);
  REQUIRE(notes.size() == 1);
  CHECK(notes[0].find("order n = 3") != std::string::npos);
  CHECK(o.Validate().ok());
  // An explicit q is kept (and then refused by Validate for n = 3).
  DesignOptions p = DesignOptions::paper();
  flags.q = "paper";
  REQUIRE(apply_design_overrides(flags, &p).ok());
  notes.clear();
  REQUIRE(resolve_design_defaults({&flags}, &p, &notes).ok());
  CHECK(p.q == QChoice::kPaper);
  CHECK(notes.empty());
  CHECK_FALSE(p.Validate().ok());
  // The paper's n = 2 model keeps the paper's Q.
  DesignOptions two = DesignOptions::paper();
  DesignOverrides none;
  notes.clear();
  REQUIRE(resolve_design_defaults({&none}, &two, &notes).ok());
  CHECK(two.q == QChoice::kPaper);
  // order = 3 in a file with no model of that order: one message at the file's key.
  auto file = read_design_overrides(write_temp("order3.toml", "[design]\norder = 3\n"));
  REQUIRE(file.ok());
  DesignOptions three = DesignOptions::paper();
  REQUIRE(apply_design_overrides(*file, &three).ok());
  const Status s = resolve_design_defaults({&*file}, &three, &notes);
  REQUIRE_FALSE(s.ok());
  CHECK(s.message().rfind("design.order: n = 3 needs a model of that order", 0) == 0);
}

TEST_CASE("a mistyped q word is named with the allowed words", "[config][design]") {
  DesignOptions o = DesignOptions::paper();
  DesignOverrides flags;
  flags.field_prefix = "--";
  flags.q = "ident";
  const Status s = apply_design_overrides(flags, &o);
  REQUIRE_FALSE(s.ok());
  CHECK(s.message() ==
        "--q: 'ident' is neither 'paper' nor 'identity' nor an existing matrix file (did you "
        "mean 'identity'?)");
}

TEST_CASE("a q value with a newline and a NUL in it is echoed on one line, escaped",
          "[config][design]") {
  auto file = write_temp("q-newline.toml", "[design]\nq = \"id\\nent\\u0000ity\"\n");
  auto design = load_design_config(file);
  REQUIRE_FALSE(design.ok());
  CHECK(design.message().find('\n') == std::string::npos);
  CHECK(design.message().find("'id\\nent\\x00ity' is neither 'paper' nor 'identity'") !=
        std::string::npos);
}

TEST_CASE("a range error of a file value is located at its line, one a flag set is not",
          "[config][design]") {
  auto file = read_design_overrides(write_temp("dof.toml", "[design]\ndof = 100\n"));
  REQUIRE(file.ok());
  DesignOverrides flags;
  const Error e = invalid_input("dof: value 100 is outside the allowed range [1, 64]");
  const Error located = locate_design_error(e, {&*file, &flags});
  CHECK(located.message.find("dof.toml:2:7: design.dof: value 100") != std::string::npos);
  flags.dof = 100;  // the flag set it last: not the file's fault
  CHECK(locate_design_error(e, {&*file, &flags}).message == e.message);
}
