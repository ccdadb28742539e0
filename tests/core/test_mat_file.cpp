// MAT-files through libmatio: write_mat_file / read_mat_* round trips in v5 and v7.3 (where this
// libmatio has HDF5), MATLAB's column-major layout checked with matio's own reader, and every
// refusal (missing file, missing variable, wrong class, complex, wrong shape, non-finite) as one
// line naming FILE.mat:VARIABLE. Variables of classes ermcsi never writes (char, complex, 3-D,
// single, int32) are made with the matio C API directly.
#include <catch2/catch.hpp>
#include <unistd.h>
#include <matio.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "ermcsi/core/mat_file.h"
#include "ermcsi/core/parse.h"

using namespace ermcsi;
namespace fs = std::filesystem;

namespace {

// Per process: the directory is emptied first, which must not hit another build's suite
// running the same test at the same time on a shared machine.
fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ermcsi-mat-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<MatVersion> versions() {
  std::vector<MatVersion> v = {MatVersion::kV5};
  if (mat_version_supported(MatVersion::kV73))
    v.push_back(MatVersion::kV73);
  else
    WARN("this libmatio cannot write MAT-file v7.3 (no HDF5): the v7.3 round trip is skipped");
  return v;
}

// A file with variables of classes and shapes ermcsi's writer never produces.
void write_odd_variables(const std::string& path) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  REQUIRE(mat != nullptr);
  const auto put = [&](matvar_t* v) {
    REQUIRE(v != nullptr);
    REQUIRE(Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) == 0);
    Mat_VarFree(v);
  };
  size_t d2[2] = {1, 5};
  char text[] = "hello";
  put(Mat_VarCreate("name", MAT_C_CHAR, MAT_T_UINT8, 2, d2, text, 0));
  double re[2] = {1, 2}, im[2] = {0, 1};
  mat_complex_split_t z = {re, im};
  size_t d12[2] = {1, 2};
  put(Mat_VarCreate("z", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d12, &z, MAT_F_COMPLEX));
  double cube[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  size_t d3[3] = {2, 2, 2};
  put(Mat_VarCreate("cube", MAT_C_DOUBLE, MAT_T_DOUBLE, 3, d3, cube, 0));
  float single[4] = {0.5f, -4.0f, 1.0f, 0.25f};  // exactly representable in float and double
  size_t d22[2] = {2, 2};
  put(Mat_VarCreate("S", MAT_C_SINGLE, MAT_T_SINGLE, 2, d22, single, 0));
  mat_int32_t ints[2] = {1, 2};
  put(Mat_VarCreate("n", MAT_C_INT32, MAT_T_INT32, 2, d12, ints, 0));
  size_t d0[2] = {0, 0};
  put(Mat_VarCreate("empty", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d0, nullptr, 0));
  double bad[2] = {1, std::numeric_limits<double>::quiet_NaN()};
  put(Mat_VarCreate("bad", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d12, bad, 0));
  REQUIRE(Mat_Close(mat) == 0);
}

int open_descriptors() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

}  // namespace

TEST_CASE("parse_mat_reference splits FILE.mat:VARIABLE and leaves other text alone",
          "[core][mat]") {
  auto a = parse_mat_reference("dir.mat/model.MAT:Abar_2");
  REQUIRE(a.ok());
  REQUIRE(a->has_value());
  CHECK((*a)->file == "dir.mat/model.MAT");
  CHECK((*a)->variable == "Abar_2");
  for (const char* plain : {"identity", "paper", "abar.txt", "C:/x/abar.txt", "mat:A"}) {
    auto p = parse_mat_reference(plain);
    REQUIRE(p.ok());
    CHECK_FALSE(p->has_value());
  }
  for (const char* bad : {"model.mat", "model.mat:", "model.mat:2A", "model.mat:A-B"}) {
    auto p = parse_mat_reference(bad);
    INFO(bad);
    REQUIRE_FALSE(p.ok());
    CHECK(p.error().code == ErrorCode::kInvalidInput);
    CHECK_THAT(p.message(), Catch::Contains("model.mat"));
  }
}

