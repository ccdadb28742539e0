// The JSON-lines results file of a campaign, which is also its checkpoint: a header line with the
// campaign's fingerprint, then one line per finished (sample, controller), each appended with a
// single write() as it finishes, so Ctrl-C or a killed process loses at most the line being
// written (a truncated last line is ignored on resume). Numbers are written in shortest
// round-trip form, so a resumed campaign reads back exactly the values it computed.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ermcsi/campaign/campaign.h"
#include "ermcsi/core/status.h"

namespace ermcsi {

/// One line (no newline) for a record; `controller_name` labels it.
std::string results_record_line(const SampleRecord& record, const std::string& controller_name);
/// Parses a record line; its controller name is mapped to its index in `controllers`.
Expected<SampleRecord> parse_results_record(const std::string& line,
                                            const std::vector<std::string>& controllers);
/// The header line: {"format": "ermcsi-campaign-results-2", "fingerprint": {...}}.
std::string results_header_line(const std::map<std::string, std::string>& fingerprint);

/// Reads a results file written for `fingerprint`. A different fingerprint is kInvalidInput
/// naming the first field that changed ("--resume: ...: samples changed (file 64, now 128)").
/// Records name their controller, which is mapped to its index in `controllers`.
Expected<std::vector<SampleRecord>> read_results_file(
    const std::string& path, const std::map<std::string, std::string>& fingerprint,
    const std::vector<std::string>& controllers, std::vector<std::string>* warnings);

/// Appends lines to a results file.
class ResultsWriter {
 public:
  ResultsWriter() = default;
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// A fresh file (header written atomically) or, when `append`, the existing one.
  Status open(const std::string& path, const std::map<std::string, std::string>& fingerprint,
              bool append);
  /// Appends one line with a single write() (loops only on a short write).
  Status append(const std::string& line);
  void close();

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace ermcsi
