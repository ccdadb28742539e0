// Resource limits (issue 6): inputs beyond these would exhaust memory or run for hours, so they
// are refused before any work with a one-line message that names the limit and how to raise it.
// They are compile-time constants on purpose — a typo such as duration = 2e7 must not start a
// month-long run — so going beyond one means editing this file and rebuilding.
#pragma once

#include <string>

#include "ermcsi/core/status.h"

namespace ermcsi::limits {

inline constexpr long long kMaxDof = 64;         ///< joints m (dense m·n x m·n matrices)
inline constexpr long long kMaxModelOrder = 16;  ///< reference-model order n per joint
inline constexpr long long kMaxLinks = 16;       ///< links of the planar arm
inline constexpr double kMaxDuration = 1e6;      ///< simulated time per run, s
inline constexpr double kMaxSamples = 1e8;       ///< controller samples / noise holds per run
inline constexpr long long kMaxEvaluations = 10'000'000;  ///< simulations per tuning run
inline constexpr long long kMaxThreads = 256;             ///< worker threads
inline constexpr long long kMaxCampaignSamples = 1'000'000;  ///< samples per robustness campaign

/// " (a resource limit: raise ermcsi::limits::<constant> in include/ermcsi/core/limits.h and
/// rebuild)", appended to the range message of a field bounded by a resource limit.
std::string raise_hint(const char* constant);

/// Error unless lower <= value <= limit; the message names the field, the range and the hint.
Status require_int_within_limit(const std::string& field, long long value, long long lower,
                                long long limit, const char* constant);

}  // namespace ermcsi::limits
