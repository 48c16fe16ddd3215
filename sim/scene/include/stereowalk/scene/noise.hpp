// SPDX-License-Identifier: Apache-2.0
// Counter-based randomness for the simulated world (the renderer's textures and noise, the
// camera sensor model's read noise): every random value is a pure function of a seed and
// integer coordinates, so images are reproducible and independent of evaluation order and
// thread count. (std:: distributions are not specified bit for bit.)
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace stereowalk::scene::noise {

// SplitMix64's finalizer: a bijective mix with good avalanche.
constexpr std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Hash of a lattice point or pixel: each coordinate times its own odd constant, then one mix.
// One mix, not two, because this is the texture's inner loop.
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
  const double u1 = 1.0 - to_unit(h1);  // (0, 1]: log stays finite
  const double u2 = to_unit(h2);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// Smooth value noise in [-1, 1] on the unit integer lattice (quintic fade, C2 continuous).
inline double value_noise(std::uint64_t seed, double x, double y) {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  const double tx = x - fx;
  const double ty = y - fy;
  const auto corner = [seed](std::int64_t i, std::int64_t j) {
    return 2.0 * to_unit(hash(seed, i, j)) - 1.0;
  };
  const auto fade = [](double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); };
  const double sx = fade(tx);
  const double sy = fade(ty);
  const double c00 = corner(ix, iy);
  const double c10 = corner(ix + 1, iy);
  const double c01 = corner(ix, iy + 1);
  const double c11 = corner(ix + 1, iy + 1);
  const double top = c00 + sx * (c10 - c00);
  const double bottom = c01 + sx * (c11 - c01);
  return top + sy * (bottom - top);
}

// Fractal sum of `octaves` value-noise layers, wavelength halving and amplitude times `gain`
// each octave; normalized so the result stays within [-1, 1]. Each octave's lattice is rotated
// and shifted against the previous one, so no grid direction shows through.
inline double fbm(std::uint64_t seed, double x, double y, int octaves, double gain) {
  // Rotation by the golden angle (2.39996 rad) per octave.
  constexpr double kCos = -0.7373688780783197;
  constexpr double kSin = 0.6754902942615238;
  double sum = 0.0;
  double norm = 0.0;
  double amplitude = 1.0;
  for (int o = 0; o < octaves; ++o) {
    const std::uint64_t octave_seed = mix(seed + static_cast<std::uint64_t>(o));
    sum += amplitude * value_noise(octave_seed, x, y);
    norm += amplitude;
    amplitude *= gain;
    const double rx = 2.0 * (kCos * x - kSin * y) + 0.37;
    const double ry = 2.0 * (kSin * x + kCos * y) + 0.71;
    x = rx;
    y = ry;
  }
  return sum / norm;
}

}  // namespace stereowalk::scene::noise
