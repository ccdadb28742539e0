// End-to-end tests of `ermcsi-verify filter` (issue 3): exit codes 0/1/2, the JSON object, the
// report bundle, and that bad input writes nothing.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run_command.h"

using ermcsi_test::run_command;
using ermcsi_test::tool;

namespace {
std::string verify() { return tool("ermcsi-verify"); }
}  // namespace

TEST_CASE("ermcsi-verify filter --type 1 --json: both filters OSP, exit 0", "[cli][verify]") {
  const auto r = run_command(verify() + " filter --type 1 --json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["osp"] == true);
  REQUIRE(j["filters"].size() == 2);
  CHECK(j["filters"][0]["name"] == "G_P");
  CHECK(j["filters"][1]["name"] == "G_F/(s+eps0)");
  // ρ*(G_P) = ε/(βε + α) = 0.1/1.1e8 at ω = 0; ρ*(K_F) = (βε0 − α)/β² = 9e-11 as ω → ∞.
  CHECK(j["filters"][0]["output_passivity_index"].get<double>() == Approx(0.1 / 1.1e8).epsilon(1e-9));
  CHECK(j["filters"][1]["output_passivity_index"].get<double>() == Approx(9e-11).epsilon(1e-9));
  CHECK(j["filters"][1]["worst_frequency"] == "inf");
  for (const auto& f : j["filters"]) {
    for (const char* key : {"num", "den", "poles", "stable", "osp", "output_passivity_index",
                            "input_passivity_index", "worst_frequency", "negative_real_bands", "grid_check"})
      CHECK(f.contains(key));
    CHECK(f["grid_check"]["consistent"] == true);
  }
}

TEST_CASE("ermcsi-verify filter --type 2: G_P not OSP with band (1/gamma, inf), exit 1", "[cli][verify]") {
  // Re[1/G_P] = (1 − γ²ω²)/β → −∞; Re G_P < 0 for ω > 1/γ = 25 rad/s at γ = 0.04.
  const auto r = run_command(verify() + " filter --type 2 --gamma 0.04 --json");
  REQUIRE(r.exit_code == 1);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["osp"] == false);
  const auto& gp = j["filters"][0];
  CHECK(gp["osp"] == false);
  CHECK(gp["output_passivity_index"] == "-inf");
  REQUIRE(gp["negative_real_bands"].size() == 1);
  CHECK(gp["negative_real_bands"][0][0].get<double>() == Approx(25.0).epsilon(1e-10));
  CHECK(gp["negative_real_bands"][0][1] == "inf");
  CHECK(j["filters"][1]["osp"] == true);  // the K_F path is type 1's
}

TEST_CASE("ermcsi-verify filter --num/--den and --band", "[cli][verify]") {
  // s/(s² + 0.2s + 1): 1/G = s + 0.2 + 1/s, ρ* = 0.2: OSP, exit 0.
  auto r = run_command(verify() + " filter --num 1,0 --den 1,0.2,1 --name H --json");
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["filters"][0]["name"] == "H");
  CHECK(j["filters"][0]["output_passivity_index"].get<double>() == Approx(0.2).epsilon(1e-12));
  // 1/(s+1)²: Re[1/G] = 1 − ω²: not OSP overall; on [0, 0.5] the infimum is 0.75 at 0.5.
  r = run_command(verify() + " filter --num 1 --den 1,2,1 --band 0,0.5 --json");
  REQUIRE(r.exit_code == 1);
  j = nlohmann::json::parse(r.out);
  CHECK(j["filters"][0]["osp"] == false);
  CHECK(j["filters"][0]["band"]["osp"] == true);
  CHECK(j["filters"][0]["band"]["output_passivity_index"].get<double>() == Approx(0.75).epsilon(1e-12));
  // Text output names the verdict.
  r = run_command(verify() + " filter --num 1 --den 1,1");
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("OSP") != std::string::npos);
}

