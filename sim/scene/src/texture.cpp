// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/scene/texture.hpp"

#include <cmath>
#include <numbers>

#include "stereowalk/scene/noise.hpp"

namespace stereowalk::scene {

namespace {

double fraction(double t) { return t - std::floor(t); }

double carpet(const Carpet& c, const Eigen::Vector2d& uv) {
  // Blotches: wavelengths 16, 8, 4, 2, 1 cm; fibres: 4 and 2 mm. A 5 cm baseline head sees
  // the fibres only within about a metre, as the paper's figure 4 shows (reliability is higher
  // near the camera).
  const double blotch = noise::fbm(c.seed, uv.x() / 0.16, uv.y() / 0.16, 5, 0.65);
  const double fibre =
      noise::fbm(noise::mix(c.seed ^ 0xf1b4e5ULL), uv.x() / 0.004, uv.y() / 0.004, 2, 0.7);
  return c.mean + c.contrast * (38.0 * blotch + 48.0 * fibre);
}

double wood(const Wood& w, const Eigen::Vector2d& uv) {
  // Grain lines run along v (vertical on a box side), bent by low-frequency noise; fine streaks
  // run along them too.
  const double warp = noise::fbm(w.seed, uv.x() / 0.08, uv.y() / 0.25, 3, 0.5);
  const double ring =
      0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * (uv.x() / w.ring_period + 2.0 * warp));
  const double streak =
      noise::value_noise(noise::mix(w.seed ^ 0x5eedULL), uv.x() / 0.002, uv.y() / 0.05);
  return w.mean + 60.0 * (ring * ring - 0.33) + 18.0 * streak;
}

double speckle(const Speckle& s, const Eigen::Vector2d& uv) {
  const double n = noise::fbm(s.seed, uv.x() / s.cell, uv.y() / s.cell, 2, 0.5);
  return s.mean + s.contrast * std::tanh(3.0 * n);
}

}  // namespace

double albedo(const Texture& texture, const Eigen::Vector2d& uv) {
  struct Visitor {
    const Eigen::Vector2d& uv;
    double operator()(const Carpet& c) const { return carpet(c, uv); }
    double operator()(const WhiteSheet& w) const { return w.level; }
    double operator()(const Stripes& s) const {
      return fraction(uv.x() / s.period) < s.duty ? s.light : s.dark;
    }
    double operator()(const Wood& w) const { return wood(w, uv); }
    double operator()(const Speckle& s) const { return speckle(s, uv); }
    double operator()(const Checker& c) const {
      const auto parity = static_cast<long long>(std::floor(uv.x() / c.cell)) +
                          static_cast<long long>(std::floor(uv.y() / c.cell));
      return (parity & 1) != 0 ? c.light : c.dark;
    }
    double operator()(const CalibrationBoard& b) const {
      // Square coordinates from the board's corner: 0..columns + 1, 0..rows + 1.
      const double su = uv.x() / b.square + 0.5 * (b.columns + 1);
      const double sv = uv.y() / b.square + 0.5 * (b.rows + 1);
      if (su < 0 || sv < 0 || su >= b.columns + 1 || sv >= b.rows + 1) return b.light;
      const auto parity = static_cast<long long>(su) + static_cast<long long>(sv);
      return (parity & 1) != 0 ? b.light : b.dark;
    }
  };
  return std::visit(Visitor{uv}, texture);
}

}  // namespace stereowalk::scene
