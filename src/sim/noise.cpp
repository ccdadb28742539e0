#include "ermcsi/sim/noise.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"

namespace ermcsi {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Uniform on (0, 1): 53 random bits, never 0 (log(0) in Box–Muller).
double uniform_open(std::mt19937_64& gen) {
  return (static_cast<double>(gen() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

}  // namespace

Status NoiseOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(require_greater("noise.hold", hold, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_in_range("noise.velocity_sigma", velocity_sigma, 0.0, 1e6));
  ERMCSI_RETURN_IF_ERROR(require_greater("noise.velocity_clip", velocity_clip, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_in_range("noise.position_sigma", position_sigma, 0.0, 1e6));
  ERMCSI_RETURN_IF_ERROR(require_greater("noise.position_clip", position_clip, 0.0));
  return Status::Ok();
}

std::vector<double> gaussian_stream(std::uint64_t seed, std::uint64_t stream, long count) {
  std::mt19937_64 gen(splitmix64(seed ^ splitmix64(stream + 0x5851F42D4C957F2DULL)));
  std::vector<double> out;
  out.reserve(static_cast<size_t>(count));
  while (static_cast<long>(out.size()) < count) {
    const double u1 = uniform_open(gen), u2 = uniform_open(gen);
    const double rad = std::sqrt(-2.0 * std::log(u1));
    out.push_back(rad * std::cos(2.0 * M_PI * u2));
    if (static_cast<long>(out.size()) < count) out.push_back(rad * std::sin(2.0 * M_PI * u2));
  }
  return out;
}

Expected<NoiseSequence> NoiseSequence::create(const NoiseOptions& options, int dof,
                                              double duration) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  NoiseSequence s;
  s.enabled_ = options.enabled();
  s.dof_ = dof;
  s.hold_ = options.hold;
  if (!s.enabled_) return s;
  const double count = std::floor(duration / options.hold) + 2.0;
  if (count > limits::kMaxSamples)
    return invalid_input(fmt::format(
        "noise.hold: {} s gives {} samples over {} s; at most {} are allowed{}",
        format_number(options.hold), count, format_number(duration),
        format_number(limits::kMaxSamples), limits::raise_hint("kMaxSamples")));
  s.count_ = static_cast<long>(count);
  s.pos_.assign(static_cast<size_t>(dof * s.count_), 0.0);
  s.vel_.assign(static_cast<size_t>(dof * s.count_), 0.0);
  for (int j = 0; j < dof; ++j) {
    // Streams 2j (velocity) and 2j+1 (position): independent per joint and per signal, and the
    // velocity noise does not change when position noise is switched on.
    const auto fill = [&](std::vector<double>& dst, std::uint64_t stream, double sigma,
                          double clip) {
      const std::vector<double> z = gaussian_stream(options.seed, stream, s.count_);
      for (long k = 0; k < s.count_; ++k)
        dst[static_cast<size_t>(j * s.count_ + k)] =
            std::clamp(sigma * z[static_cast<size_t>(k)], -clip, clip);
    };
    if (options.velocity)
      fill(s.vel_, 2 * static_cast<std::uint64_t>(j), options.velocity_sigma,
           options.velocity_clip);
    if (options.position)
      fill(s.pos_, 2 * static_cast<std::uint64_t>(j) + 1, options.position_sigma,
           options.position_clip);
  }
  return s;
}

long NoiseSequence::interval(double t) const {
  if (!enabled_) return 0;
  const long k = static_cast<long>(std::floor(t / hold_));
  return std::clamp(k, 0L, count_ - 1);
}

double NoiseSequence::position(int joint, long k) const {
  return enabled_ ? pos_[static_cast<size_t>(joint * count_ + k)] : 0.0;
}
double NoiseSequence::velocity(int joint, long k) const {
  return enabled_ ? vel_[static_cast<size_t>(joint * count_ + k)] : 0.0;
}

std::vector<double> NoiseSequence::breakpoints(double t0, double t1) const {
  std::vector<double> out;
  if (!enabled_) return out;
  for (long k = static_cast<long>(std::floor(t0 / hold_)); k < count_; ++k) {
    const double t = static_cast<double>(k) * hold_;
    if (t >= t1) break;
    if (t > t0) out.push_back(t);
  }
  return out;
}

}  // namespace ermcsi
