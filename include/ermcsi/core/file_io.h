// File input/output at the library boundary. Every report, CSV and checkpoint is written
// atomically (temporary file in the same directory, then rename), so an error or Ctrl-C never
// leaves a half-written file and an existing file is only ever replaced by a complete one.
#pragma once

#include <string>
#include <string_view>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// Reads a whole text file. Errors name the path and the OS reason.
Expected<std::string> read_text_file(const std::string& path);

/// Writes `content` to `path` atomically: to `path.tmp-XXXXXX` in the same directory, flushed,
/// then renamed over `path`. Parent directories are created. On any failure the temporary file
/// is removed and `path` is untouched.
Status write_file_atomic(const std::string& path, const std::string& content);

/// The streaming form of write_file_atomic, for output too large to hold twice in memory (the
/// trajectory CSV is written from a small reused buffer): Open() creates the temporary file,
/// Append() writes to it, Commit() flushes and renames it over `path`. A writer destroyed without
/// a successful Commit() (an error, an early return) removes the temporary file; `path` is then
/// untouched. After any failed call the writer is closed and later calls fail.
class AtomicFileWriter {
 public:
  AtomicFileWriter() = default;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  ~AtomicFileWriter();

  Status Open(const std::string& path);  ///< checks the path, creates parent directories
  Status Append(std::string_view bytes);
  Status Commit();

 private:
  void Abort();  // closes and removes the temporary file
  std::string path_, tmp_;
  int fd_ = -1;
};

/// Error unless `path` could be written (its directory exists or can be created, and is
/// writable). Used to refuse an unwritable report path before any work is done.
Status check_writable(const std::string& path);

}  // namespace ermcsi
