// ermcsi-design synthesize end to end: the real executable, JSON parsed back and checked
// against the closed form, reports written atomically, and every refusal exiting 2 with a
// one-line message naming the field and writing nothing.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ermcsi/version.h"
#include "support/run_command.h"

using ermcsi_test::run_command;
using ermcsi_test::tool;

namespace {

namespace fs = std::filesystem;

// Per process: the directory is emptied first, which must not hit another build's suite
// running the same test at the same time on a shared machine.
fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ermcsi-design-cli-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

std::string design() { return tool("ermcsi-design") + " synthesize"; }

double at(const nlohmann::json& m, int i, int j) { return m.at(i).at(j).get<double>(); }

// Exit 2, one line on stderr naming `field`, nothing on stdout.
void expect_refusal(const std::string& args, const std::string& field) {
  const auto r = run_command(design() + " " + args);
  INFO(args << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains(field));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(r.out.empty());
}

}  // namespace

TEST_CASE("default run reproduces the paper's C_E of eq. (20) in the JSON", "[cli][design]") {
  const auto r = run_command(design() + " --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"Abar", "B_E", "Q", "P", "C_E", "residual", "relative_residual",
                          "condition", "min_eig_P", "hurwitz", "spr"})
    CHECK(j.contains(key));
  CHECK(j["spr"].get<bool>());
  CHECK(j["hurwitz"].get<bool>());
  const double wn = 4.0 / 0.3;
  // eq. (20) with ζ = d = 1; JSON carries doubles at full precision (round-trip).
  CHECK(at(j["C_E"], 0, 0) == Approx(1.0 / wn).epsilon(1e-14));
  CHECK(at(j["C_E"], 0, 1) == Approx(1.0 / (wn * wn)).epsilon(1e-14));
  CHECK(at(j["C_E"], 1, 2) == Approx(1.0 / wn).epsilon(1e-14));
  CHECK(at(j["C_E"], 1, 3) == Approx(1.0 / (wn * wn)).epsilon(1e-14));
  CHECK(at(j["C_E"], 0, 2) == 0.0);
  CHECK(at(j["P"], 0, 0) == Approx(3.0).epsilon(1e-14));  // d/ζ + 2ζ
  CHECK(at(j["Q"], 1, 1) == Approx(2.0 / wn).epsilon(1e-14));  // 2(2d − 1)/ω_n
  CHECK(j["relative_residual"].get<double>() < 1e-15);
  CHECK(j["closed_form"]["P_relative_error"].get<double>() < 1e-14);
  CHECK(j["checks"].size() >= 9);
}

