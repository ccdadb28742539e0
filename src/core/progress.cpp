#include "ermcsi/core/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace ermcsi {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

namespace {
/// Draws `line` over the previous one (blank-padded to its width) and remembers the width.
void redraw(std::string line, std::size_t* last_width) {
  const std::size_t width = line.size();
  if (width < *last_width) line.append(*last_width - width, ' ');
  *last_width = width;
  std::fprintf(stderr, "\r%s", line.c_str());
  std::fflush(stderr);
}
}  // namespace

ProgressLine::ProgressLine(bool enabled, double min_interval)
    : enabled_(enabled), min_interval_(min_interval) {}
ProgressLine::ProgressLine() : ProgressLine(isatty(STDERR_FILENO) == 1) {}
ProgressLine::~ProgressLine() { finish(); }

std::string ProgressLine::compose(const std::string& label, long done, long total,
                                  const std::string& extra, double eta_seconds) {
  std::string line = fmt::format("{}  {}/{} evals", label, done, total);
  if (!extra.empty()) line += "  " + extra;
  line += "  ETA " + format_duration(eta_seconds);
  return line;
}

void ProgressLine::update(const std::string& label, long done, long total,
                          const std::string& extra, bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    start_ = now;
    last_ = now - std::chrono::hours(1);
    start_done_ = done;
  }
  if (!force && std::chrono::duration<double>(now - last_).count() < min_interval_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const long progressed = done - start_done_;
  const double eta = progressed > 0 ? elapsed / progressed * static_cast<double>(total - done)
                                    : -1.0;
  redraw(compose(label, done, total, extra, eta), &last_width_);
  drawn_ = true;
}

void ProgressLine::finish() {
  if (drawn_) {
    std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  drawn_ = false;
  started_ = false;
  last_width_ = 0;
}

ProgressBoard::ProgressBoard(bool enabled, double min_interval)
    : enabled_(enabled),
      min_interval_(min_interval),
      start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::hours(1)) {}
ProgressBoard::~ProgressBoard() { finish(); }

std::string ProgressBoard::compose(double elapsed_seconds) const {
  std::string line;
  for (const auto& [name, text] : channels_)
    line += (line.empty() ? "" : " | ") + name + " " + text;
  return line + "  elapsed " + format_duration(elapsed_seconds);
}

void ProgressBoard::set(const std::string& channel, const std::string& text, bool force) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = std::find_if(channels_.begin(), channels_.end(),
                         [&](const auto& c) { return c.first == channel; });
  if (it == channels_.end())
    channels_.emplace_back(channel, text);
  else
    it->second = text;
  draw_locked(force);
}

void ProgressBoard::clear(const std::string& channel) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  channels_.erase(std::remove_if(channels_.begin(), channels_.end(),
                                 [&](const auto& c) { return c.first == channel; }),
                  channels_.end());
  draw_locked(true);
}

void ProgressBoard::draw_locked(bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < min_interval_) return;
  last_ = now;
  redraw(compose(std::chrono::duration<double>(now - start_).count()), &last_width_);
  drawn_ = true;
}

void ProgressBoard::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_) {
    std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  drawn_ = false;
  last_width_ = 0;
}

}  // namespace ermcsi