TEST_CASE("write_mat_file and read_mat_* round-trip matrices and strings bit for bit",
          "[core][mat]") {
  const fs::path dir = temp_dir("roundtrip");
  Eigen::MatrixXd A(3, 2);
  A << 0.1, -2.5e-300, 1.0 / 3.0, 7e300, -0.0, 42;  // extremes: a round trip must not round
  const Eigen::MatrixXd row = Eigen::RowVectorXd::LinSpaced(5, -1.0, 1.0);
  const std::vector<std::string> names = {"t", "theta1", "", "KF_1_2"};
  for (MatVersion v : versions()) {
    const std::string path = (dir / ("rt-v" + to_string(v) + ".mat")).string();
    REQUIRE(write_mat_file(path, {{"A", A}, {"row", row}, {"names", names}}, v).ok());
    auto a = read_mat_matrix({path, "A"});
    REQUIRE(a.ok());
    CHECK(a->rows() == 3);
    CHECK(a->cols() == 2);
    CHECK(*a == A);
    CHECK(std::signbit((*a)(2, 0)));  // −0 stays −0
    auto r = read_mat_vector({path, "row"});
    REQUIRE(r.ok());
    CHECK(*r == std::vector<double>(row.data(), row.data() + row.size()));
    auto s = read_mat_strings({path, "names"});
    INFO("v" << to_string(v) << ": " << (s.ok() ? std::string("ok") : s.message()));
    REQUIRE(s.ok());
    CHECK(*s == names);
    // The parse.h entry point every matrix flag uses reads the same variable.
    auto via_parse = read_matrix_file(path + ":A");
    REQUIRE(via_parse.ok());
    CHECK(*via_parse == A);
    for (const auto& e : fs::directory_iterator(dir))
      CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
    // The temporary file (mkstemp: 0600) is made shareable, 0644, before it is flushed and
    // renamed over the target.
    CHECK((fs::status(path).permissions() & fs::perms::all) ==
          (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
           fs::perms::others_read));
  }
}

TEST_CASE("the MAT-file holds MATLAB's column-major layout (read back with matio itself)",
          "[core][mat]") {
  const std::string path = (temp_dir("layout") / "m.mat").string();
  Eigen::MatrixXd M(2, 3);
  M << 11, 12, 13, 21, 22, 23;
  REQUIRE(write_mat_file(path, {{"M", M}}).ok());
  mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  REQUIRE(mat != nullptr);
  matvar_t* v = Mat_VarRead(mat, "M");
  REQUIRE(v != nullptr);
  CHECK(v->class_type == MAT_C_DOUBLE);
  REQUIRE(v->rank == 2);
  CHECK(v->dims[0] == 2);
  CHECK(v->dims[1] == 3);
  const double* d = static_cast<const double*>(v->data);
  CHECK(d[0] == 11);
  CHECK(d[1] == 21);  // M(2,1) right after M(1,1): columns are contiguous, as in MATLAB
  CHECK(d[2] == 12);
  CHECK(d[5] == 23);
  Mat_VarFree(v);
  Mat_Close(mat);
}

TEST_CASE("read_mat_matrix refuses what is no real finite 2-D matrix, naming FILE:VAR",
          "[core][mat]") {
  const fs::path dir = temp_dir("refuse");
  const std::string path = (dir / "odd.mat").string();
  write_odd_variables(path);
  const auto refusal = [&](const std::string& var, const std::string& expected) {
    auto m = read_mat_matrix({path, var});
    INFO(var << ": " << (m.ok() ? std::string("accepted") : m.message()));
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().code == ErrorCode::kInvalidInput);
    CHECK_THAT(m.message(), Catch::Contains(path + ":" + var + ": "));
    CHECK_THAT(m.message(), Catch::Contains(expected));
    CHECK(m.message().find('\n') == std::string::npos);
  };
  refusal("name", "is a 1x5 char array, expected a real double matrix");
  refusal("z", "is complex, expected a real double matrix");
  refusal("cube", "is 2x2x2 (3 dimensions)");
  refusal("n", "integer array, expected a real double matrix");
  refusal("empty", "is empty");
  refusal("bad", "entry (1, 2) is nan, expected finite numbers");
  refusal("missing", "no variable 'missing'");
  refusal("missing", "name, z, cube, S, n, empty, bad");  // the message lists what is there

  auto s = read_mat_matrix({path, "S"});  // single is accepted and widened exactly
  REQUIRE(s.ok());
  Eigen::MatrixXd expected(2, 2);
  expected << 0.5, 1.0, -4.0, 0.25;
  CHECK(*s == expected);
  auto not_vector = read_mat_vector({path, "S"});
  REQUIRE_FALSE(not_vector.ok());
  CHECK_THAT(not_vector.message(), Catch::Contains("is 2x2, expected a vector (1xN or Nx1)"));
  auto not_cell = read_mat_strings({path, "S"});
  REQUIRE_FALSE(not_cell.ok());
  CHECK_THAT(not_cell.message(), Catch::Contains("expected a cell array of strings"));
}

