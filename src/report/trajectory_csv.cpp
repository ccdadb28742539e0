// The trajectory CSV of `simulate --csv`: the output path of every recorded run, so it is written
// for speed. A 20 s run at 1 ms is 20,001 rows × 21 columns (420,000 numbers). Every number is the
// shortest round-trip decimal, byte for byte what fmt's "{}" prints. Three paths, cheapest first:
//   - a value bit-identical to the one above it in its column (a held reference, a saturated
//     torque) copies that cell's bytes;
//   - a decimal with at most 4 places (the 1 ms time column, limits, 0) is printed from its integer
//     scaled by 10^4 (write_short_decimal, exact by the argument in shortest_double.cpp);
//   - anything else goes through Dragonbox (write_shortest_double).
// write_simulation_csv streams rows through one small reused buffer into the file: on this VM a
// first touch of a fresh page costs microseconds, so a 7 MB string (10 MB sized for the worst
// case) costs more in page faults than the formatting itself.
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "ermcsi/core/file_io.h"
#include "ermcsi/report/simulation_report.h"
#include "shortest_double.h"

namespace ermcsi {
namespace {

// Formats the rows of one trajectory, remembering each column's previous cell (its value's bits
// and where its text sits in the caller's buffer) for the repeat path.
class RowFormatter {
 public:
  explicit RowFormatter(const Trajectory& tr) : tr_(tr) {
    m_ = tr.theta.empty() ? 0 : static_cast<int>(tr.theta[0].size());
    std::size_t kf = 0;  // gain entries per row (the same in every row of a run)
    for (const Eigen::VectorXd& g : tr.kf) kf = std::max(kf, static_cast<std::size_t>(g.size()));
    previous_.resize(1 + 6 * static_cast<std::size_t>(m_) + kf);
  }

  /// Bytes a row may need at its start: every value with its separator, the newline, the slack.
  std::size_t max_row_chars() const {
    return previous_.size() * (kShortestDoubleMaxChars + 1) + 1 + kShortestDoubleWriteSlack;
  }

  /// Writes sample k's row at p, inside the buffer starting at base, and returns its end.
  char* row(char* base, char* p, std::size_t k) {
    std::size_t c = 0;
    p = cell(base, p, c++, tr_.t[k]);
    for (const auto* v : {&tr_.r, &tr_.theta_bar, &tr_.theta, &tr_.dtheta, &tr_.u_cmd, &tr_.u}) {
      const double* x = (*v)[k].data();
      for (int j = 0; j < m_; ++j) {
        *p++ = ',';
        p = cell(base, p, c++, x[j]);
      }
    }
    if (k < tr_.kf.size())
      for (const double g : tr_.kf[k]) {
        *p++ = ',';
        p = cell(base, p, c++, g);
      }
    *p++ = '\n';
    return p;
  }

  /// The caller dropped the buffer's first `shift` bytes (the previous row moved to the front);
  /// a cell that was among them (a column the last row lacked) is forgotten.
  void rebase(std::size_t shift) {
    for (PreviousCell& c : previous_) {
      if (c.offset < shift) c.length = 0;
      c.offset = c.offset < shift ? 0 : c.offset - shift;
    }
  }

 private:
  struct PreviousCell {
    std::uint64_t bits = 0;
    std::size_t offset = 0, length = 0;  // length 0: no previous row yet
  };

  char* cell(char* base, char* p, std::size_t column, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    PreviousCell& prev = previous_[column];
    char* const start = p;
    if (prev.length > 0 && bits == prev.bits) {
      // memmove, not memcpy: with very short rows the 24-byte block may reach into this cell.
      std::memmove(p, base + prev.offset, kShortestDoubleMaxChars);
      p += prev.length;
    } else if (char* e = write_short_decimal(p, v)) {
      p = e;
    } else {
      p = write_shortest_double(p, v);
    }
    prev = {bits, static_cast<std::size_t>(start - base), static_cast<std::size_t>(p - start)};
    return p;
  }

  const Trajectory& tr_;
  int m_ = 0;
  std::vector<PreviousCell> previous_;
};

std::string csv_header(const SimulationResult& r) {
  std::string s;
  for (const TrajectoryColumn& c : simulation_columns(r))
    fmt::format_to(std::back_inserter(s), "{}{} [{}]", s.empty() ? "" : ",", c.name, c.unit);
  s += '\n';
  return s;
}

std::size_t stride_step(int stride) { return stride < 1 ? 1 : static_cast<std::size_t>(stride); }

// 256 KiB: stays in L2 and its pages are touched once; each flush is one write(2).
constexpr std::size_t kStreamBufferBytes = std::size_t{1} << 18;

}  // namespace

std::string simulation_csv(const SimulationResult& r, int stride) {
  const Trajectory& tr = r.trajectory;
  std::string s = csv_header(r);
  const std::size_t step = stride_step(stride);
  const std::size_t rows = tr.t.empty() ? 0 : (tr.t.size() - 1) / step + 1;
  RowFormatter f(tr);
  const std::size_t header = s.size();
  s.resize(header + rows * f.max_row_chars() + 1);  // worst case: no allocation per row
  char* p = s.data() + header;
  for (std::size_t k = 0; k < tr.t.size(); k += step) p = f.row(s.data(), p, k);
  s.resize(static_cast<std::size_t>(p - s.data()));
  return s;
}

Status write_simulation_csv(const std::string& path, const SimulationResult& r, int stride) {
  const Trajectory& tr = r.trajectory;
  AtomicFileWriter file;
  ERMCSI_RETURN_IF_ERROR(file.Open(path));
  ERMCSI_RETURN_IF_ERROR(file.Append(csv_header(r)));
  RowFormatter f(tr);
  const std::size_t capacity = std::max(kStreamBufferBytes, 4 * f.max_row_chars());
  const std::unique_ptr<char[]> buffer(new char[capacity]);
  char* const base = buffer.get();
  char* p = base;
  char* row_start = base;
  const std::size_t step = stride_step(stride);
  for (std::size_t k = 0; k < tr.t.size(); k += step) {
    if (static_cast<std::size_t>(base + capacity - p) < f.max_row_chars()) {
      // Write all but the last row, which moves to the front: the next row's repeats copy it.
      ERMCSI_RETURN_IF_ERROR(
          file.Append({base, static_cast<std::size_t>(row_start - base)}));
      const auto shift = static_cast<std::size_t>(row_start - base);
      std::memmove(base, row_start, static_cast<std::size_t>(p - row_start));
      f.rebase(shift);
      p -= shift;
    }
    row_start = p;
    p = f.row(base, p, k);
  }
  ERMCSI_RETURN_IF_ERROR(file.Append({base, static_cast<std::size_t>(p - base)}));
  return file.Commit();
}

}  // namespace ermcsi
