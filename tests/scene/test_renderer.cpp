// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "scene_test_util.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk::scene {
namespace {

using test::sample_row;
using test::test_seed;

using test::median;
using test::right_x_on_smooth_surface;
using test::quantile;

TEST(Renderer, SameSeedSameImagesOtherSeedDifferent) {
  const std::uint64_t seed = test_seed(20240611);
  const World world = make_random_scene(seed);
  const CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.supersample = 2;
  const RenderedPair a = render(world, rig, sensor, seed, 1);
  const RenderedPair b = render(world, rig, sensor, seed, 2);  // thread count must not matter
  EXPECT_EQ(a.left, b.left);
  EXPECT_EQ(a.right, b.right);
  EXPECT_EQ(a.nonocc, b.nonocc);
  for (std::size_t i = 0; i < a.gt_disparity.size(); ++i) {
    const float da = a.gt_disparity.data()[i];
    const float db = b.gt_disparity.data()[i];
    ASSERT_TRUE(da == db || (std::isinf(da) && std::isinf(db))) << "pixel " << i;
  }

  // Another noise seed: same ground truth, different pixels.
  const RenderedPair other_noise = render(world, rig, sensor, seed + 1);
  EXPECT_NE(a.left, other_noise.left);
  EXPECT_NE(a.right, other_noise.right);
  EXPECT_EQ(a.nonocc, other_noise.nonocc);

  // Another scene seed: another scene.
  const RenderedPair other_scene = render(make_random_scene(seed + 1), rig, sensor, seed);
  EXPECT_NE(a.left, other_scene.left);
}

TEST(Renderer, NoiseIsIndependentPerCameraWithTheConfiguredSigma) {
  // A uniform floor shows only the noise: its spread is sigma, left and right uncorrelated.
  World world;
  world.floor = WhiteSheet{120};
  const CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.noise_sigma = 3.0;
  sensor.right_gain = 1.0;
  sensor.right_offset = 0.0;
  const RenderedPair pair = render(world, rig, sensor, test_seed(7));
  double sum_l = 0, sum_r = 0, sum_ll = 0, sum_rr = 0, sum_lr = 0;
  int n = 0;
  for (int y = 100; y < rig.height; ++y)
    for (int x = 0; x < rig.width; ++x) {
      const double l = pair.left.at(x, y) - 120.0;
      const double r = pair.right.at(x, y) - 120.0;
      sum_l += l, sum_r += r, sum_ll += l * l, sum_rr += r * r, sum_lr += l * r;
      ++n;
    }
  EXPECT_NEAR(sum_l / n, 0.0, 0.05);
  EXPECT_NEAR(sum_r / n, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(sum_ll / n), 3.0, 0.1);  // rounding adds 1/12 to the variance
  EXPECT_NEAR(std::sqrt(sum_rr / n), 3.0, 0.1);
  EXPECT_NEAR(sum_lr / n / 9.0, 0.0, 0.02);
}

// The renderer's own stereo consistency: where the left pixel's surface point is visible from
// the right camera, the right image at x - gt_disparity shows the same radiance, up to the
// gain/offset model, the noise and the interpolation of the texture between pixels.
TEST(Renderer, RightImageAtGroundTruthDisparityMatchesLeftAfterGainOffset) {
  const CameraRig rig = make_head_rig();
  SensorModel sensor;  // noise 1, right gain 1.08, offset -6
  // 4x4 supersampling as by default: with less, the carpet fibres alias, differently in
  // the two views. (The default scene has carpet enough; a floor-only scene adds nothing.)
  for (const char* name : {"default", "stripes"}) {
    SCOPED_TRACE(name);
    const RenderedPair pair = render(make_scene(name), rig, sensor, test_seed(3));
    std::vector<double> error;
    std::vector<double> error_off_by_two;  // the same with a wrong disparity, for scale
    for (int y = 1; y < rig.height - 1; ++y)
      for (int x = 3; x < rig.width - 3; ++x) {
        const auto right_x = right_x_on_smooth_surface(pair, x, y);
        if (!right_x) continue;
        const double xr = *right_x;
        const double radiance_left = (pair.left.at(x, y) - sensor.left_offset) / sensor.left_gain;
        const double predicted = sensor.right_gain * radiance_left + sensor.right_offset;
        error.push_back(std::abs(sample_row(pair.right, xr, y) - predicted));
        error_off_by_two.push_back(std::abs(sample_row(pair.right, xr - 2.0, y) - predicted));
      }
    ASSERT_GT(error.size(), 20000U);
    const double med = median(error);
    const double p75 = quantile(error, 0.75);
    const double p90 = quantile(error, 0.9);
    const double med_wrong = median(error_off_by_two);
    std::printf("%s: |right - predicted| median %.2f, 75%% %.2f, 90%% %.2f; at d+2: median %.2f\n",
                name, med, p75, p90, med_wrong);
    // Noise alone: two pixels with sigma 1 (times gain) differ by ~1.0 in median; texture
    // finer than a pixel adds interpolation error (the stripes' sharp bars most).
    EXPECT_LT(med, 2.5);
    EXPECT_LT(p75, 5.0);
    EXPECT_GT(med_wrong, 2.0 * med);
  }
}

// The same without noise on textures that are smooth at the scale of a pixel, where linear
// interpolation is nearly exact: the geometry and the gain/offset model agree to a fraction of a
// gray level.
TEST(Renderer, RightImageMatchesLeftExactlyOnSmoothTexturesWithoutNoise) {
  World world;
  world.floor = Speckle{1, 120, 60, 0.08};
  world.boxes.push_back(Box{{0.9, 0.2, 0.2}, {0.3, 0.3, 0.4}, 0.4, Speckle{2, 140, 60, 0.06}});
  world.boxes.push_back(make_wall({2.2, 3}, {2.2, -3}, 2.0, 0.1, Speckle{3, 100, 60, 0.1}));
  const CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.noise_sigma = 0.0;
  sensor.supersample = 2;
  const RenderedPair pair = render(world, rig, sensor, 1);
  std::vector<double> error;
  for (int y = 1; y < rig.height - 1; ++y)
    for (int x = 3; x < rig.width - 3; ++x) {
      const auto right_x = right_x_on_smooth_surface(pair, x, y);
      if (!right_x) continue;
      const double xr = *right_x;
      const double predicted = sensor.right_gain * pair.left.at(x, y) + sensor.right_offset;
      error.push_back(std::abs(sample_row(pair.right, xr, y) - predicted));
    }
  ASSERT_GT(error.size(), 50000U);
  std::printf("smooth textures: |right - predicted| median %.2f, 90%% %.2f\n", median(error),
              quantile(error, 0.9));
  // Rounding of both images alone gives up to ~1 gray level.
  EXPECT_LT(median(error), 0.6);
  EXPECT_LT(quantile(error, 0.9), 1.2);
}

TEST(Renderer, NonoccIsZeroWhereTheRightCameraCannotSeeTheLeftImageStrip) {
  // Floor only: left pixel x on a row with disparity d is at x - d in the right image, outside
  // it for x < d.
  const CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.supersample = 1;
  const RenderedPair pair = render(make_scene("carpet"), rig, sensor, 1);
  int rows = 0;
  for (int y = 0; y < rig.height; ++y) {
    const double d = pair.gt_disparity.at(rig.width / 2, y);
    if (!std::isfinite(d) || d < 2.0) continue;
    ++rows;
    for (int x = 0; x < rig.width; ++x) {
      if (x + 1 < d) {
        ASSERT_EQ(pair.nonocc.at(x, y), 0) << "x " << x << " y " << y << " d " << d;
      } else if (x > d + 1) {
        ASSERT_EQ(pair.nonocc.at(x, y), 255) << "x " << x << " y " << y << " d " << d;
      }
    }
  }
  EXPECT_GT(rows, 200);
}

TEST(Renderer, NonoccIsZeroInTheBackgroundHiddenBehindABoxEdge) {
  // A box at 0.6 m before a wall at 2 m: background just left of the box's left edge (in the
  // left image) is hidden behind the box from the right camera, over the disparity difference.
  World world;
  world.floor = Speckle{1, 100, 40, 0.01};
  world.boxes.push_back(Box{{0.65, 0.0, 0.4}, {0.1, 0.2, 0.8}, 0.0, Speckle{2}});
  world.boxes.push_back(make_wall({2.05, 3}, {2.05, -3}, 2.0, 0.1, Speckle{3}));
  const CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.supersample = 1;
  const RenderedPair pair = render(world, rig, sensor, 1);
  int rows = 0;
  for (int y = 0; y < rig.height; ++y) {
    // Find the box in this row: the first jump of disparity by more than 3 px, left to right.
    int left_edge = -1;
    for (int x = 1; x < rig.width && left_edge < 0; ++x)
      if (pair.gt_disparity.at(x, y) - pair.gt_disparity.at(x - 1, y) > 3.0f) left_edge = x;
    if (left_edge < 20) continue;
    int right_edge = left_edge;
    while (right_edge + 1 < rig.width &&
           std::abs(pair.gt_disparity.at(right_edge + 1, y) - pair.gt_disparity.at(left_edge, y)) < 3.0f)
      ++right_edge;
    if (right_edge + 5 >= rig.width) continue;
    ++rows;
    const double hidden = pair.gt_disparity.at(left_edge, y) - pair.gt_disparity.at(left_edge - 1, y);
    for (int x = left_edge - static_cast<int>(hidden) + 1; x < left_edge; ++x)
      ASSERT_EQ(pair.nonocc.at(x, y), 0) << "hidden background x " << x << " y " << y;
    for (int x = left_edge - static_cast<int>(std::ceil(hidden)) - 4;
         x <= left_edge - static_cast<int>(std::ceil(hidden)) - 1; ++x)
      ASSERT_EQ(pair.nonocc.at(x, y), 255) << "visible background x " << x << " y " << y;
    for (int x = left_edge; x <= right_edge + 4; ++x)
      ASSERT_EQ(pair.nonocc.at(x, y), 255) << "box or background right of it, x " << x << " y " << y;
  }
  EXPECT_GT(rows, 100);
}

TEST(Renderer, SupersamplingGivesIntermediateValuesOnASharpEdge) {
  // A white sheet with a slanted edge on a dark uniform floor, no noise: without
  // supersampling every pixel is either level; with 4x4 the edge pixels are mixtures.
  World world;
  world.floor = WhiteSheet{30};
  world.background_level = 30;  // no edge at the horizon
  world.decals.push_back({{0.8, 0.3}, {1.0, 0.6}, 0.3, WhiteSheet{230}});
  const CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.noise_sigma = 0.0;
  sensor.supersample = 1;
  const RenderedPair sharp = render(world, rig, sensor, 1);
  sensor.supersample = 4;
  const RenderedPair smooth = render(world, rig, sensor, 1);
  int intermediate_sharp = 0;
  int intermediate_smooth = 0;
  int edge_rows = 0;
  for (int y = 0; y < rig.height; ++y) {
    int in_row = 0;
    for (int x = 0; x < rig.width; ++x) {
      const auto mixed = [](std::uint8_t v) { return v > 32 && v < 228; };
      intermediate_sharp += mixed(sharp.left.at(x, y));
      in_row += mixed(smooth.left.at(x, y));
      // A mixed pixel lies on the edge: the unsmoothed image shows both levels next to it.
      if (mixed(smooth.left.at(x, y)) && x > 0 && x + 1 < rig.width && y > 0 &&
          y + 1 < rig.height) {
        bool dark = false;
        bool light = false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            dark |= sharp.left.at(x + dx, y + dy) == 30;
            light |= sharp.left.at(x + dx, y + dy) == 230;
          }
        ASSERT_TRUE(dark && light) << "x " << x << " y " << y;
      }
    }
    intermediate_smooth += in_row;
    edge_rows += in_row > 0;
  }
  EXPECT_EQ(intermediate_sharp, 0);
  EXPECT_GT(intermediate_smooth, 300);
  EXPECT_GT(edge_rows, 100);
}

TEST(Renderer, RejectsRigsAndSensorsItCannotRender) {
  const World world;
  CameraRig rig = make_head_rig();
  SensorModel sensor;
  sensor.supersample = 0;
  EXPECT_THROW(render(world, rig, sensor, 1), std::invalid_argument);
  sensor.supersample = 1;
  rig.baseline = 0.0;
  EXPECT_THROW(render(world, rig, sensor, 1), std::invalid_argument);
  rig = make_head_rig();
  rig.width = 0;
  EXPECT_THROW(render(world, rig, sensor, 1), std::invalid_argument);
}

}  // namespace
}  // namespace stereowalk::scene
