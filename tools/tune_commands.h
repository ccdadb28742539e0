// Subcommands of `ermcsi-tune`, one file each: `simulate` (tune_simulate_cmd.cpp) and `run`
// (tune_run_cmd.cpp). Each registers its subcommand on `app` and returns the function that runs
// it after parsing; `command` is the full command line for reports.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace ermcsi::cli {

std::function<int()> add_simulate_command(CLI::App& app, const std::string& command);
std::function<int()> add_run_command(CLI::App& app, const std::string& command);
std::function<int()> add_robot_report_command(CLI::App& app, const std::string& command);
std::function<int()> add_campaign_command(CLI::App& app, const std::string& command);

}  // namespace ermcsi::cli
