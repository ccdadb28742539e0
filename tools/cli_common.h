// Shared plumbing of the three CLIs: exit codes, one-line errors, the regeneration command
// recorded in reports, and a main() wrapper that turns every exception into a clean exit.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <initializer_list>
#include <string>

#include "ermcsi/core/status.h"

namespace ermcsi::cli {

/// Exit codes of every tool.
enum ExitCode : int {
  kExitOk = 0,                  ///< success; every verification passed
  kExitVerificationFailed = 1,  ///< ran fine, but a verification said no (e.g. not SPR / not OSP)
  kExitBadInput = 2,            ///< bad flag, file or value; nothing was written
  kExitInterrupted = 130,       ///< Ctrl-C; what was done is saved
};

/// Maps an error to the tool's exit code.
int exit_code_for(const Error& error);

/// Prints "<tool>: error: <message>" on stderr as one line and returns the exit code.
int report_error(const std::string& tool, const Error& error);

/// The command line as the user typed it, shell-quoted, with the program's base name
/// (e.g. "ermcsi-design synthesize --dof 3"); reports cite it as the regeneration command.
std::string command_line(int argc, char** argv);

/// What `<tool> --version` prints: the tool, the ermcsi version and git commit, and the versions
/// of the libraries it was built with (SUNDIALS and NLopt as loaded at run time), e.g.
///   ermcsi-design 0.2.0 (commit 17bfc56a1b2c)
///   Eigen 3.4.0, SUNDIALS 6.4.1, Ceres 2.1.0, NLopt 2.7.1, fmt 9.1.0, ...
std::string version_text(const std::string& tool);

/// A CLI11 check for unsigned options (seeds): decimal digits only, at most 2^64 − 1. CLI11's own
/// conversion would turn "-1" into 2^64 − 1, clamp overflow and read "010" as octal.
CLI::Validator unsigned_integer();

/// An error "<flag>: <reason>" for the first of `flags` given on `sub`; Ok when none is. For flags
/// that do not apply to the chosen controller or mode: they are refused, never ignored.
Status reject_flags(const CLI::App& sub, std::initializer_list<const char*> flags,
                    const std::string& reason);

/// Runs `body` (which sets up and parses `app` and does the work), mapping CLI11 parse errors
/// to exit 2 and any escaping exception to a one-line message (exit 2 for std::invalid_argument
/// style input problems, 1 otherwise). Never lets an exception terminate the process. Adds
/// `--version` (version_text, exit 0) to `app`. A mistyped subcommand or flag is named with the
/// closest known one ("unknown flag '--kpp' for simulate (did you mean '--kp'?)"), exit 2.
int run_main(const std::string& tool, CLI::App& app, int argc, char** argv,
             const std::function<int()>& body);

}  // namespace ermcsi::cli