TEST_CASE("ermcsi-verify filter refuses bad input with exit 2 and writes nothing", "[cli][verify]") {
  const std::string report = "/tmp/ermcsi-verify-cli-refused/filters-type2.md";
  std::filesystem::remove_all("/tmp/ermcsi-verify-cli-refused");
  for (const std::string args :
       {"--num 1,0,0 --den 1,1",             // improper
        "--num 1 --den 0,0",                 // zero denominator
        "--num 1,inf --den 1,1",             // non-finite
        "--num 1,nan --den 1,1",             // non-finite
        "--num '' --den 1,1",                // empty list
        "--num 1",                           // --den missing
        "--type 1 --alpha nan",              // NaN parameter
        "--type 1 --beta -1",                // out of range
        "--type 3",                          // unknown type
        "--type 1 --num 1 --den 1,1",        // both forms
        "--num 1 --den 1,1 --band 2,1",      // empty band
        "--num 1 --den 1,1 --alpha 2"}) {    // parameter without --type
    const auto r = run_command(verify() + " filter " + args + " --report " + report);
    INFO(args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("error") != std::string::npos);
    CHECK(r.err.find('\n') == r.err.size() - 1);  // one line
  }
  CHECK_FALSE(std::filesystem::exists(report));
}

TEST_CASE("ermcsi-verify filter --report writes the Markdown and its SVGs", "[cli][verify]") {
  const std::string dir = "/tmp/ermcsi-verify-cli-report";
  std::filesystem::remove_all(dir);
  const auto r = run_command(verify() + " filter --type 2 --band 0,50 --report " + dir + "/filters-type2.md");
  REQUIRE(r.exit_code == 1);
  const std::string md = ermcsi_test::slurp(dir + "/filters-type2.md");
  CHECK(md.find("ermcsi-verify filter --type 2 --band 0,50 --report") != std::string::npos);
  CHECK(md.find("does NOT hold") != std::string::npos);
  CHECK(md.find("Band-restricted") != std::string::npos);
  // The band is judged against the paper-noise scenario's noise and reference model.
  CHECK(md.find("scenario paper-noise (Fig. 8)") != std::string::npos);
  CHECK(md.find("nan") == std::string::npos);
  // The footer names the commit and the command that regenerate the report.
  CHECK(md.find("**Generated by ermcsi") != std::string::npos);
  const std::string tail =
      "```\nermcsi-verify filter --type 2 --band 0,50 --report " + dir + "/filters-type2.md\n```\n";
  CHECK(md.size() > tail.size());
  CHECK(md.compare(md.size() - tail.size(), tail.size(), tail) == 0);
  for (const char* svg : {"filters-type2-G_P-nyquist.svg", "filters-type2-G_P-re-inv.svg",
                          "filters-type2-G_F-s-eps0-nyquist.svg", "filters-type2-G_F-s-eps0-re-inv.svg",
                          "filters-type2-bode.svg"}) {
    INFO(svg);
    const std::string text = ermcsi_test::slurp(dir + "/figures/" + svg);
    CHECK(text.rfind("<svg", 0) == 0);
    CHECK(md.find(std::string("figures/") + svg) != std::string::npos);
  }
}

TEST_CASE("ermcsi-verify filter: type 2 at Fig. 6(c)'s γ = 0.04 fails inside the 50 rad/s band",
          "[cli][verify]") {
  // Re G_P(jω) = β(1 − γ²ω²)/|D|² < 0 exactly for ω > 1/γ = 25 rad/s.
  const auto r = run_command(verify() + " filter --type 2 --gamma 0.04 --band 0,50 --json");
  REQUIRE(r.exit_code == 1);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["filters"][0]["osp"] == false);
  CHECK(j["filters"][0]["band"]["osp"] == false);
  CHECK(j["filters"][0]["negative_real_bands"][0][0].get<double>() == Approx(25.0).epsilon(1e-12));
}

