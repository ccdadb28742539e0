#include "ermcsi/campaign/results_file.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ermcsi/core/file_io.h"

namespace ermcsi {

namespace {

constexpr const char* kFormat = "ermcsi-campaign-results-2";

Expected<Termination> parse_termination(const std::string& s) {
  for (auto t : {Termination::kCompleted, Termination::kDiverged, Termination::kStepLimit,
                 Termination::kWallTimeLimit})
    if (to_string(t) == s) return t;
  return invalid_input("unknown outcome '" + s + "'");
}

Status check_header(const std::string& path, const std::string& line,
                    const std::map<std::string, std::string>& fingerprint) {
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(line);
  } catch (const std::exception&) {
  }
  if (!header.is_object() || header.value("format", "") != kFormat ||
      !header.contains("fingerprint") || !header["fingerprint"].is_object())
    return invalid_input(
        fmt::format("--resume: '{}' is not an ermcsi campaign results file (bad header)", path));
  const auto& old = header["fingerprint"];
  // The settings a user changes by flag first, then the controllers' configs.
  std::vector<std::string> keys = {"samples", "seed", "sampling", "uncertainties", "controllers",
                                   "simulator"};
  for (const auto& entry : fingerprint)
    if (std::find(keys.begin(), keys.end(), entry.first) == keys.end()) keys.push_back(entry.first);
  for (const std::string& key : keys) {
    if (!fingerprint.count(key)) continue;
    const std::string& now = fingerprint.at(key);
    const std::string was = old.contains(key) && old[key].is_string() ? old[key].get<std::string>()
                                                                      : "(absent)";
    const bool long_text = was.size() + now.size() > 120 || was.find('\n') != std::string::npos ||
                           now.find('\n') != std::string::npos;
    if (was != now && long_text)
      return invalid_input(fmt::format(
          "--resume: the campaign changed since '{}' was written: {} (its configuration differs); "
          "use another --results file or drop --resume", path, key));
    if (was != now)
      return invalid_input(fmt::format(
          "--resume: the campaign changed since '{}' was written: {} (file: {}, now: {}); use "
          "another --results file or drop --resume",
          path, key, was, now));
  }
  return Status::Ok();
}

SampleRecord parse_record(const nlohmann::json& j, const std::vector<std::string>& controllers) {
  SampleRecord r;
  r.sample = j.at("sample").get<long>();
  const std::string name = j.at("controller").get<std::string>();
  const auto it = std::find(controllers.begin(), controllers.end(), name);
  if (it == controllers.end()) throw std::runtime_error("unknown controller '" + name + "'");
  r.controller = static_cast<int>(it - controllers.begin());
  const auto& v = j.at("values");
  for (const auto& [name, x] : v.items()) {
    if (name == "noise_seed") {
      r.values.noise_seed = x.get<std::uint64_t>();
      continue;
    }
    const Status st = r.values.set_named(name, x.get<double>());
    if (!st.ok()) throw std::runtime_error(st.message());
  }
  auto t = parse_termination(j.at("outcome").get<std::string>());
  if (!t) throw std::runtime_error(t.message());
  r.termination = *t;
  r.detail = j.at("detail").get<std::string>();
  r.final_time = j.at("final_time").get<double>();
  const auto& m = j.at("metrics");
  for (const std::string& name : sample_metric_names()) r.metrics.push_back(m.at(name).get<double>());
  r.wall_seconds = j.value("wall_seconds", 0.0);
  r.cpu_seconds = j.value("cpu_seconds", 0.0);
  return r;
}

}  // namespace

Expected<SampleRecord> parse_results_record(const std::string& line,
                                            const std::vector<std::string>& controllers) {
  try {
    return parse_record(nlohmann::json::parse(line), controllers);
  } catch (const std::exception& e) {
    return invalid_input(std::string("malformed campaign record: ") + e.what());
  }
}

std::string results_header_line(const std::map<std::string, std::string>& fingerprint) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["fingerprint"] = fingerprint;
  return j.dump();
}

std::string results_record_line(const SampleRecord& r, const std::string& controller_name) {
  nlohmann::json j, values = nlohmann::json::object(), metrics = nlohmann::json::object();
  j["sample"] = r.sample;
  j["controller"] = controller_name;
  for (const auto& [name, x] : r.values.named()) values[name] = x;
  if (r.values.noise_seed) values["noise_seed"] = *r.values.noise_seed;
  j["values"] = std::move(values);
  j["outcome"] = to_string(r.termination);
  j["detail"] = r.detail;
  j["final_time"] = r.final_time;
  const auto& names = sample_metric_names();
  for (size_t i = 0; i < names.size() && i < r.metrics.size(); ++i) metrics[names[i]] = r.metrics[i];
  j["metrics"] = std::move(metrics);
  j["wall_seconds"] = r.wall_seconds;
  j["cpu_seconds"] = r.cpu_seconds;
  return j.dump();
}

Expected<std::vector<SampleRecord>> read_results_file(
    const std::string& path, const std::map<std::string, std::string>& fingerprint,
    const std::vector<std::string>& controllers, std::vector<std::string>* warnings) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  std::istringstream in(*text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  if (lines.empty()) return invalid_input(fmt::format("--resume: '{}' is empty", path));
  ERMCSI_RETURN_IF_ERROR(check_header(path, lines[0], fingerprint));
  const bool ends_with_newline = text->back() == '\n';
  std::vector<SampleRecord> records;
  for (size_t i = 1; i < lines.size(); ++i) {
    try {
      records.push_back(parse_record(nlohmann::json::parse(lines[i]), controllers));
    } catch (const std::exception& e) {
      if (i + 1 == lines.size() && !ends_with_newline) {
        if (warnings)
          warnings->push_back(fmt::format(
              "results '{}': ignored a truncated last line (interrupted while writing)", path));
        break;
      }
      return invalid_input(
          fmt::format("--resume: '{}' line {}: malformed record ({})", path, i + 1, e.what()));
    }
  }
  return records;
}

ResultsWriter::~ResultsWriter() { close(); }

Status ResultsWriter::open(const std::string& path,
                           const std::map<std::string, std::string>& fingerprint, bool append) {
  close();
  if (!append)
    ERMCSI_RETURN_IF_ERROR(write_file_atomic(path, results_header_line(fingerprint) + "\n"));
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0)
    return io_error(fmt::format("--results: cannot open '{}' for appending: {}", path,
                                std::strerror(errno)));
  path_ = path;
  return Status::Ok();
}

Status ResultsWriter::append(const std::string& line) {
  if (fd_ < 0) return Status::Ok();
  const std::string text = line + "\n";
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return io_error(fmt::format("--results: writing '{}' failed: {}", path_, std::strerror(errno)));
    }
    done += static_cast<size_t>(n);
  }
  return Status::Ok();
}

void ResultsWriter::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace ermcsi
