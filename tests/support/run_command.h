// Runs a shell command for end-to-end tests and captures its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace ermcsi_test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `command` through /bin/sh with stdout/stderr redirected to temporary files.
inline CommandResult run_command(const std::string& command) {
  char out_name[] = "/tmp/ermcsi-test-out-XXXXXX";
  char err_name[] = "/tmp/ermcsi-test-err-XXXXXX";
  const int out_fd = mkstemp(out_name);
  const int err_fd = mkstemp(err_name);
  CommandResult r;
  if (out_fd < 0 || err_fd < 0) return r;
  const std::string full =
      command + " >" + out_name + " 2>" + err_name + " </dev/null";
  const int status = std::system(full.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out_name);
  r.err = slurp(err_name);
  close(out_fd);
  close(err_fd);
  std::remove(out_name);
  std::remove(err_name);
  return r;
}

/// Path of a tool built by this project.
inline std::string tool(const std::string& name) { return std::string(ERMCSI_TOOLS_DIR) + "/" + name; }

}  // namespace ermcsi_test
