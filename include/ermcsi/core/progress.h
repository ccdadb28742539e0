// A one-line progress indicator on stderr ("tune global  120/400 evals  best 0.9731  ETA 1m12s"),
// shown only when stderr is a terminal so logs and pipes stay clean.
#pragma once

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace ermcsi {

/// "1h02m", "3m12s", "45s"; "--" for a negative or non-finite value.
std::string format_duration(double seconds);

class ProgressLine {
 public:
  /// `enabled` defaults to isatty(stderr). `min_interval` throttles redraws (seconds).
  explicit ProgressLine(bool enabled, double min_interval = 0.2);
  ProgressLine();
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return enabled_; }

  /// Redraws "label  done/total evals  <extra>  ETA ..." in place. The ETA extrapolates the
  /// rate since the first update. Throttled unless `force`.
  void update(const std::string& label, long done, long total, const std::string& extra,
              bool force = false);
  /// Ends the line (newline) if anything was drawn.
  void finish();

  /// The text update() would draw (for tests): no escape codes, no throttling.
  static std::string compose(const std::string& label, long done, long total,
                             const std::string& extra, double eta_seconds);

 private:
  bool enabled_;
  double min_interval_;
  bool drawn_ = false;
  std::size_t last_width_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  bool started_ = false;
  long start_done_ = 0;
};

/// One progress line shared by concurrent phases of a run (e.g. two optimisations and their
/// validations): "type1 global 40/100 best 0.97 | pid local 12/30 best 1.1  elapsed 1m02s".
/// Thread-safe; drawn only when enabled (a terminal), throttled to `min_interval` seconds.
class ProgressBoard {
 public:
  explicit ProgressBoard(bool enabled, double min_interval = 0.2);
  ~ProgressBoard();
  ProgressBoard(const ProgressBoard&) = delete;
  ProgressBoard& operator=(const ProgressBoard&) = delete;

  bool enabled() const { return enabled_; }
  /// Sets the text of `channel` (added at the end on first use) and redraws.
  void set(const std::string& channel, const std::string& text, bool force = false);
  /// Removes `channel` from the line.
  void clear(const std::string& channel);
  /// Ends the line (newline) if anything was drawn.
  void finish();
  /// The text of the line (for tests): channels in order, then the elapsed time.
  std::string compose(double elapsed_seconds) const;

 private:
  void draw_locked(bool force);

  bool enabled_;
  double min_interval_;
  mutable std::mutex mutex_;
  std::vector<std::pair<std::string, std::string>> channels_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
  std::size_t last_width_ = 0;
};

}  // namespace ermcsi
