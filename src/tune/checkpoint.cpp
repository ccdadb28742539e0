#include "ermcsi/tune/checkpoint.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ermcsi/core/file_io.h"
#include "ermcsi/core/fingerprint.h"

namespace ermcsi {
namespace {
constexpr const char* kFormat = "ermcsi-tune-checkpoint-1";

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

Expected<EvalStatus> parse_status(const std::string& s) {
  if (s == "ok") return EvalStatus::kOk;
  if (s == "rejected") return EvalStatus::kRejected;
  if (s == "infeasible") return EvalStatus::kInfeasible;
  return invalid_input("unknown status '" + s + "'");
}
}  // namespace

std::string checkpoint_header_line(const std::string& fingerprint) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["fingerprint"] = fingerprint;
  return j.dump();
}

std::string checkpoint_record_line(const CheckpointRecord& r) {
  nlohmann::json j;
  j["stage"] = r.stage;
  j["u"] = r.unit;
  j["x"] = r.x;
  j["status"] = to_string(r.eval.status);
  j["cost"] = number_or_null(r.eval.cost);
  nlohmann::json res = nlohmann::json::array();
  for (double v : r.eval.residuals) res.push_back(number_or_null(v));
  j["residuals"] = std::move(res);
  j["reason"] = r.eval.reason;
  if (r.eval.violation > 0) j["violation"] = r.eval.violation;
  return j.dump();
}

Expected<std::vector<CheckpointRecord>> read_checkpoint(const std::string& path,
                                                        const std::string& fingerprint,
                                                        std::vector<std::string>* warnings) {
  auto text = read_text_file(path);
  if (!text) return text.error();
  std::istringstream in(*text);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  const bool ends_with_newline = !text->empty() && text->back() == '\n';
  if (lines.empty()) return invalid_input(fmt::format("--checkpoint: '{}' is empty", path));
  try {
    const auto header = nlohmann::json::parse(lines[0]);
    if (header.value("format", "") != kFormat)
      return invalid_input(
          fmt::format("--checkpoint: '{}' is not an ermcsi-tune checkpoint (bad header)", path));
    if (header.value("fingerprint", "") != fingerprint)
      return invalid_input(fmt::format(
          "--checkpoint: '{}' was written for a different problem or optimiser settings "
          "(checkpoint ≠ this run: {}); use another --checkpoint or drop --resume",
          path, fingerprint_difference(header.value("fingerprint", "?"), fingerprint)));
  } catch (const std::exception&) {
    return invalid_input(
        fmt::format("--checkpoint: '{}' is not an ermcsi-tune checkpoint (bad header)", path));
  }
  std::vector<CheckpointRecord> records;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    try {
      const auto j = nlohmann::json::parse(lines[i]);
      CheckpointRecord r;
      r.stage = j.at("stage").get<std::string>();
      r.unit = j.at("u").get<std::vector<double>>();
      r.x = j.at("x").get<std::vector<double>>();
      auto status = parse_status(j.at("status").get<std::string>());
      if (!status) throw std::runtime_error(status.message());
      r.eval.status = *status;
      r.eval.cost = j.at("cost").is_null() ? std::numeric_limits<double>::infinity()
                                           : j.at("cost").get<double>();
      for (const auto& v : j.at("residuals"))
        r.eval.residuals.push_back(v.is_null() ? std::numeric_limits<double>::quiet_NaN()
                                               : v.get<double>());
      r.eval.reason = j.at("reason").get<std::string>();
      r.eval.violation = j.value("violation", 0.0);
      records.push_back(std::move(r));
    } catch (const std::exception& e) {
      const bool last = i + 1 == lines.size();
      if (last && !ends_with_newline) {
        if (warnings)
          warnings->push_back(fmt::format(
              "checkpoint '{}': ignored a truncated last line (interrupted while writing)", path));
        break;
      }
      return invalid_input(
          fmt::format("--checkpoint: '{}' line {}: malformed record ({})", path, i + 1, e.what()));
    }
  }
  return records;
}

CheckpointWriter::~CheckpointWriter() { close(); }

Status CheckpointWriter::open(const std::string& path, const std::string& fingerprint,
                              bool append) {
  close();
  if (!append) ERMCSI_RETURN_IF_ERROR(write_file_atomic(path, checkpoint_header_line(fingerprint) + "\n"));
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0)
    return io_error(fmt::format("--checkpoint: cannot open '{}' for appending: {}", path,
                                std::strerror(errno)));
  path_ = path;
  return Status::Ok();
}

Status CheckpointWriter::append(const CheckpointRecord& record) {
  if (fd_ < 0) return Status::Ok();
  const std::string line = checkpoint_record_line(record) + "\n";
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return io_error(fmt::format("--checkpoint: writing '{}' failed: {}", path_,
                                  std::strerror(errno)));
    }
    done += static_cast<std::size_t>(n);
  }
  return Status::Ok();
}

void CheckpointWriter::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace ermcsi
