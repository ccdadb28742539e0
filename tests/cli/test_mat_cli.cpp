// The MATLAB round trip through the real executables: FILE.mat:VARIABLE wherever a matrix or a
// coefficient list is read (--abar, --q, --A/--B/--C, --num/--den) gives exactly the result of the
// same numbers as text, and `synthesize --mat` / `simulate --mat` write what --json / --csv say.
// The MAT-files are written and read by libmatio (write_mat_file / read_mat_*), v5 and, where
// this libmatio has HDF5, v7.3.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ermcsi/core/mat_file.h"
#include "support/run_command.h"

using namespace ermcsi;
using ermcsi_test::run_command;
using ermcsi_test::tool;
namespace fs = std::filesystem;

namespace {

// Per process: the directory is emptied first, which must not hit another build's suite
// running the same test at the same time on a shared machine.
fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ermcsi-mat-cli-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Eigen::MatrixXd from_json(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.at(0).size());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = rows.at(i).at(j).get<double>();
  return m;
}

std::vector<MatVersion> versions() {
  std::vector<MatVersion> v = {MatVersion::kV5};
  if (mat_version_supported(MatVersion::kV73))
    v.push_back(MatVersion::kV73);
  else
    WARN("this libmatio cannot write MAT-file v7.3 (no HDF5): v7.3 inputs are skipped");
  return v;
}

nlohmann::json run_json(const std::string& command) {
  const auto r = run_command(command);
  INFO(command << "\n" << r.err);
  REQUIRE(r.exit_code == 0);
  return nlohmann::json::parse(r.out);
}

// Exit 2, one line on stderr holding every piece, nothing on stdout.
void expect_refusal(const std::string& command, const std::vector<std::string>& pieces) {
  const auto r = run_command(command);
  INFO(command << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  for (const std::string& p : pieces) CHECK_THAT(r.err, Catch::Contains(p));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(r.out.empty());
}

}  // namespace

TEST_CASE("synthesize --abar/--q FILE.mat:VAR equals the same matrices as text files",
          "[cli][mat]") {
  const fs::path dir = temp_dir("design-in");
  Eigen::MatrixXd A(2, 2), Q(2, 2);
  A << 0, 1, -100, -2;  // s² + 2s + 100
  Q << 2, 0.5, 0.5, 1;
  std::ofstream(dir / "a.txt") << "0 1\n-100 -2\n";
  std::ofstream(dir / "q.txt") << "2 0.5\n0.5 1\n";
  const std::string base = tool("ermcsi-design") + " synthesize --json --dof 1 ";
  const auto text = run_json(base + "--abar " + (dir / "a.txt").string() + " --q " +
                             (dir / "q.txt").string());
  for (MatVersion v : versions()) {
    const std::string mat = (dir / ("in-v" + to_string(v) + ".mat")).string();
    REQUIRE(write_mat_file(mat, {{"Abar", A}, {"Q", Q}}, v).ok());
    const auto j = run_json(base + "--abar " + mat + ":Abar --q " + mat + ":Q");
    CHECK(from_json(j["Abar"]) == A);
    CHECK(j["P"] == text["P"]);  // bit-identical: the same doubles reach the same solver
    CHECK(j["C_E"] == text["C_E"]);
  }
}

TEST_CASE("synthesize --mat writes Abar, Bbar, B_E, Q, P, C_E as --json prints them",
          "[cli][mat]") {
  const fs::path dir = temp_dir("design-out");
  const std::string mat = (dir / "design.mat").string();
  const auto j = run_json(tool("ermcsi-design") + " synthesize --json --mat " + mat);
  for (const char* name : {"Abar", "Bbar", "B_E", "Q", "P", "C_E"}) {
    auto m = read_mat_matrix({mat, name});
    INFO(name);
    REQUIRE(m.ok());
    CHECK(*m == from_json(j[name]));  // JSON carries doubles round-trip exact
  }
  CHECK(from_json(j["C_E"]).rows() == 2);
  CHECK(from_json(j["C_E"]).cols() == 4);
}

TEST_CASE("verify filter --num/--den and spr --A/--B/--C read FILE.mat:VAR", "[cli][mat]") {
  const fs::path dir = temp_dir("verify");
  const std::string mat = (dir / "sys.mat").string();
  Eigen::MatrixXd num(1, 2), den(3, 1), A(2, 2), B(2, 1), C(1, 2);
  num << 1, 2;
  den << 1, 3, 2;  // a column vector is a vector too
  A << 0, 1, -4, -4;
  B << 0, 1;
  C << 3, 1;  // G = (s + 3)/(s + 2)²: SPR
  REQUIRE(write_mat_file(mat, {{"num", num}, {"den", den}, {"A", A}, {"B", B}, {"C", C}}).ok());
  const std::string verify = tool("ermcsi-verify");
  const auto text_filter = run_command(verify + " filter --json --num 1,2 --den 1,3,2");
  const auto mat_filter =
      run_command(verify + " filter --json --num " + mat + ":num --den " + mat + ":den");
  CHECK(mat_filter.exit_code == text_filter.exit_code);
  CHECK(mat_filter.out == text_filter.out);
  CHECK_FALSE(mat_filter.out.empty());
  std::ofstream(dir / "a.txt") << "0 1\n-4 -4\n";
  std::ofstream(dir / "b.txt") << "0\n1\n";
  std::ofstream(dir / "c.txt") << "3 1\n";
  const auto text_spr = run_command(verify + " spr --A " + (dir / "a.txt").string() + " --B " +
                                    (dir / "b.txt").string() + " --C " + (dir / "c.txt").string());
  const auto mat_spr = run_command(verify + " spr --A " + mat + ":A --B " + mat + ":B --C " + mat + ":C");
  INFO(mat_spr.err);
  CHECK(mat_spr.exit_code == 0);
  CHECK(text_spr.exit_code == 0);
  // The first line names the sources; the verdicts after it must be identical.
  const auto after_first_line = [](const std::string& s) { return s.substr(s.find('\n') + 1); };
  CHECK_THAT(mat_spr.out, Catch::Contains("sys.mat:A"));
  CHECK(after_first_line(mat_spr.out) == after_first_line(text_spr.out));
  CHECK_THAT(mat_spr.out, Catch::Contains("result: SPR"));
}

