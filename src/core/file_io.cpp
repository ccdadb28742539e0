#include "ermcsi/core/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace ermcsi {
namespace fs = std::filesystem;

Expected<std::string> read_text_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return io_error(fmt::format("{}: is a directory", path));
  // A device (/dev/zero, /dev/urandom) would never end; pipes are fine (process substitution).
  const fs::file_status st = fs::status(path, ec);
  if (!ec && (fs::is_character_file(st) || fs::is_block_file(st)))
    return io_error(fmt::format("{}: is a device, not a file", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return io_error(fmt::format("{}: cannot open for reading ({})", path, std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return io_error(fmt::format("{}: read error", path));
  return ss.str();
}

Status check_writable(const std::string& path) {
  if (path.empty()) return invalid_input("output path: empty path");
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec)) return io_error(fmt::format("{}: is a directory", path));
  fs::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  // Walk up to the first existing ancestor: that one must be a writable directory.
  fs::path probe = dir;
  while (!probe.empty() && !fs::exists(probe, ec)) probe = probe.parent_path();
  if (probe.empty()) probe = ".";
  if (!fs::is_directory(probe, ec)) {
    return io_error(fmt::format("{}: {} is not a directory", path, probe.string()));
  }
  if (::access(probe.c_str(), W_OK) != 0) {
    return io_error(fmt::format("{}: directory {} is not writable", path, probe.string()));
  }
  // access(2) says yes to root almost everywhere (/proc, read-only mounts), so where the file's
  // own directory exists, create and remove a probe file in it: the write itself will do that.
  if (probe == dir) {
    std::string tmpl = (dir / ".ermcsi-probe-XXXXXX").string();
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0)
      return io_error(fmt::format("{}: cannot create a file in {} ({})", path, dir.string(),
                                  std::strerror(errno)));
    ::close(fd);
    ::unlink(name.data());
  }
  if (fs::exists(p, ec) && ::access(p.c_str(), W_OK) != 0) {
    return io_error(fmt::format("{}: file is not writable", path));
  }
  return Status::Ok();
}

AtomicFileWriter::~AtomicFileWriter() { Abort(); }

void AtomicFileWriter::Abort() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(tmp_.c_str());
  fd_ = -1;
}

Status AtomicFileWriter::Open(const std::string& path) {
  Abort();
  ERMCSI_RETURN_IF_ERROR(check_writable(path));
  const fs::path p(path);
  std::error_code ec;
  if (!p.parent_path().empty()) {
    fs::create_directories(p.parent_path(), ec);
    if (ec) return io_error(fmt::format("{}: cannot create directory ({})", path, ec.message()));
  }
  std::string tmpl = path + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return io_error(fmt::format("{}: cannot create temporary file ({})", path, std::strerror(errno)));
  path_ = path;
  tmp_ = name.data();
  fd_ = fd;
  return Status::Ok();
}

Status AtomicFileWriter::Append(std::string_view bytes) {
  if (fd_ < 0) return io_error(fmt::format("{}: not open for writing", path_));
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      Abort();
      return io_error(fmt::format("{}: write failed ({})", path_, reason));
    }
    written += static_cast<size_t>(n);
  }
#ifdef __linux__
  // Start the disk write-back of these bytes now (asynchronously: a hint, errors ignored), so
  // that a large streamed file's fsync in Commit() does not wait for all of it at the end.
  const off_t end = ::lseek(fd_, 0, SEEK_CUR);
  const auto size = static_cast<off_t>(bytes.size());
  if (end >= size) ::sync_file_range(fd_, end - size, size, SYNC_FILE_RANGE_WRITE);
#endif
  return Status::Ok();
}

Status AtomicFileWriter::Commit() {
  if (fd_ < 0) return io_error(fmt::format("{}: not open for writing", path_));
  // mkstemp creates 0600; reports are meant to be read by others like any file we write.
  ::fchmod(fd_, 0644);
  const int fd = fd_;
  fd_ = -1;  // closed below whatever happens
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp_.c_str());
    return io_error(fmt::format("{}: flush failed ({})", path_, reason));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp_.c_str());
    return io_error(fmt::format("{}: rename failed ({})", path_, reason));
  }
  return Status::Ok();
}

Status write_file_atomic(const std::string& path, const std::string& content) {
  AtomicFileWriter f;
  ERMCSI_RETURN_IF_ERROR(f.Open(path));
  ERMCSI_RETURN_IF_ERROR(f.Append(content));
  return f.Commit();
}

}  // namespace ermcsi
