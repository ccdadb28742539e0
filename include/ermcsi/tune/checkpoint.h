// The checkpoint of a tuning run: a JSON-lines file, one header line naming the problem, then
// one line per distinct evaluation in the order they were made. Each line is appended with a
// single write() as soon as the evaluation finishes, so Ctrl-C or a crash loses at most the
// line being written; a truncated last line is ignored on resume.
//
// Resume replays: the optimisers are deterministic given the seed, so a resumed run asks for
// the same points again and gets their recorded answers, reaching the same final answer as an
// uninterrupted run.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/tune/objective.h"

namespace ermcsi {

/// One recorded evaluation. `unit` is the exact unit-box point the optimiser asked for (JSON
/// numbers are written in shortest round-trip form, so the key survives the file).
struct CheckpointRecord {
  std::string stage;
  std::vector<double> unit;
  std::vector<double> x;
  Evaluation eval;
};

/// "ermcsi checkpoint" JSON of a record / header (one line, no newline).
std::string checkpoint_header_line(const std::string& fingerprint);
std::string checkpoint_record_line(const CheckpointRecord& record);

/// Reads a checkpoint. Errors: unreadable file, bad header, a fingerprint different from
/// `fingerprint` (the message says which problem the file is for), a malformed line that is not
/// the last. `warnings` receives a note about a truncated last line.
Expected<std::vector<CheckpointRecord>> read_checkpoint(const std::string& path,
                                                        const std::string& fingerprint,
                                                        std::vector<std::string>* warnings);

/// Appends lines to a checkpoint file.
class CheckpointWriter {
 public:
  CheckpointWriter() = default;
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  /// Starts a fresh file (header written atomically, replacing any old file) or, when
  /// `append`, opens an existing one for appending.
  Status open(const std::string& path, const std::string& fingerprint, bool append);
  bool is_open() const { return fd_ >= 0; }
  /// Appends one record line with a single write().
  Status append(const CheckpointRecord& record);
  void close();

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace ermcsi
