// Counter-based Gaussian noise for the sensor: each value is a pure function of a seed and
// integer coordinates, so frames are reproducible bit for bit (std:: distributions are not).
// The same construction as the renderer's (sim/scene/src/noise.hpp), which is private to it.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace stereowalk::camera::noise {

// SplitMix64's finalizer: a bijective mix with good avalanche.
constexpr std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t hash(std::uint64_t seed, std::int64_t a, std::int64_t b) {
  return mix(seed ^ (static_cast<std::uint64_t>(a) * 0xd1b54a32d192ed03ULL) ^
             (static_cast<std::uint64_t>(b) * 0xaf251af3b0f025b5ULL));
}

// Uniform in [0, 1) from the top 53 bits.
constexpr double to_unit(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

// A standard normal value by Box-Muller from two hashed uniforms.
inline double gaussian(std::uint64_t seed, std::int64_t a, std::int64_t b) {
  const std::uint64_t h1 = hash(seed, a, b);
  const std::uint64_t h2 = mix(h1);
  const double u1 = 1.0 - to_unit(h1);  // (0, 1]: the log stays finite
  const double u2 = to_unit(h2);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace stereowalk::camera::noise