TEST_CASE("simulate --mat holds the CSV's columns and numbers with their units", "[cli][mat]") {
  const fs::path dir = temp_dir("simulate");
  const std::string mat = (dir / "run.mat").string(), csv = (dir / "run.csv").string();
  const auto r = run_command(tool("ermcsi-tune") + " simulate --controller type1 --duration 0.05 "
                             "--csv " + csv + " --mat " + mat);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  // The CSV header is "name [unit],...": the .mat keeps names and units apart.
  std::vector<std::string> csv_columns, csv_units;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) {
    const auto open = c.find(" [");
    csv_columns.push_back(c.substr(0, open));
    csv_units.push_back(open == std::string::npos ? "" : c.substr(open + 2, c.size() - open - 3));
  }
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  auto columns = read_mat_strings({mat, "columns"});
  auto units = read_mat_strings({mat, "units"});
  auto table = read_mat_matrix({mat, "trajectory"});
  REQUIRE(columns.ok());
  REQUIRE(units.ok());
  REQUIRE(table.ok());
  CHECK(*columns == csv_columns);
  CHECK(*units == csv_units);
  REQUIRE(units->size() == columns->size());
  CHECK((*units)[0] == "s");
  for (std::size_t c = 0; c < columns->size(); ++c) {
    const std::string& name = (*columns)[c];
    const std::string& unit = (*units)[c];
    if (name.rfind("theta", 0) == 0 || name[0] == 'r') CHECK(unit == "rad");
    if (name.rfind("dtheta", 0) == 0) CHECK(unit == "rad/s");
    if (name[0] == 'u') CHECK(unit == "N m");
  }
  REQUIRE(table->rows() == static_cast<Eigen::Index>(rows.size()));
  REQUIRE(table->cols() == static_cast<Eigen::Index>(csv_columns.size()));
  for (Eigen::Index k = 0; k < table->rows(); ++k)
    for (Eigen::Index c = 0; c < table->cols(); ++c)
      REQUIRE((*table)(k, c) == rows[k][c]);  // %.17g in the CSV is exact
}

TEST_CASE("FILE.mat:VAR refusals name the file, the variable and what is expected, exit 2",
          "[cli][mat]") {
  const fs::path dir = temp_dir("refuse");
  const std::string mat = (dir / "m.mat").string();
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -4, -4;
  REQUIRE(write_mat_file(mat, {{"A", A}, {"names", std::vector<std::string>{"a", "b"}}}).ok());
  const std::string design = tool("ermcsi-design") + " synthesize --dof 1 --abar ";
  expect_refusal(design + mat + ":X", {"--abar", mat + ":X", "no variable 'X'", "A, names"});
  expect_refusal(design + mat + ":names",
                 {"--abar", mat + ":names", "cell array, expected a real double matrix"});
  expect_refusal(design + (dir / "none.mat:A").string(), {"none.mat:A", "no such file"});
  expect_refusal(tool("ermcsi-verify") + " filter --num " + mat + ":A --den 1,1",
                 {"--num", mat + ":A", "is 2x2, expected a vector"});
  const std::string out = (dir / "never.mat").string();
  expect_refusal(tool("ermcsi-design") + " synthesize --zeta 0 --mat " + out, {"zeta"});
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("TOML abar/q = \"FILE.mat:VAR\" resolve FILE against the config's directory",
          "[cli][mat]") {
  const fs::path dir = temp_dir("toml");
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, -100, -2;
  REQUIRE(write_mat_file((dir / "model.mat").string(),
                         {{"Abar", A}, {"Q", Eigen::MatrixXd::Identity(2, 2)}}).ok());
  std::ofstream(dir / "d.toml") << "[design]\ndof = 1\nabar = \"model.mat:Abar\"\nq = \"model.mat:Q\"\n";
  std::ofstream(dir / "bad.toml") << "[design]\ndof = 1\nabar = \"model.mat:Nope\"\n";
  const std::string design = tool("ermcsi-design") + " synthesize --json --config ";
  // from another working directory: the path is the config's, not the caller's
  const auto j = run_json("cd / && " + design + (dir / "d.toml").string());
  CHECK(from_json(j["Abar"]) == A);
  CHECK(from_json(j["Q"]) == Eigen::MatrixXd::Identity(2, 2));
  expect_refusal(design + (dir / "bad.toml").string(),
                 {"design.abar", "model.mat:Nope", "no variable 'Nope'", "Abar, Q"});
}
