// AtomicFileWriter: the file appears whole at Commit() or not at all, and no temporary is left.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "ermcsi/core/file_io.h"

namespace fs = std::filesystem;

namespace {
int leftovers(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().string().find(".tmp-") != std::string::npos;
  return n;
}
}  // namespace

TEST_CASE("AtomicFileWriter: appended pieces land whole at Commit, an abandoned writer leaves the old file",
          "[core][io]") {
  const fs::path dir = fs::temp_directory_path() / "ermcsi-atomic-writer";
  fs::remove_all(dir);
  const std::string path = (dir / "sub" / "out.csv").string();
  {
    ermcsi::AtomicFileWriter w;
    REQUIRE(w.Open(path).ok());  // creates dir/sub
    REQUIRE(w.Append("a,b\n").ok());
    REQUIRE(w.Append("").ok());
    REQUIRE(w.Append("1,2\n").ok());
    CHECK(!fs::exists(path));  // nothing visible before Commit
    REQUIRE(w.Commit().ok());
    CHECK(!w.Append("x").ok());  // closed after Commit
    CHECK(!w.Commit().ok());
  }
  CHECK(*ermcsi::read_text_file(path) == "a,b\n1,2\n");
  {
    ermcsi::AtomicFileWriter w;
    REQUIRE(w.Open(path).ok());
    REQUIRE(w.Append("half").ok());
  }  // destroyed without Commit: an error path
  CHECK(*ermcsi::read_text_file(path) == "a,b\n1,2\n");
  CHECK(leftovers(dir / "sub") == 0);
  ermcsi::AtomicFileWriter never_opened;
  CHECK(!never_opened.Append("x").ok());
  CHECK(!ermcsi::AtomicFileWriter().Open((dir / "sub" / "out.csv" / "inside").string()).ok());
  fs::remove_all(dir);
}