TEST_CASE("flags change the design: per-joint t_s, d and ζ", "[cli][design]") {
  const auto r = run_command(design() + " --dof 3 --settling-time 0.3,0.35,0.4 --zeta 0.8 --d 1.2 --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["C_E"].size() == 3);
  const double wn3 = 4.0 / 0.4;
  CHECK(at(j["C_E"], 2, 4) == Approx(1.0 / wn3).epsilon(1e-14));
  CHECK(at(j["C_E"], 2, 5) == Approx(1.2 / (0.8 * wn3 * wn3)).epsilon(1e-14));
}

TEST_CASE("higher order via --coeffs and --q identity, and a Q file", "[cli][design]") {
  const fs::path dir = temp_dir("coeffs");
  const auto r = run_command(design() + " --order 3 --coeffs 1,6,11,6 --q identity --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["P"].size() == 6);
  CHECK(j["spr"].get<bool>());
  CHECK(j["closed_form"].is_null());
  // Order inferred from --coeffs when --order is absent; explicit diagonal Q from a file.
  write(dir / "q.txt", "# Q\n2 0 0\n0 1 0\n0, 0, 3\n");
  const auto f = run_command(design() + " --dof 1 --coeffs '[1 6 11 6]' --q " + (dir / "q.txt").string() + " --json");
  REQUIRE(f.exit_code == 0);
  const auto jf = nlohmann::json::parse(f.out);
  CHECK(at(jf["Q"], 2, 2) == 3.0);
  CHECK(jf["inputs"]["q"] == "explicit");
}

TEST_CASE("synthesize --coeffs is in descending powers of s, as MATLAB writes it", "[cli][design]") {
  // The example: 1,2,100 is s² + 2s + 100 (ω_n = 10, ζ = 0.1), not s³ + 100s² + 2s + 1.
  for (const std::string coeffs : {"1,2,100", "'[1 2 100]'", "'[1, 2, 100]'"}) {
    const auto r = run_command(design() + " --dof 1 --coeffs " + coeffs + " --json");
    INFO(coeffs << "\n" << r.err);
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["inputs"]["order"] == 2);
    CHECK(at(j["Abar"], 1, 0) == -100.0);
    CHECK(at(j["Abar"], 1, 1) == -2.0);
    CHECK(j["wn"][0].get<double>() == 10.0);
    CHECK(j["zeta"][0].get<double>() == Approx(0.1).epsilon(1e-15));
    CHECK(j["inputs"]["joints"][0]["coeffs"] == nlohmann::json::parse("[1.0, 2.0, 100.0]"));
  }
  // Leaving the leading 1 out is refused, not read as a first-order model.
  expect_refusal("--dof 1 --coeffs 2,100", "--coeffs: the leading coefficient is 2, not 1");
}

TEST_CASE("every tool prints its version, commit and library versions", "[cli]") {
  for (const char* name : {"ermcsi-design", "ermcsi-verify", "ermcsi-tune"}) {
    const auto r = run_command(tool(name) + " --version");
    INFO(name << "\n" << r.out << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.empty());
    CHECK(r.out.rfind(std::string(name) + " " + ERMCSI_VERSION_STRING + " (commit ", 0) == 0);
    for (const char* dependency : {"Eigen 3.", "SUNDIALS 6.", "Ceres ", "NLopt ", "fmt ", "matio 1.",
                                   "orocos_kdl ", "urdfdom "})
      CHECK_THAT(r.out, Catch::Contains(dependency));
  }
}

TEST_CASE("the --report flag writes the Markdown report and its figure", "[cli][design]") {
  const fs::path dir = temp_dir("report");
  const fs::path md = dir / "sub" / "design.md";
  const auto r = run_command(design() + " --report " + md.string());
  REQUIRE(r.exit_code == 0);
  REQUIRE(fs::exists(md));
  CHECK(fs::exists(dir / "sub" / "design-spr.svg"));
  const std::string text = ermcsi_test::slurp(md.string());
  CHECK_THAT(text, Catch::Contains("ermcsi-design synthesize --report"));
  CHECK_THAT(text, Catch::Contains("y_E1 ="));
  CHECK_THAT(text, Catch::Contains("Closed-form comparison"));
  CHECK_THAT(text, Catch::Contains("**Generated by ermcsi"));
  CHECK(text.find("nan") == std::string::npos);
  CHECK(text.find("FAIL") == std::string::npos);
}

TEST_CASE("TOML config with per-joint tables, overridden by flags", "[cli][design]") {
  const fs::path dir = temp_dir("config");
  write(dir / "design.toml",
        "[design]\ndof = 2\nd = [1.0, 2.0]\n[[design.joint]]\nsettling_time = 0.3\n"
        "[[design.joint]]\nwn = 10.0\nzeta = 0.5\n");
  const auto r = run_command(design() + " --config " + (dir / "design.toml").string() + " --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(at(j["C_E"], 1, 3) == Approx(2.0 / (0.5 * 100.0)).epsilon(1e-14));
  // A flag overrides the file's d.
  const auto o = run_command(design() + " --config " + (dir / "design.toml").string() + " --d 1 --json");
  REQUIRE(o.exit_code == 0);
  CHECK(at(nlohmann::json::parse(o.out)["C_E"], 1, 3) == Approx(1.0 / (0.5 * 100.0)).epsilon(1e-14));
  // A typo in the file is an error naming the key.
  write(dir / "typo.toml", "[design]\nzeeta = 1.0\n");
  expect_refusal("--config " + (dir / "typo.toml").string(), "zeeta");
}

TEST_CASE("a design that is not SPR exits 1 with the reason", "[cli][design]") {
  // A coupled Ā that is Hurwitz but for which Q = I gives a P with C_E B_E asymmetric cannot
  // happen (C_E B_E = B_EᵀPB_E is symmetric), so force a failing check instead: an absurdly
  // strict residual tolerance through the config.
  const fs::path dir = temp_dir("fail");
  write(dir / "strict.toml", "[design]\nresidual_tolerance = 1e-300\nq = \"identity\"\n");
  const auto r = run_command(design() + " --config " + (dir / "strict.toml").string() + " --wn 7");
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("verification failed"));
  CHECK_THAT(r.err, Catch::Contains("residual"));
}

TEST_CASE("bad inputs exit 2 with a one-line message naming the field, and write nothing",
          "[cli][design]") {
  const fs::path dir = temp_dir("bad");
  const fs::path md = dir / "r.md";
  const std::string rep = " --report " + md.string();
  expect_refusal("--zeta 0" + rep, "zeta: value 0 is outside the allowed range (0, inf)");
  expect_refusal("--zeta -1" + rep, "zeta");
  expect_refusal("--settling-time 0" + rep, "settling_time: value 0");
  expect_refusal("--settling-time abc" + rep, "--settling-time");
  expect_refusal("--d 0.5" + rep, "d: value 0.5 is outside the allowed range (0.5, inf)");
  expect_refusal("--dof 0" + rep, "dof: value 0");
  expect_refusal("--dof 2 --settling-time 0.3,0.3,0.3" + rep, "joints: 3 joint specs given");
  expect_refusal("--order 3" + rep, "--order: n = 3 needs a model of that order: give --coeffs");
  expect_refusal("--coeffs 1,1,-1" + rep, "real part >= 0");
  expect_refusal("--order 3 --coeffs 1,2" + rep, "coeffs: has 2 entries but order = 3 needs 4");
  expect_refusal("--coeffs 1,6,11,6 --q paper" + rep,
                 "q: 'paper' needs a decoupled second-order model");
  expect_refusal("--q ident" + rep, "--q: 'ident' is neither 'paper' nor 'identity'");
  expect_refusal("--coeffs 6,11,6 --q identity" + rep, "--coeffs: the leading coefficient is 6, not 1");
  expect_refusal("--coeffs 1" + rep, "--coeffs: has 1 entry");
  expect_refusal("--coeffs '[1 2; 100]'" + rep, "--coeffs");
  expect_refusal("--q identity --d 2" + rep, "--d: d is only used with --q paper");
  expect_refusal("--settling-time 0.3 --wn 5" + rep, "not both");
  expect_refusal("--q nosuchfile.txt" + rep, "--q:");
  write(dir / "asym.txt", "1 0.5 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  expect_refusal("--q " + (dir / "asym.txt").string() + rep, "not symmetric");
  write(dir / "abar.txt", "-1 0 0 0\n0 -1 0 0\n0 0 0.5 0\n0 0 0 -1\n");
  expect_refusal("--abar " + (dir / "abar.txt").string() + " --q identity" + rep,
                 "abar: eigenvalue 0.5 has real part >= 0");
  write(dir / "abar3.txt", "-1 0 0\n0 -1 0\n0 0 -1\n");
  expect_refusal("--abar " + (dir / "abar3.txt").string() + " --q identity" + rep,
                 "abar: size 3x3 does not match");
  expect_refusal("--frobnicate" + rep, "frobnicate");
  write(dir / "plain.txt", "not a directory\n");
  expect_refusal("--report " + (dir / "plain.txt" / "x.md").string(), "plain.txt");
  CHECK_FALSE(fs::exists(md));
  CHECK_FALSE(fs::exists(dir / "r-spr.svg"));
  // No subcommand is a usage error too.
  const auto r = run_command(tool("ermcsi-design"));
  CHECK(r.exit_code == 2);
}

TEST_CASE("q defaults to the identity for a model that is not second order, and says so",
          "[cli][design]") {
  const auto r = run_command(design() + " --coeffs '[1 6 11 6]' --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["inputs"]["q"] == "identity");
  REQUIRE(j["notes"].size() == 1);
  CHECK_THAT(j["notes"][0].get<std::string>(), Catch::Contains("Q = I"));
  const auto text = run_command(design() + " --coeffs 1,6,11,6");
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Catch::Contains("note: Q = I, the default for order n = 3"));
  // Second order keeps the paper's Q, and an explicit --q is never overridden.
  const auto two = run_command(design() + " --coeffs 1,2,100 --json");
  REQUIRE(two.exit_code == 0);
  CHECK(nlohmann::json::parse(two.out)["inputs"]["q"] == "paper");
  CHECK(nlohmann::json::parse(two.out)["notes"].empty());
}

TEST_CASE("ermcsi-design lyap: MATLAB's lyap(A', Q), JSON, and exit 1 for a non-Hurwitz A",
          "[cli][design][lyap]") {
  // MATLAB's documented example lyap([1 2; -3 -4], [3 1; 1 1]) = [37/6 -23/6; -23/6 3] solves
  // A X + X Aᵀ + Q = 0; ermcsi solves Aᵀ P + P A = −Q, so it gets the transpose of that A.
  const fs::path dir = temp_dir("lyap");
  write(dir / "a.txt", "1 -3\n2 -4\n");
  const auto r = run_command(tool("ermcsi-design") + " lyap --A " + (dir / "a.txt").string() +
                             " --Q '[3 1; 1 1]' --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(at(j["P"], 0, 0) == Approx(37.0 / 6.0).epsilon(1e-14));
  CHECK(at(j["P"], 0, 1) == Approx(-23.0 / 6.0).epsilon(1e-14));
  CHECK(at(j["P"], 1, 0) == Approx(-23.0 / 6.0).epsilon(1e-14));
  CHECK(at(j["P"], 1, 1) == Approx(3.0).epsilon(1e-14));
  CHECK(j["hurwitz"] == true);
  CHECK(j["passed"] == true);
  CHECK(j["condition_method"] == "kronecker-svd");
  CHECK(j["forward_error_bound_rigorous"] == true);
  CHECK(j["forward_error_bound"].get<double>() < 1e-13);
  CHECK(j["forward_error_bound"].get<double>() >= 0.0);
  // Text output names the MATLAB equivalent.
  const auto text = run_command(tool("ermcsi-design") + " lyap --A '[0 1; -4 -4]' --Q '[1 0; 0 1]'");
  REQUIRE(text.exit_code == 0);
  CHECK_THAT(text.out, Catch::Contains("lyap(A', Q)"));
  CHECK_THAT(text.out, Catch::Contains("forward error"));
  // Not Hurwitz (eigenvalues 1, -2: λ_i + λ_j ≠ 0): P is printed, exit 1 with the reason.
  const auto bad = run_command(tool("ermcsi-design") + " lyap --A '[1 0; 0 -2]' --Q '[1 0; 0 1]' --json");
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.err, Catch::Contains("not Hurwitz"));
  const auto jb = nlohmann::json::parse(bad.out);
  CHECK(jb["hurwitz"] == false);
  CHECK(at(jb["P"], 0, 0) == Approx(-0.5));  // 2 p = −1
  // Singular (λ = 1, −1): no P, exit 1.
  const auto sing = run_command(tool("ermcsi-design") + " lyap --A '[1 0; 0 -1]' --Q '[1 0; 0 1]'");
  CHECK(sing.exit_code == 1);
  CHECK_THAT(sing.err, Catch::Contains("singular"));
  CHECK(sing.out.empty());
  // The help names MATLAB's convention.
  const auto help = run_command(tool("ermcsi-design") + " lyap --help");
  CHECK_THAT(help.out, Catch::Contains("lyap(A', Q)"));
}

TEST_CASE("a mistyped flag or subcommand is named with the closest one", "[cli][design]") {
  const auto flag = run_command(design() + " --setling-time 0.3");
  CHECK(flag.exit_code == 2);
  CHECK_THAT(flag.err, Catch::Contains("did you mean '--settling-time'"));
  const auto sub = run_command(tool("ermcsi-design") + " lyapp --A x --Q y");
  CHECK(sub.exit_code == 2);
  CHECK_THAT(sub.err, Catch::Contains("did you mean 'lyap'"));
}
