#include "cli_common.h"

#include <ceres/version.h>
#include <fmt/format.h>
#include <nlopt.h>
#include <sundials/sundials_version.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <charconv>
#include <clocale>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>

#include "ermcsi/core/suggest.h"
#include "ermcsi/core/mat_file.h"
#include "ermcsi/version.h"

namespace ermcsi::cli {

int exit_code_for(const Error& error) {
  switch (error.code) {
    case ErrorCode::kInvalidInput:
    case ErrorCode::kIoError: return kExitBadInput;
    case ErrorCode::kInterrupted: return kExitInterrupted;
    case ErrorCode::kNumericalFailure:
    case ErrorCode::kTimeLimit: return kExitVerificationFailed;
  }
  return kExitBadInput;
}

int report_error(const std::string& tool, const Error& error) {
  std::string line = error.message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::fprintf(stderr, "%s: error: %s\n", tool.c_str(), line.c_str());
  return exit_code_for(error);
}

namespace {
std::string shell_quote(const std::string& arg) {
  const bool plain = !arg.empty() && arg.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789-_=./,:+@%") == std::string::npos;
  if (plain) return arg;
  std::string q = "'";
  for (char c : arg) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}
}  // namespace

std::string command_line(int argc, char** argv) {
  std::string line = argc > 0 ? std::filesystem::path(argv[0]).filename().string() : "ermcsi";
  for (int i = 1; i < argc; ++i) line += " " + shell_quote(argv[i]);
  return line;
}

std::string version_text(const std::string& tool) {
  std::array<char, 64> sundials{};
  if (SUNDIALSGetVersion(sundials.data(), static_cast<int>(sundials.size())) != 0)
    sundials = {'?'};
  int nlopt_major = 0, nlopt_minor = 0, nlopt_bugfix = 0;
  nlopt_version(&nlopt_major, &nlopt_minor, &nlopt_bugfix);
  return fmt::format(
      "{} {} (commit {})\n"
      "Eigen {}.{}.{}, SUNDIALS {}, Ceres {}, NLopt {}.{}.{}, fmt {}.{}.{}, orocos_kdl {}, "
      "urdfdom {}, toml++ {}, nlohmann_json {}, CLI11 {}, {}",
      tool, ERMCSI_VERSION_STRING, ERMCSI_GIT_COMMIT, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
      EIGEN_MINOR_VERSION, sundials.data(), CERES_VERSION_STRING, nlopt_major, nlopt_minor,
      nlopt_bugfix, FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100,
      ERMCSI_OROCOS_KDL_VERSION, ERMCSI_URDFDOM_VERSION, ERMCSI_TOMLPLUSPLUS_VERSION,
      ERMCSI_NLOHMANN_JSON_VERSION, CLI11_VERSION, matio_version());
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        // Decimal digits only: strtoull (CLI11's conversion) would wrap "-1" to 2^64 − 1, clamp
        // overflow and read "010" as octal.
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
            ec != std::errc() || ptr != end)
          return fmt::format("'{}' is not a whole number in [0, {}]", text,
                             std::numeric_limits<std::uint64_t>::max());
        return std::string();
      },
      "UINT");
}

Status reject_flags(const CLI::App& sub, std::initializer_list<const char*> flags,
                    const std::string& reason) {
  for (const char* flag : flags)
    if (sub.count(flag) > 0) return invalid_input(fmt::format("{}: {}", flag, reason));
  return Status::Ok();
}

namespace {

std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

// "unknown subcommand 'x' (allowed: a, b)" when argv[1] names no subcommand; "" otherwise.
std::string unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  const auto subcommands = app.get_subcommands([](const CLI::App*) { return true; });
  if (subcommands.empty() || argc < 2 || argv[1][0] == '-') return "";
  std::vector<std::string> names;
  for (const CLI::App* sub : subcommands) {
    if (sub->check_name(argv[1])) return "";
    names.push_back(sub->get_name());
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  // The word is echoed escaped: a newline in it (a stray quote in the shell) would split the error.
  return fmt::format("unknown subcommand '{}'{} (allowed: {})", escape_control_chars(argv[1]),
                     did_you_mean(argv[1], names), list);
}

// For CLI11's "arguments were not expected": the first argument that looks like a flag but is
// none of the chosen subcommand's (or the tool's), with the closest flag name; "" if none.
std::string unknown_flag(const CLI::App& app, int argc, char** argv) {
  const CLI::App* sub = nullptr;
  if (argc > 1)
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
      if (s->check_name(argv[1])) sub = s;
  std::vector<std::string> names = option_names(app);
  if (sub) {
    const std::vector<std::string> more = option_names(*sub);
    names.insert(names.end(), more.begin(), more.end());
  }
  for (int i = sub ? 2 : 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-' || (arg[1] >= '0' && arg[1] <= '9') || arg[1] == '.')
      continue;  // a value, or a negative number
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    return fmt::format("unknown flag '{}'{}{}", escape_control_chars(name),
                       sub ? " for " + sub->get_name() : "",
                       did_you_mean(name, names));
  }
  return "";
}

}  // namespace

int run_main(const std::string& tool, CLI::App& app, int argc, char** argv,
             const std::function<int()>& body) {
  std::setlocale(LC_ALL, "C");  // numbers are parsed and printed with '.' everywhere
  app.set_version_flag("--version", [tool] { return version_text(tool); },
                       "Print the version, the git commit and the library versions, then exit");
  try {
    // CLI11 reports a mistyped subcommand only as "a subcommand is required"; name it instead.
    if (const std::string why = unknown_subcommand(app, argc, argv); !why.empty()) {
      std::fprintf(stderr, "%s: error: %s\n", tool.c_str(), why.c_str());
      return kExitBadInput;
    }
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      std::string what = e.what();
      if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr)
        if (const std::string flag = unknown_flag(app, argc, argv); !flag.empty()) what = flag;
      // CLI11's own messages may break lines (joined with spaces); what remains of the user's
      // arguments in them (a '\r', an escape sequence) is escaped.
      for (char& c : what)
        if (c == '\n') c = ' ';
      what = escape_control_chars(what);
      std::fprintf(stderr, "%s: error: %s (see %s --help)\n", tool.c_str(), what.c_str(),
                   tool.c_str());
      return kExitBadInput;
    }
    return body();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", tool.c_str());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool.c_str(), escape_control_chars(e.what()).c_str());
    return kExitVerificationFailed;
  }
}

}  // namespace ermcsi::cli
