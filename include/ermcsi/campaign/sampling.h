// Sampling designs in the unit cube (0, 1)^d: seeded plain Monte Carlo, Latin hypercube and a
// digitally shifted Sobol sequence (Boost.Random's Joe–Kuo direction numbers). Each design is a
// pure function of (method, N, d, seed): the same on every machine, thread count and MPI rank.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"

namespace ermcsi {

enum class SamplingMethod {
  kMonteCarlo,      ///< independent uniforms; sample i does not depend on N
  kLatinHypercube,  ///< each dimension's N strata hit once, seeded permutations and jitter
  kSobol,           ///< Sobol points 1..N (the origin skipped), XOR-shifted per dimension by seed
};
/// "monte-carlo", "latin-hypercube", "sobol".
std::string to_string(SamplingMethod m);
Expected<SamplingMethod> parse_sampling_method(const std::string& text, const std::string& field);

/// splitmix64 (Steele et al. 2014), the seeding hash of every stream here.
std::uint64_t splitmix64(std::uint64_t x);
/// A uniform in (0, 1) from 64 random bits: ((x >> 11) + 0.5) 2^-53, never 0 or 1.
double unit_from_bits(std::uint64_t x);

/// N rows of d values in (0, 1). d may be 0 (rows are empty). Sobol: d <= 3667.
Expected<std::vector<std::vector<double>>> unit_design(SamplingMethod method, long n, int d,
                                                       std::uint64_t seed);

}  // namespace ermcsi
