// Writing MAT-files (mat_file.h) through libmatio, atomically like every other output.
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "ermcsi/core/file_io.h"
#include "ermcsi/core/mat_file.h"
#include "matio_handles.h"

namespace ermcsi {
namespace {

using matio_detail::MatFile;
using matio_detail::MatVar;

mat_ft file_type(MatVersion v) { return v == MatVersion::kV73 ? MAT_FT_MAT73 : MAT_FT_MAT5; }

// A temporary file that is removed unless committed (renamed over its target).
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }
  void release() { path_.clear(); }

 private:
  std::string path_;
};

// mkstemp in `dir` with `stem`: a fresh name nobody else writes to (closed; matio reopens it).
Expected<std::string> make_temp(const std::string& stem) {
  std::string tmpl = stem + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    return io_error(fmt::format("{}: cannot create temporary file ({})", stem, std::strerror(errno)));
  ::close(fd);
  return std::string(name.data());
}

// Makes the closed temporary file readable by others (mkstemp creates 0600; outputs are meant to
// be shared) and flushes it to disk before it is renamed over its target, as AtomicFileWriter
// does: without the fsync a crash shortly after the rename can leave an empty or partial file
// under the final name. matio has closed its handle, so the file is reopened (fsync on a
// read-only descriptor flushes the file's data all the same).
Status share_and_sync(const std::string& path, const std::string& tmp) {
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return io_error(fmt::format("{}: cannot reopen the temporary file ({})", path,
                                std::strerror(errno)));
  ::fchmod(fd, 0644);
  if (::fsync(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    return io_error(fmt::format("{}: flush failed ({})", path, reason));
  }
  if (::close(fd) != 0)
    return io_error(fmt::format("{}: flush failed ({})", path, std::strerror(errno)));
  return Status::Ok();
}

Status check_variables(const std::string& path, const std::vector<MatVariable>& variables) {
  std::set<std::string> seen;
  for (const MatVariable& v : variables) {
    if (!matio_detail::valid_variable_name(v.name))
      return invalid_input(fmt::format("{}: '{}' is no MATLAB variable name", path, v.name));
    if (!seen.insert(v.name).second)
      return invalid_input(fmt::format("{}: variable '{}' given twice", path, v.name));
    if (const auto* m = std::get_if<Eigen::MatrixXd>(&v.value)) {
      if (!m->allFinite())
        return invalid_input(fmt::format("{}:{}: has a non-finite entry", path, v.name));
    } else {
      for (const std::string& s : std::get<std::vector<std::string>>(v.value))
        for (char c : s)
          if (static_cast<unsigned char>(c) > 127)
            return invalid_input(fmt::format("{}:{}: '{}' is not ASCII", path, v.name, s));
    }
  }
  return Status::Ok();
}

MatVar make_matrix(const std::string& name, const Eigen::MatrixXd& m) {
  size_t dims[2] = {static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols())};
  // Mat_VarCreate copies the data (no MAT_F_DONT_COPY_DATA); both are column-major.
  return MatVar(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                              const_cast<double*>(m.data()), 0));
}

MatVar make_strings(const std::string& name, const std::vector<std::string>& strings) {
  size_t dims[2] = {1, strings.size()};
  MatVar cell(Mat_VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0));
  if (!cell) return cell;
  for (std::size_t k = 0; k < strings.size(); ++k) {
    const std::string& s = strings[k];
    size_t sdims[2] = {s.empty() ? 0u : 1u, s.size()};
    matvar_t* e = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, sdims,
                                const_cast<char*>(s.data()), 0);
    if (e == nullptr) return MatVar();
    Mat_VarSetCell(cell.get(), static_cast<int>(k), e);  // the cell owns e from here on
  }
  return cell;
}

Status write_variables(const std::string& path, mat_t* mat,
                       const std::vector<MatVariable>& variables) {
  for (const MatVariable& v : variables) {
    const auto* m = std::get_if<Eigen::MatrixXd>(&v.value);
    MatVar var = m ? make_matrix(v.name, *m)
                   : make_strings(v.name, std::get<std::vector<std::string>>(v.value));
    // Uncompressed. Matrices: zlib (at matio's fixed level) took ~95 % of writing a 20 s
    // trajectory, 0.09 s or 30 % of its solve, to save a quarter of 3.4 MB of doubles. String
    // lists: libmatio 1.5.23 writes a zlib-compressed cell holding an empty string after a longer
    // one so that its reader loses the rest of the cell.
    if (!var || Mat_VarWrite(mat, var.get(), MAT_COMPRESSION_NONE) != 0) {
      const std::string why = matio_detail::take_last_message();
      return io_error(fmt::format("{}: cannot write variable '{}'{}{}", path, v.name,
                                  why.empty() ? "" : ": ", why));
    }
  }
  return Status::Ok();
}

}  // namespace

std::string to_string(MatVersion v) { return v == MatVersion::kV73 ? "7.3" : "5"; }

bool mat_version_supported(MatVersion version) {
  static const bool v73 = [] {
    matio_detail::install_quiet_log();
    const std::string stem = (std::filesystem::temp_directory_path() / "ermcsi-mat-probe").string();
    auto tmp = make_temp(stem);
    if (!tmp) return false;
    TempFile guard(*tmp);
    MatFile mat(Mat_CreateVer(tmp->c_str(), nullptr, MAT_FT_MAT73));
    matio_detail::take_last_message();
    return static_cast<bool>(mat);
  }();
  return version == MatVersion::kV5 || v73;
}

Status write_mat_file(const std::string& path, const std::vector<MatVariable>& variables,
                      MatVersion version) {
  ERMCSI_RETURN_IF_ERROR(check_variables(path, variables));
  ERMCSI_RETURN_IF_ERROR(check_writable(path));
  matio_detail::install_quiet_log();
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec) return io_error(fmt::format("{}: cannot create directory ({})", path, ec.message()));
  auto tmp = make_temp(path);
  if (!tmp) return tmp.error();
  TempFile guard(*tmp);
  {
    MatFile mat(Mat_CreateVer(tmp->c_str(), nullptr, file_type(version)));
    if (!mat) {
      matio_detail::take_last_message();
      return io_error(fmt::format("{}: cannot create a MAT-file v{}{}", path, to_string(version),
                                  version == MatVersion::kV73
                                      ? " (this libmatio is built without HDF5)" : ""));
    }
    ERMCSI_RETURN_IF_ERROR(write_variables(path, mat.get(), variables));
    if (Mat_Close(mat.release()) != 0)
      return io_error(fmt::format("{}: cannot finish the MAT-file", path));
  }
  ERMCSI_RETURN_IF_ERROR(share_and_sync(path, *tmp));
  if (std::rename(tmp->c_str(), path.c_str()) != 0)
    return io_error(fmt::format("{}: rename failed ({})", path, std::strerror(errno)));
  guard.release();
  return Status::Ok();
}

std::string matio_version() {
  int major = 0, minor = 0, release = 0;
  Mat_GetLibraryVersion(&major, &minor, &release);
  return fmt::format("matio {}.{}.{}", major, minor, release);
}

}  // namespace ermcsi
