// SPDX-License-Identifier: Apache-2.0
// Helpers shared by the scene tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "../common/test_seed.hpp"
#include "stereowalk/hls/plane.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::scene::test {

using stereowalk::test::test_seed;

// The surface at the centre of left pixel (x, y), if any.
inline std::optional<SurfaceHit> surface_at(const RayCaster& caster, const CameraRig& rig,
                                            int x, int y) {
  const Eigen::Vector3d direction =
      (rig.world_from_left.linear() * pixel_ray(rig, x, y)).normalized();
  return caster.cast(rig.world_from_left.translation(), direction);
}

// Linear interpolation along a row, x within [0, width - 1].
inline double sample_row(const Plane<std::uint8_t>& image, double x, int y) {
  const int x0 = std::min(static_cast<int>(std::floor(x)), image.width() - 2);
  const double t = x - x0;
  return (1.0 - t) * image.at(x0, y) + t * image.at(x0 + 1, y);
}

// The q-quantile (0..1) of a sample, by partial sort of a copy; 0 for an empty sample.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}
inline double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

// Pixel (x, y) and its 7x3 neighbourhood are non-occluded with nearly the same true disparity:
// away from depth edges, where a pixel's footprint mixes two surfaces differently in the views.
template <typename Pair>
bool on_smooth_surface(const Pair& pair, int x, int y) {
  const float d = pair.gt_disparity.at(x, y);
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -3; dx <= 3; ++dx)
      if (pair.nonocc.at(x + dx, y + dy) != 255 ||
          !(std::abs(pair.gt_disparity.at(x + dx, y + dy) - d) < 0.5f))
        return false;
  return true;
}

// Where left pixel (x, y) lands in the right image (x - true disparity), for a photo-consistency
// check: only on a smooth non-occluded surface and with room for linear interpolation (and a
// shift of 2 px) inside the row; nullopt otherwise.
template <typename Pair>
std::optional<double> right_x_on_smooth_surface(const Pair& pair, int x, int y) {
  const float d = pair.gt_disparity.at(x, y);
  if (pair.nonocc.at(x, y) != 255 || !std::isfinite(d) || !on_smooth_surface(pair, x, y))
    return std::nullopt;
  const double xr = x - static_cast<double>(d);
  if (xr < 0.0 || xr + 2.0 > pair.right.width() - 1) return std::nullopt;
  return xr;
}

}  // namespace stereowalk::scene::test
