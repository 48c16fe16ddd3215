// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "scene_test_util.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk::scene {
namespace {

using test::surface_at;
using test::test_seed;

using test::median;

// Variance of the 5x5 window around (x, y).
double local_variance(const Plane<std::uint8_t>& image, int x, int y) {
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const double v = image.at(x + dx, y + dy);
      sum += v;
      sum_sq += v * v;
    }
  return sum_sq / 25.0 - (sum / 25.0) * (sum / 25.0);
}

TEST(Textures, AreDeterministicFromTheirSeed) {
  const std::uint64_t seed = test_seed(99);
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(-3.7, 12.01)}) {
    EXPECT_EQ(albedo(Carpet{seed}, uv), albedo(Carpet{seed}, uv));
    EXPECT_NE(albedo(Carpet{seed}, uv), albedo(Carpet{seed + 1}, uv));
    EXPECT_NE(albedo(Wood{seed}, uv), albedo(Wood{seed + 1}, uv));
    EXPECT_NE(albedo(Speckle{seed}, uv), albedo(Speckle{seed + 1}, uv));
    EXPECT_EQ(albedo(WhiteSheet{}, uv), 235.0);
  }
  EXPECT_EQ(albedo(Stripes{0.05}, {0.01, 0.0}), 200.0);
  EXPECT_EQ(albedo(Stripes{0.05}, {0.04, 0.0}), 40.0);
  EXPECT_EQ(albedo(Stripes{0.05}, {0.06, 7.0}), 200.0);
  EXPECT_EQ(albedo(Checker{0.05}, {0.01, 0.01}), 50.0);
  EXPECT_EQ(albedo(Checker{0.05}, {0.06, 0.01}), 190.0);
}

// Figure 4 of the paper: the white sheet is texture-less (only sensor noise), the carpet near
// the feet has visible texture.
TEST(Textures, SheetHasTinyLocalVarianceAndNearCarpetMuchLarger) {
  const World world = make_scene("default");
  const RayCaster caster(world);
  const CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.supersample = 2;
  const RenderedPair pair = render(world, rig, sensor, test_seed(5));

  // Label pixel centres: on the sheet (decal 0) or on the carpet within 0.8 m depth.
  enum Label : std::uint8_t { kOther, kSheet, kNearCarpet, kFarCarpet };
  Plane<std::uint8_t> labels(rig.width, rig.height, kOther);
  for (int y = 0; y < rig.height; ++y)
    for (int x = 0; x < rig.width; ++x) {
      const auto hit = surface_at(caster, rig, x, y);
      if (!hit) continue;
      if (hit->kind == SurfaceHit::Kind::Decal && hit->index == 0) labels.at(x, y) = kSheet;
      if (hit->kind == SurfaceHit::Kind::Floor)
        labels.at(x, y) = pair.gt_depth.at(x, y) < 0.8f ? kNearCarpet : kFarCarpet;
    }
  std::vector<double> sheet;
  std::vector<double> near_carpet;
  std::vector<double> far_carpet;
  for (int y = 3; y < rig.height - 3; ++y)
    for (int x = 3; x < rig.width - 3; ++x) {
      const std::uint8_t label = labels.at(x, y);
      bool uniform = label != kOther;
      for (int dy = -3; dy <= 3 && uniform; ++dy)
        for (int dx = -3; dx <= 3 && uniform; ++dx) uniform = labels.at(x + dx, y + dy) == label;
      if (!uniform) continue;
      const double v = local_variance(pair.left, x, y);
      (label == kSheet ? sheet : label == kNearCarpet ? near_carpet : far_carpet).push_back(v);
    }
  ASSERT_GT(sheet.size(), 2000U);
  ASSERT_GT(near_carpet.size(), 10000U);
  const double sheet_var = median(sheet);
  const double near_var = median(near_carpet);
  const double far_var = median(far_carpet);
  std::printf("median 5x5 variance: sheet %.2f, carpet < 0.8 m %.1f, carpet beyond %.1f\n",
              sheet_var, near_var, far_var);
  EXPECT_LT(sheet_var, 2.0);  // noise sigma 1 plus rounding
  EXPECT_GT(near_var, 40.0);
  EXPECT_GT(near_var, 20.0 * sheet_var);
}

// Autocorrelation of a row segment, peak lag with parabolic sub-pixel refinement, searched
// from min_lag to max_lag.
double autocorrelation_peak(const Plane<std::uint8_t>& image, int y, int x0, int x1, int min_lag,
                            int max_lag) {
  double mean = 0.0;
  for (int x = x0; x < x1; ++x) mean += image.at(x, y);
  mean /= (x1 - x0);
  std::vector<double> r(static_cast<std::size_t>(max_lag + 2), 0.0);
  for (int lag = 0; lag <= max_lag + 1; ++lag) {
    double s = 0.0;
    for (int x = x0; x + lag < x1; ++x) s += (image.at(x, y) - mean) * (image.at(x + lag, y) - mean);
    r[static_cast<std::size_t>(lag)] = s / (x1 - x0 - lag);
  }
  int best = min_lag;
  for (int lag = min_lag; lag <= max_lag; ++lag)
    if (r[static_cast<std::size_t>(lag)] > r[static_cast<std::size_t>(best)]) best = lag;
  const double a = r[static_cast<std::size_t>(best - 1)];
  const double b = r[static_cast<std::size_t>(best)];
  const double c = r[static_cast<std::size_t>(best + 1)];
  const double denom = a - 2.0 * b + c;
  return best + (denom < 0.0 ? 0.5 * (a - c) / denom : 0.0);
}

TEST(Textures, StripesArePeriodicWithTheConfiguredPeriodInPixels) {
  const CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.supersample = 2;
  for (const double period : {0.025, 0.04, 0.06}) {
    SCOPED_TRACE("period " + std::to_string(period) + " m");
    const World world = make_stripes_scene(period, 0.7);
    const RayCaster caster(world);
    const RenderedPair pair = render(world, rig, sensor, test_seed(11));
    int rows = 0;
    for (int y = 5; y < rig.height; y += 10) {
      const auto hit = surface_at(caster, rig, rig.width / 2, y);
      if (!hit || hit->kind != SurfaceHit::Kind::Box) continue;
      // The panel is a plane x = const and the camera has no roll or yaw: depth is constant
      // along the row, so the stripes repeat every fx * period / depth pixels.
      const double depth = pair.gt_depth.at(rig.width / 2, y);
      EXPECT_NEAR(pair.gt_depth.at(20, y), depth, 1e-5);
      const double expected = rig.fx * period / depth;
      const double measured = autocorrelation_peak(
          pair.left, y, 20, rig.width - 20, static_cast<int>(0.6 * expected),
          static_cast<int>(1.4 * expected) + 1);
      EXPECT_NEAR(measured, expected, 0.35) << "row " << y << " depth " << depth;
      ++rows;
    }
    EXPECT_GT(rows, 8);
  }
}

}  // namespace
}  // namespace stereowalk::scene