TEST_CASE("a missing file or a file that is no MAT-file is an I/O error naming FILE:VAR",
          "[core][mat]") {
  const fs::path dir = temp_dir("io");
  auto missing = read_mat_matrix({(dir / "none.mat").string(), "A"});
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().code == ErrorCode::kIoError);
  CHECK_THAT(missing.message(), Catch::Contains("none.mat:A: cannot open"));
  CHECK_THAT(missing.message(), Catch::Contains("no such file"));
  const fs::path text = dir / "text.mat";
  std::ofstream(text) << "0 1\n-4 -4\n";
  auto not_mat = read_mat_matrix({text.string(), "A"});
  REQUIRE_FALSE(not_mat.ok());
  CHECK_THAT(not_mat.message(), Catch::Contains("text.mat:A: "));
  CHECK_THAT(not_mat.message(), Catch::Contains("cannot be read as a MAT-file"));
  auto coeffs = read_coefficient_argument((dir / "none.mat:num").string(), "--num");
  REQUIRE_FALSE(coeffs.ok());
  CHECK_THAT(coeffs.message(), Catch::StartsWith("--num: "));
  CHECK_THAT(coeffs.message(), Catch::Contains("none.mat:num"));
  auto text_list = read_coefficient_argument("[1 2 100]", "--den");  // plain text still parses
  REQUIRE(text_list.ok());
  CHECK(*text_list == std::vector<double>{1, 2, 100});
}

TEST_CASE("write_mat_file refuses bad names and values and leaves nothing behind",
          "[core][mat]") {
  const fs::path dir = temp_dir("write-refuse");
  const std::string path = (dir / "out.mat").string();
  const Eigen::MatrixXd ok = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd nan = ok;
  nan(1, 0) = std::nan("");
  const std::vector<std::vector<MatVariable>> bad = {
      {{"1x", ok}}, {{"A", ok}, {"A", ok}}, {{"A", nan}}, {{"s", std::vector<std::string>{"θ"}}}};
  for (const auto& vars : bad) {
    const Status s = write_mat_file(path, vars);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().code == ErrorCode::kInvalidInput);
    CHECK_THAT(s.error().message, Catch::Contains("out.mat"));
  }
  CHECK(fs::is_empty(dir));
  // A directory in the way of the file: an I/O error, and the directory is left as it was.
  fs::create_directories(dir / "taken.mat");
  const Status s = write_mat_file((dir / "taken.mat").string(), {{"A", ok}});
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().code == ErrorCode::kIoError);
  CHECK(fs::is_empty(dir / "taken.mat"));
}

TEST_CASE("every matio handle is closed, on success and on every refusal", "[core][mat]") {
  const fs::path dir = temp_dir("handles");
  const std::string path = (dir / "odd.mat").string();
  write_odd_variables(path);
  const int before = open_descriptors();
  for (int k = 0; k < 50; ++k) {
    for (const char* var : {"name", "z", "cube", "n", "empty", "bad", "missing", "S"})
      (void)read_mat_matrix({path, var});
    (void)read_mat_strings({path, "S"});
    (void)write_mat_file((dir / "w.mat").string(), {{"A", Eigen::MatrixXd::Ones(2, 2)}});
    (void)write_mat_file((dir / "w.mat").string(), {{"1x", Eigen::MatrixXd::Ones(2, 2)}});
  }
  CHECK(open_descriptors() == before);
}
