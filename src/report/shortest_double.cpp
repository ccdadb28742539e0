// Hand-written on top of fmt's own Dragonbox (fmt::detail::dragonbox::to_decimal, exported by
// libfmt): fmt's generic float writer around it (format specs, locale digit grouping, padding)
// cost more instructions per value than Dragonbox itself, and the CSV needs none of that. The digit
// layout below mirrors fmt 9's do_write_float for an empty spec; tests/report/test_shortest_double
// compares it with fmt::format("{}") on real trajectories and hard cases, so a fmt that prints
// differently fails there rather than in a user's file.
#include "shortest_double.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ermcsi {
namespace {

struct DigitPairs {
  char c[200];  // "00", "01", ..., "99"
};
constexpr DigitPairs make_pairs() {
  DigitPairs p{};
  for (int i = 0; i < 100; ++i) {
    p.c[2 * i] = static_cast<char>('0' + i / 10);
    p.c[2 * i + 1] = static_cast<char>('0' + i % 10);
  }
  return p;
}
constexpr DigitPairs kPairs = make_pairs();

constexpr std::uint64_t kAsciiZeros = 0x3030303030303030u;

// The 8 decimal digits of x < 10^8, leading zeros included, as 8 ASCII bytes in memory order
// (little-endian). SWAR (P. Khuong's method): split into 4-digit halves, then pairs, then
// digits, each lane at once. Exact for every x < 10^8: 10486 / 2^20 and 103 / 2^10 are within
// the rounding slack of 1/100 and 1/10 for lanes below 10^4 and 100 (checked exhaustively in
// tests/report/test_shortest_double.cpp), and no lane overflows into the next.
inline std::uint64_t ascii8(std::uint32_t x) {
  const std::uint64_t halves = (x / 10000) | (static_cast<std::uint64_t>(x % 10000) << 32);
  const std::uint64_t hundreds = ((halves * 10486) >> 20) & 0x0000007F0000007Fu;
  const std::uint64_t pairs = hundreds | ((halves - 100 * hundreds) << 16);
  const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000F000F000F000Fu;
  return (tens | ((pairs - 10 * tens) << 8)) + kAsciiZeros;
}

// The decimal digits of 0 < x < 10^17 (any shortest double significand), written so that they
// end just before `end` (17 bytes before it are used); returns the first digit.
char* digits_before(char* end, std::uint64_t x) {
  const std::uint64_t high = x / 100000000u;
  const auto low = static_cast<std::uint32_t>(x - high * 100000000u);
  const auto top = static_cast<std::uint32_t>(high / 100000000u);  // 0..9
  const auto mid = static_cast<std::uint32_t>(high - top * std::uint64_t{100000000u});
  const std::uint64_t mid8 = ascii8(mid), low8 = ascii8(low);
  end[-17] = static_cast<char>('0' + top);
  std::memcpy(end - 16, &mid8, 8);
  std::memcpy(end - 8, &low8, 8);
  if (top != 0) return end - 17;
  // The first non-'0' byte is the lowest non-zero byte of (digits - "00000000").
  if (const std::uint64_t m = mid8 - kAsciiZeros; m != 0) return end - 16 + __builtin_ctzll(m) / 8;
  return end - 8 + __builtin_ctzll(low8 - kAsciiZeros) / 8;  // x > 0: some digit is non-zero
}

// "d.ddde-05", "de+300": fmt writes at least two exponent digits and always the sign.
char* write_exponential(char* p, const char* d, int n, int exp10) {
  *p++ = d[0];
  if (n > 1) {
    *p = '.';
    std::memcpy(p + 1, d + 1, 16);  // n - 1 <= 16 digits
    p += n;
  }
  *p++ = 'e';
  *p++ = exp10 < 0 ? '-' : '+';
  auto e = static_cast<std::uint32_t>(exp10 < 0 ? -exp10 : exp10);  // <= 324
  if (e >= 100) {
    *p++ = static_cast<char>('0' + e / 100);
    e %= 100;
  }
  std::memcpy(p, kPairs.c + 2 * e, 2);
  return p + 2;
}

}  // namespace

char* write_shortest_double(char* p, double v) {
  if (!std::isfinite(v)) return fmt::format_to(p, "{}", v);
  if (std::signbit(v)) {
    *p++ = '-';
    v = -v;
  }
  if (v == 0.0) {
    *p = '0';
    return p + 1;
  }
  const auto dec = fmt::detail::dragonbox::to_decimal(v);  // v = significand · 10^exponent
  // The digits end at buf + 32 and are followed by '0's: the integer case copies those as the
  // trailing zeros, and every block copy below reads initialised bytes.
  char buf[64];
  char* const end = buf + 32;
  std::memset(end, '0', 32);
  const char* d = digits_before(end, dec.significand);  // n <= 17 digits
  const int n = static_cast<int>(end - d);
  const int exp10 = dec.exponent + n - 1;  // of the first digit
  if (exp10 < -4 || exp10 >= 16) return write_exponential(p, d, n, exp10);
  if (dec.exponent >= 0) {  // 1234e5 -> 123400000 (n + exponent <= 16 characters)
    std::memcpy(p, d, 16);
    return p + n + dec.exponent;
  }
  const int int_digits = exp10 + 1;
  if (int_digits > 0) {  // 1234e-2 -> 12.34 (at most 16 digits either side)
    std::memcpy(p, d, 16);
    p[int_digits] = '.';
    std::memcpy(p + int_digits + 1, d + int_digits, 16);
    return p + n + 1;
  }
  std::memcpy(p, "0.000", 5);  // 1234e-6 -> 0.001234 (0 to 3 zeros after the point)
  char* q = p + 2 - int_digits;
  std::memcpy(q, d, 32);  // n <= 17 digits
  return q + n;
}

// Exactness of write_short_decimal: if double(N) / 1e4 == v, the decimal x = N / 10^4 lies in
// v's rounding interval. With |v| < 1e10 the ulp of v is at most 2^-19 < 10^-5, while any other
// decimal with no more significant digits than x differs from x by at least 10^-5 (both are
// multiples of x's last digit's place, or of a tenth of it when they straddle a power of ten). So
// x, trailing zeros dropped, is the unique shortest round-trip decimal: Dragonbox's answer, which
// fmt prints in fixed notation (its exponent is in [-4, 10)).
char* write_scaled_decimal(char* p, double v, std::int64_t n) {
  if (std::signbit(v)) *p++ = '-';  // "-0" too, as fmt prints it
  const std::uint64_t a = n < 0 ? 0 - static_cast<std::uint64_t>(n) : static_cast<std::uint64_t>(n);
  const std::uint64_t whole = a / 10000;
  const auto frac = static_cast<std::uint32_t>(a % 10000);
  if (whole == 0) {
    *p++ = '0';
  } else {
    char buf[48];
    char* const end = buf + 24;
    std::memset(end, 0, 16);
    const char* d = digits_before(end, whole);  // <= 10 digits
    std::memcpy(p, d, 16);
    p += end - d;
  }
  if (frac == 0) return p;
  *p = '.';
  std::memcpy(p + 1, kPairs.c + 2 * (frac / 100), 2);
  std::memcpy(p + 3, kPairs.c + 2 * (frac % 100), 2);
  const int trailing_zeros = frac % 1000 == 0 ? 3 : frac % 100 == 0 ? 2 : frac % 10 == 0 ? 1 : 0;
  return p + 5 - trailing_zeros;
}

}  // namespace ermcsi
