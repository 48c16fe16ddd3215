// Helpers shared by the scene tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::scene::test {

// The seed of a randomized test: STEREOWALK_TEST_SEED if set, else `fallback`; always printed
// so a failure can be repeated.
inline std::uint64_t test_seed(std::uint64_t fallback) {
  std::uint64_t seed = fallback;
  if (const char* env = std::getenv("STEREOWALK_TEST_SEED")) seed = std::stoull(env);
  std::printf("seed = %llu (set STEREOWALK_TEST_SEED to repeat)\n",
              static_cast<unsigned long long>(seed));
  return seed;
}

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

}  // namespace stereowalk::scene::test
