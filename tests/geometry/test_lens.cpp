// SPDX-License-Identifier: Apache-2.0
// geometry's lens model: the ray behind a raw pixel inverts the projection to 1e-12, over the
// whole image of a lens like the simulator's and a stronger one.
#include <algorithm>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/geometry/lens.hpp"

namespace {

namespace geometry = stereowalk::geometry;

TEST(Lens, RawRayInvertsTheProjection) {
  const std::uint64_t seed = stereowalk::test::test_seed(8);
  std::mt19937_64 random(seed);
  const geometry::LensIntrinsics lenses[] = {
      {201.2, 200.4, 177.6, 142.1, {-0.03, 0.005, 2e-4, -3e-4, 0.0}},
      {305.0, 303.0, 170.0, 150.0, {-0.25, 0.08, 1e-3, -8e-4, -0.01}}};
  for (const auto& lens : lenses) {
    std::uniform_real_distribution<double> u(-20.0, 372.0), v(-20.0, 308.0);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      const double pu = u(random), pv = v(random);
      const Eigen::Vector3d ray = geometry::raw_ray(lens, pu, pv);
      ASSERT_EQ(ray.z(), 1.0);
      const Eigen::Vector2d back = geometry::project_raw(lens, 0.7 * ray);
      worst = std::max(worst, (back - Eigen::Vector2d(pu, pv)).norm());
    }
    std::printf("fx %.0f k1 %.2f: worst reprojection %.2e px\n", lens.fx, lens.distortion[0],
                worst);
    EXPECT_LT(worst, 1e-9);  // 1e-12 in normalized coordinates is 2e-10 px at fx 200
  }
}

TEST(Lens, RectifiedIdentityIsTheLens) {
  geometry::StereoCalibration c;
  c.left = {201.2, 200.4, 177.6, 142.1, {-0.03, 0.005, 2e-4, -3e-4, 0.0}};
  c.proj_left << 201.2, 0, 177.6, 0, 0, 200.4, 142.1, 0, 0, 0, 1, 0;
  // With R1 = I and P1 = the lens' own matrix, rectified (u, v) is the undistorted pixel.
  const Eigen::Vector3d ray = geometry::raw_ray(c.left, 20.5, 270.25);
  const Eigen::Vector2d undistorted(201.2 * ray.x() + 177.6, 200.4 * ray.y() + 142.1);
  const Eigen::Vector2d raw =
      geometry::raw_from_rectified(c, geometry::Side::Left, undistorted.x(), undistorted.y());
  EXPECT_NEAR(raw.x(), 20.5, 1e-9);
  EXPECT_NEAR(raw.y(), 270.25, 1e-9);
}

}  // namespace
