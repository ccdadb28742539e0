// File input/output at the library boundary. Every report, CSV and checkpoint is written
// atomically (temporary file in the same directory, then rename), so an error or Ctrl-C never
// leaves a half-written file and an existing file is only ever replaced by a complete one.
#pragma once

#include <string>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// Reads a whole text file. Errors name the path and the OS reason.
Expected<std::string> read_text_file(const std::string& path);

/// Writes `content` to `path` atomically: to `path.tmp-XXXXXX` in the same directory, flushed,
/// then renamed over `path`. Parent directories are created. On any failure the temporary file
/// is removed and `path` is untouched.
Status write_file_atomic(const std::string& path, const std::string& content);

/// Error unless `path` could be written (its directory exists or can be created, and is
/// writable). Used to refuse an unwritable report path before any work is done.
Status check_writable(const std::string& path);

}  // namespace ermcsi