TEST_CASE("ermcsi-verify spr: the paper's design triple and matrix files", "[cli][verify]") {
  // Default design (m = 2, t_s = 0.3 s, ζ = 1, d = 1): per joint g = (c2 s + c1)/(s + ω_n)²,
  // c1 = 1/ω_n, c2 = d/ω_n², Re g = (c1ω_n² + ((2d − 1)/ω_n) x)/|D|² > 0: SPR, exit 0, and
  // lim ω² Re g = (2d − 1)/ω_n = 0.075.
  auto r = run_command(verify() + " spr --json");
  REQUIRE(r.exit_code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["spr"] == true);
  CHECK(j["decoupled"] == true);
  CHECK(j["agree"] == true);
  REQUIRE(j["channels"].size() == 2);
  CHECK(j["matrix_check"]["limit_min_eig"].get<double>() == Approx(0.075).epsilon(1e-9));
  // d = 1/2 exactly (only reachable through matrix files; the design refuses d <= 0.5): the
  // ω² Re g limit is 0, the boundary: not SPR, exit 1, by both checks.
  const std::string dir = "/tmp/ermcsi-verify-cli-spr";
  std::filesystem::create_directories(dir);
  const double wn = 4.0 / 0.3;
  {
    FILE* a = std::fopen((dir + "/A.txt").c_str(), "w");
    std::fprintf(a, "0 1\n%.17g %.17g\n", -wn * wn, -2 * wn);
    std::fclose(a);
    FILE* b = std::fopen((dir + "/B.txt").c_str(), "w");
    std::fprintf(b, "0\n1\n");
    std::fclose(b);
    FILE* c = std::fopen((dir + "/C.txt").c_str(), "w");
    std::fprintf(c, "%.17g %.17g\n", 1 / wn, 0.5 / (wn * wn));
    std::fclose(c);
  }
  r = run_command(verify() + " spr --json --A " + dir + "/A.txt --B " + dir + "/B.txt --C " + dir + "/C.txt");
  REQUIRE(r.exit_code == 1);
  j = nlohmann::json::parse(r.out);
  CHECK(j["spr"] == false);
  CHECK(j["channels"][0]["spr"] == false);
  // Bad input: a missing matrix file, mixed flags, d out of range.
  CHECK(run_command(verify() + " spr --A " + dir + "/A.txt").exit_code == 2);
  CHECK(run_command(verify() + " spr --d 2 --A " + dir + "/A.txt --B " + dir + "/B.txt --C " + dir + "/C.txt")
            .exit_code == 2);
  CHECK(run_command(verify() + " spr --d 0.4").exit_code == 2);
  CHECK(run_command(verify() + " spr --A /nonexistent --B " + dir + "/B.txt --C " + dir + "/C.txt").exit_code == 2);
}

TEST_CASE("ermcsi-verify spr --json: a matrix file name that is not UTF-8 still gives valid JSON",
          "[cli][verify]") {
  // Linux file names are bytes; the JSON's "source" names the files and must stay UTF-8, so the
  // byte 0xff is written as U+FFFD (it made the dump throw: exit 1 with a JSON exception).
  const std::string dir = "/tmp/ermcsi-verify-cli-latin1-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string a = dir + "/A\xff.txt";
  for (const auto& [path, text] : {std::pair<std::string, const char*>{a, "0 1\n-4 -4\n"},
                                   {dir + "/B.txt", "0\n1\n"},
                                   {dir + "/C.txt", "1 1\n"}}) {
    FILE* f = std::fopen(path.c_str(), "w");
    REQUIRE(f != nullptr);
    std::fputs(text, f);
    std::fclose(f);
  }
  // A = [0 1; -4 -4], B = [0; 1], C = [1 1]: g = (s + 1)/(s + 2)², Re g > 0 and ω² Re g -> 3:
  // SPR, exit 0.
  const auto r = run_command(verify() + " spr --json --A '" + a + "' --B " + dir + "/B.txt --C " +
                             dir + "/C.txt");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["spr"] == true);
  CHECK(j["source"].get<std::string>().find("A\xef\xbf\xbd.txt") != std::string::npos);
  std::filesystem::remove_all(dir);
}
