#include "ermcsi/campaign/sampling.h"

#include <fmt/format.h>

#include <boost/random/sobol.hpp>
#include <numeric>

#include "ermcsi/core/limits.h"

namespace ermcsi {

namespace {

// The u of (seed, sample, dimension) for Monte Carlo and the Latin-hypercube jitter: a hash
// chain, so a sample's values do not depend on N or on the order samples are drawn in.
double hashed_unit(std::uint64_t seed, std::uint64_t stream, std::uint64_t i, std::uint64_t j) {
  return unit_from_bits(splitmix64(splitmix64(splitmix64(seed ^ stream) + i) + j));
}

// A uniform integer in [0, n) from 64 random bits (modulo; the bias is below n / 2^64).
std::uint64_t below(std::uint64_t bits, std::uint64_t n) { return bits % n; }

std::vector<std::vector<double>> latin_hypercube(long n, int d, std::uint64_t seed) {
  std::vector<std::vector<double>> rows(n, std::vector<double>(d));
  std::vector<long> perm(n);
  for (int j = 0; j < d; ++j) {
    std::iota(perm.begin(), perm.end(), 0L);
    std::uint64_t state = splitmix64(seed ^ 0x4C48ULL) + static_cast<std::uint64_t>(j);
    for (long i = n - 1; i > 0; --i) {  // Fisher–Yates with our own generator (portable)
      state = splitmix64(state);
      std::swap(perm[i], perm[below(state, static_cast<std::uint64_t>(i) + 1)]);
    }
    for (long i = 0; i < n; ++i)
      rows[i][j] = (static_cast<double>(perm[i]) + hashed_unit(seed, 0x4A49ULL, i, j)) /
                   static_cast<double>(n);
  }
  return rows;
}

std::vector<std::vector<double>> sobol(long n, int d, std::uint64_t seed) {
  std::vector<std::vector<double>> rows(n, std::vector<double>(d));
  if (d == 0) return rows;
  boost::random::sobol engine(static_cast<std::size_t>(d));  // starts at point 1, not the origin
  std::vector<std::uint64_t> shift(d);
  for (int j = 0; j < d; ++j) shift[j] = splitmix64(splitmix64(seed ^ 0x534FULL) + j);
  for (long i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) rows[i][j] = unit_from_bits(engine() ^ shift[j]);
  return rows;
}

}  // namespace

std::string to_string(SamplingMethod m) {
  switch (m) {
    case SamplingMethod::kMonteCarlo: return "monte-carlo";
    case SamplingMethod::kLatinHypercube: return "latin-hypercube";
    case SamplingMethod::kSobol: return "sobol";
  }
  return "";
}

Expected<SamplingMethod> parse_sampling_method(const std::string& text, const std::string& field) {
  for (auto m : {SamplingMethod::kMonteCarlo, SamplingMethod::kLatinHypercube, SamplingMethod::kSobol})
    if (text == to_string(m)) return m;
  return invalid_input(fmt::format("{}: unknown sampling '{}' (monte-carlo, latin-hypercube, sobol)",
                                   field, text));
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

double unit_from_bits(std::uint64_t x) {
  return (static_cast<double>(x >> 11) + 0.5) * 0x1.0p-53;
}

Expected<std::vector<std::vector<double>>> unit_design(SamplingMethod method, long n, int d,
                                                       std::uint64_t seed) {
  ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit("samples", n, 1,
                                                          limits::kMaxCampaignSamples,
                                                          "kMaxCampaignSamples"));
  if (d < 0 || d > 3667)
    return invalid_input(fmt::format("design dimension {} is out of range [0, 3667]", d));
  switch (method) {
    case SamplingMethod::kLatinHypercube: return latin_hypercube(n, d, seed);
    case SamplingMethod::kSobol: return sobol(n, d, seed);
    case SamplingMethod::kMonteCarlo: break;
  }
  std::vector<std::vector<double>> rows(n, std::vector<double>(d));
  for (long i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) rows[i][j] = hashed_unit(seed, 0x4D43ULL, i, j);
  return rows;
}

}  // namespace ermcsi
