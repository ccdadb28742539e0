// ermcsi-tune: simulate the closed loop (`simulate`, issue 4) and tune controller parameters
// (`run`, issue 5). Thin main: each subcommand lives in its own file (tune_commands.h).
#include <vector>

#include "cli_common.h"
#include "tune_commands.h"

int main(int argc, char** argv) {
  using namespace ermcsi::cli;
  CLI::App app{"ermcsi-tune: simulate and tune generalized Er-MCSI controllers"};
  app.require_subcommand(1);
  const std::string command = command_line(argc, argv);
  std::vector<std::pair<CLI::App*, std::function<int()>>> subs;
  subs.emplace_back(nullptr, add_simulate_command(app, command));
  subs.back().first = app.get_subcommands({}).back();
  subs.emplace_back(nullptr, add_campaign_command(app, command));
  subs.back().first = app.get_subcommands({}).back();
#ifdef ERMCSI_HAVE_TUNE_RUN
  subs.emplace_back(nullptr, add_run_command(app, command));
  subs.back().first = app.get_subcommands({}).back();
  subs.emplace_back(nullptr, add_robot_report_command(app, command));
  subs.back().first = app.get_subcommands({}).back();
#endif
  return run_main("ermcsi-tune", app, argc, argv, [&]() {
    for (auto& [sub, fn] : subs)
      if (sub->parsed()) return fn();
    return static_cast<int>(kExitBadInput);
  });
}
