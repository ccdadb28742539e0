// Runs one case of the bad-input corpus (cases.toml) through the real executable and checks what a
// user must see: the expected exit code (2), exactly one line on stderr that says "error:" and
// names the field or file, no crash or sanitizer report, nothing on stdout, no output file created
// and no existing output file changed.
//
// usage: run_case CASES.toml CASE_NAME TOOLS_DIR
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string quote(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<std::string> strings(const toml::table& t, const char* key) {
  std::vector<std::string> out;
  if (const toml::array* a = t[key].as_array())
    for (const auto& n : *a)
      if (auto s = n.value<std::string>()) out.push_back(*s);
  if (auto s = t[key].value<std::string>()) out.push_back(*s);
  return out;
}

int fail(const std::string& name, const std::string& why) {
  std::cerr << "case '" << name << "': " << why << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: run_case CASES.toml CASE_NAME TOOLS_DIR\n";
    return 2;
  }
  const std::string name = argv[2];
  const fs::path tools = fs::absolute(argv[3]);
  toml::table doc;
  try {
    doc = toml::parse_file(argv[1]);
  } catch (const toml::parse_error& e) {
    std::cerr << argv[1] << ": " << e.description() << "\n";
    return 2;
  }
  const toml::table* spec = nullptr;
  if (const toml::array* cases = doc["case"].as_array())
    for (const auto& c : *cases)
      if (c.as_table() && (*c.as_table())["name"].value<std::string>() == name) spec = c.as_table();
  if (spec == nullptr) return fail(name, "no such case");

  // A fresh working directory per case, holding the case's input files.
  char dir_template[] = "/tmp/ermcsi-bad-input-XXXXXX";
  const char* made = mkdtemp(dir_template);
  if (made == nullptr) return fail(name, "cannot create a temporary directory");
  const fs::path dir = made;
  if (const toml::table* files = (*spec)["files"].as_table())
    for (const auto& [path, content] : *files) {
      const fs::path p = dir / std::string(path.str());
      fs::create_directories(p.parent_path());
      std::ofstream(p, std::ios::binary) << content.value_or(std::string());
    }
  const std::string sentinel = "existing content that must survive\n";
  for (const auto& path : strings(*spec, "existing")) std::ofstream(dir / path) << sentinel;

  const std::vector<std::string> args = strings(*spec, "args");
  if (args.empty()) return fail(name, "case has no args");
  std::string command = "cd " + quote(dir.string()) + " && " + quote((tools / args[0]).string());
  for (size_t i = 1; i < args.size(); ++i) command += " " + quote(args[i]);
  command += " >stdout.txt 2>stderr.txt </dev/null";
  const int status = std::system(command.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  const std::string out = slurp(dir / "stdout.txt");
  const std::string err = slurp(dir / "stderr.txt");

  int result = 0;
  const int expected = static_cast<int>((*spec)["exit"].value_or(int64_t{2}));
  auto check = [&](bool ok, const std::string& why) {
    if (!ok && result == 0) result = fail(name, why + "\n  command: " + command + "\n  stderr: " + err);
  };
  check(code == expected, "exit code " + std::to_string(code) + ", expected " + std::to_string(expected));
  check(!err.empty() && err.back() == '\n' && err.find('\n') == err.size() - 1,
        "stderr is not exactly one line");
  check(err.find("error:") != std::string::npos, "stderr does not say 'error:'");
  for (const auto& needle : strings(*spec, "stderr"))
    check(err.find(needle) != std::string::npos, "stderr does not mention '" + needle + "'");
  for (const char* bad : {"terminate called", "Assertion", "Sanitizer", "runtime error", "Aborted"})
    check(err.find(bad) == std::string::npos, std::string("stderr contains '") + bad + "'");
  check(out.empty(), "stdout is not empty: " + out.substr(0, 200));
  for (const auto& path : strings(*spec, "absent"))
    check(!fs::exists(dir / path), "output file '" + path + "' was created");
  for (const auto& path : strings(*spec, "existing"))
    check(slurp(dir / path) == sentinel, "existing file '" + path + "' was changed");
  // No temporary files of an atomic write may be left behind.
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    check(entry.path().filename().string().find(".tmp-") == std::string::npos,
          "temporary file left behind: " + entry.path().string());

  std::error_code ec;
  fs::remove_all(dir, ec);
  return result;
}
