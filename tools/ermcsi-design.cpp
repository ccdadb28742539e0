// Placeholder main replaced by the design CLI (issue 2).
#include "cli_common.h"
int main(int argc, char** argv) {
  CLI::App app{"ermcsi-design"};
  return ermcsi::cli::run_main("ermcsi-design", app, argc, argv, [] { return 0; });
}
