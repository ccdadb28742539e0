// Shortest round-trip decimals of doubles, byte for byte what fmt's "{}" prints, for the trajectory
// CSV (src/report/trajectory_csv.cpp), where formatting 420,000 numbers per 20 s run is the output
// path's whole cost. Internal to the report stage.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace ermcsi {

/// The longest text either writer produces: "-2.2250738585072014e-308" (24 characters).
inline constexpr std::size_t kShortestDoubleMaxChars = 24;
/// Bytes from `p` that the writers may store to: they move digits in whole 16- and 32-byte blocks,
/// so bytes past the returned end are scratch (the next value overwrites them).
inline constexpr std::size_t kShortestDoubleWriteSlack = 48;

/// Writes `v` at `p` exactly as fmt::format("{}", v) does (fmt 9: Dragonbox's shortest digits;
/// fixed notation for decimal exponents in [-4, 16), else "d.ddde±XX"; "-0", "inf", "nan") and
/// returns the end. Needs kShortestDoubleWriteSlack writable bytes at `p`.
char* write_shortest_double(char* p, double v);

/// Writes v's sign and |N| / 10^4 with trailing zeros dropped, for v the double nearest to that
/// decimal: the text write_shortest_double gives v (see write_short_decimal).
char* write_scaled_decimal(char* p, double v, std::int64_t n);

/// The cheap exact path for decimals with at most 4 places (the 1 ms time grid, piecewise-constant
/// references, saturation limits, 0): if |v| < 1e10 and v is the double nearest to N / 10^4 for an
/// integer N, writes what write_shortest_double would and returns the end; otherwise writes
/// nothing and returns nullptr. Inline: the test is a dozen instructions, and most values fail it.
/// Needs kShortestDoubleWriteSlack writable bytes at `p`.
inline char* write_short_decimal(char* p, double v) {
  if (!(std::fabs(v) < 1e10)) return nullptr;  // also NaN
  const double scaled = v * 1e4;
  // Any nearby N will do: the exact test below decides (N < 2^53 converts exactly, and the
  // division is correctly rounded, so it yields the double nearest to N / 10^4).
  const auto n = static_cast<std::int64_t>(scaled < 0.0 ? scaled - 0.5 : scaled + 0.5);
  if (static_cast<double>(n) / 1e4 != v) return nullptr;
  return write_scaled_decimal(p, v, n);
}

}  // namespace ermcsi
