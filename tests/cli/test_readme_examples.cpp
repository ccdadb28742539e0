// The README's config examples are documentation users copy: each ```toml block must load and run
// with the tool it is written for.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>

#include "support/run_command.h"

using ermcsi_test::run_command;
using ermcsi_test::slurp;
using ermcsi_test::tool;

TEST_CASE("every TOML example of the README runs", "[cli][readme][long]") {
  const std::string readme = slurp(std::string(ERMCSI_SOURCE_DIR) + "/README.md");
  const std::regex block("```toml\n([\\s\\S]*?)```");
  const auto dir = std::filesystem::temp_directory_path() / "ermcsi-readme";
  std::filesystem::create_directories(dir);
  int n = 0;
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), block);
       it != std::sregex_iterator(); ++it, ++n) {
    const std::string text = (*it)[1];
    const auto path = dir / ("example" + std::to_string(n) + ".toml");
    std::ofstream(path) << text;
    std::string command;
    if (text.find("\n[campaign]") != std::string::npos)
      command = tool("ermcsi-tune") + " campaign --samples 2 --duration 0.3 --config " + path.string();
    else if (text.find("[design]") != std::string::npos)
      command = tool("ermcsi-design") + " synthesize --config " + path.string();
    else if (text.find("[tune]") != std::string::npos)
      command = tool("ermcsi-tune") + " run --config " + path.string() +
                " --max-evals 2 --no-report --no-pid-baseline";
    else
      command = tool("ermcsi-tune") + " simulate --duration 0.3 --config " + path.string();
    const auto r = run_command(command);
    INFO(command << "\n" << r.err);
    CHECK(r.exit_code == 0);
  }
  CHECK(n >= 3);
}
