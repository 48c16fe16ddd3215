// SPDX-License-Identifier: Apache-2.0
// perception::drop_speckles: exactly the regions smaller than min_region go (synthetic frames),
// and on rendered views of a wood-grained box through the engine model most wrong peaks go with
// few right ones (against the renderer's ground truth).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "stereowalk/eval/floor_evaluation.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/perception/edge_filter.hpp"
#include "stereowalk/perception/floor.hpp"
#include "stereowalk/perception/speckle_filter.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/world.hpp"

#include "../common/test_seed.hpp"

namespace {

namespace eval = stereowalk::eval;
namespace geometry = stereowalk::geometry;
namespace hls = stereowalk::hls;
namespace perception = stereowalk::perception;
namespace scene = stereowalk::scene;

geometry::CameraPoint point_at(const geometry::StereoCamera& c, int u, int v, double d) {
  return {c.back_project(u, v, d).cast<float>(), 200, static_cast<std::uint16_t>(u),
          static_cast<std::uint16_t>(v)};
}

geometry::StereoCamera small_camera() {
  geometry::StereoCamera c;
  c.image_width = 60;
  c.image_height = 40;
  c.cx = 30;
  c.cy = 20;
  return c;
}

TEST(SpeckleFilter, DropsExactlyTheSmallRegions) {
  const geometry::StereoCamera c = small_camera();
  // A surface whose disparity rises 0.3 px a row (one region), holding: a 3 x 3 patch at
  // disparity 4 (9 pixels: a speckle), a 10 x 10 patch at 4 (100: a surface), a line 2 pixels
  // wide and 30 long at 30 (60: a post), and a 7 x 7 patch at 20 (49: one short of 50).
  const auto patch = [](int u, int v) {
    if (u >= 2 && u < 5 && v >= 2 && v < 5) return 1;
    if (u >= 40 && u < 50 && v >= 25 && v < 35) return 2;
    if (u >= 20 && u < 22 && v >= 5 && v < 35) return 3;
    if (u >= 30 && u < 37 && v >= 2 && v < 9) return 4;
    return 0;
  };
  std::vector<geometry::CameraPoint> points;
  for (int v = 0; v < c.image_height; ++v)
    for (int u = 0; u < c.image_width; ++u) {
      const int p = patch(u, v);
      const double d = p == 1 || p == 2 ? 4.0 : p == 3 ? 30.0 : p == 4 ? 20.0 : 8.0 + 0.3 * v;
      points.push_back(point_at(c, u, v, d));
    }
  perception::SpeckleFilterSettings s;
  s.min_region = 50;
  s.max_step = 1.0;
  const auto kept = perception::drop_speckles(points, c, s);
  std::vector<int> kept_at(points.size(), 0);
  for (const auto& p : kept) kept_at[static_cast<std::size_t>(p.v * c.image_width + p.u)] += 1;
  for (int v = 0; v < c.image_height; ++v)
    for (int u = 0; u < c.image_width; ++u) {
      const int p = patch(u, v);
      EXPECT_EQ(kept_at[static_cast<std::size_t>(v * c.image_width + u)],
                p == 1 || p == 4 ? 0 : 1)
          << u << "," << v;
    }
  // In the order given.
  for (std::size_t i = 1; i < kept.size(); ++i)
    EXPECT_LT(kept[i - 1].v * c.image_width + kept[i - 1].u, kept[i].v * c.image_width + kept[i].u);
}

// Regions join through 4-neighbours only, and pixels without a point separate them.
TEST(SpeckleFilter, JoinsThroughFourNeighboursWithPoints) {
  const geometry::StereoCamera c = small_camera();
  perception::SpeckleFilterSettings s;
  s.min_region = 4;
  // A diagonal of 6 pixels (no two 4-connected): six regions of 1.
  std::vector<geometry::CameraPoint> diagonal;
  for (int i = 0; i < 6; ++i) diagonal.push_back(point_at(c, 10 + i, 10 + i, 5.0));
  EXPECT_TRUE(perception::drop_speckles(diagonal, c, s).empty());
  // A row of 6 with a missing pixel in the middle: two regions of 3.
  std::vector<geometry::CameraPoint> gap;
  for (int u = 0; u < 7; ++u)
    if (u != 3) gap.push_back(point_at(c, 10 + u, 10, 5.0));
  EXPECT_TRUE(perception::drop_speckles(gap, c, s).empty());
  gap.push_back(point_at(c, 13, 10, 5.4));  // filled, within max_step: one region of 7
  EXPECT_EQ(perception::drop_speckles(gap, c, s).size(), 7u);
}

// The floor's disparity falls steadily towards the horizon and is noisy: one region still.
TEST(SpeckleFilter, KeepsANoisyFloor) {
  const geometry::StereoCamera c;
  std::mt19937_64 rng(stereowalk::test::test_seed(7));
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<geometry::CameraPoint> points;
  for (int v = 150; v < c.image_height; ++v)
    for (int u = 0; u < c.image_width; ++u)
      points.push_back(point_at(c, u, v, 0.15 * (v - 143.5) + noise(rng)));
  EXPECT_EQ(perception::drop_speckles(points, c).size(), points.size());
}

// A refused frame leaves nothing behind for the next one.
TEST(SpeckleFilter, ARefusedFrameLeavesNoTrace) {
  const geometry::StereoCamera c = small_camera();
  perception::SpeckleFilterSettings s;
  s.min_region = 2;
  perception::SpeckleFilter filter(c, s);
  std::vector<geometry::CameraPoint> kept;
  const std::vector<geometry::CameraPoint> twice{point_at(c, 5, 5, 9), point_at(c, 5, 5, 9)};
  EXPECT_THROW(filter.apply(twice, kept), std::invalid_argument);
  const std::vector<geometry::CameraPoint> outside{point_at(c, 6, 5, 9), {{0, 0, 1}, 1, 60, 0}};
  EXPECT_THROW(filter.apply(outside, kept), std::invalid_argument);
  // Pixel (5, 5) on its own again: a region of one, and (6, 5) with it makes two.
  filter.apply(std::vector<geometry::CameraPoint>{point_at(c, 5, 5, 9)}, kept);
  EXPECT_TRUE(kept.empty());
  filter.apply(std::vector<geometry::CameraPoint>{point_at(c, 5, 5, 9), point_at(c, 6, 5, 9)},
               kept);
  EXPECT_EQ(kept.size(), 2u);
}

TEST(SpeckleFilter, RefusesBadArguments) {
  const geometry::StereoCamera c;
  perception::SpeckleFilterSettings s;
  s.min_region = 0;
  EXPECT_THROW(perception::drop_speckles({}, c, s), std::invalid_argument);
  s = {};
  s.max_step = 0;
  EXPECT_THROW(perception::drop_speckles({}, c, s), std::invalid_argument);
  s.max_step = std::nan("");
  EXPECT_THROW(perception::drop_speckles({}, c, s), std::invalid_argument);
  geometry::StereoCamera bad = c;
  bad.fx = 0;
  EXPECT_THROW(perception::drop_speckles({}, bad), std::invalid_argument);
}

// Metres from the footprint of the nearest box (0 inside one).
double clearance(const scene::World& world, const Eigen::Vector2d& p) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const scene::Box& b : world.boxes) {
    const Eigen::Vector2d local =
        Eigen::Rotation2Dd(-b.yaw) * (p - b.centre.head<2>());
    const Eigen::Vector2d outside =
        (local.cwiseAbs() - 0.5 * b.size.head<2>()).cwiseMax(0.0);
    nearest = std::min(nearest, outside.norm());
  }
  return nearest;
}

// Robodex's tall box: wood grain on its faces (whose rings repeat every 3 cm, a few pixels at
// a metre), seen from random places 0.6-1.3 m before it, rendered and classified (against the
// true floor) as the nav loop does. What the map would take for an obstacle that is none: a
// point within its 2 m range classified obstacle or hole more than 5 cm from every box. As in
// the nav loop the edge filter follows (it takes the fattened edges, which belong to a
// surface's region); with the speckles dropped first, about half of the false obstacle points
// it leaves go (measured 36-50%
// left over seeds 1-4 and the default).
TEST(SpeckleFilter, DropsMostFalseObstaclesOnWoodGrain) {
  const std::uint64_t seed = stereowalk::test::test_seed(20261221);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  scene::World world;
  world.floor = scene::Carpet{7};
  world.boxes.push_back({{1.35, 0.30, 0.175}, {0.20, 0.20, 0.35}, -0.3, scene::Wood{14}});
  world.boxes.push_back({{3.0, 0.5, 0.6}, {0.1, 4.0, 1.2}, 0.0, scene::Speckle{13}});
  scene::SensorModel sensor;
  sensor.supersample = 2;
  perception::FloorSettings floor_settings;
  floor_settings.disparity_sigma = 0.2;  // as the nav loop classifies
  std::vector<perception::FloorPoint> classified;
  // [0]: the edge filter alone, [1]: speckles dropped first.
  int false_points[2] = {0, 0}, kept_points[2] = {0, 0};
  for (int i = 0; i < 8; ++i) {
    const double range = 0.95 + 0.35 * unit(rng), bearing = 0.5 * unit(rng);
    const double x = 1.35 - range * std::cos(bearing), y = 0.30 - range * std::sin(bearing);
    const scene::CameraRig rig = scene::make_head_rig(0.45, std::numbers::pi / 6 + 0.15 * unit(rng),
                                                      x, y, bearing + 0.3 * unit(rng));
    const scene::RenderedPair pair = scene::render(world, rig, sensor, seed + i);
    const geometry::StereoCamera camera = scene::stereo_camera(rig, 0.45, std::numbers::pi / 6);
    perception::FloorExtractor floor(camera, floor_settings);
    const auto points = geometry::disparity_to_points(
        hls::compute_disparity(pair.left, pair.right, hls::EngineParams::defaults()), camera);
    const std::vector<geometry::CameraPoint> kept[2] = {
        perception::drop_edge_bands(points, camera),
        perception::drop_edge_bands(perception::drop_speckles(points, camera), camera)};
    int frame_false[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      kept_points[k] += static_cast<int>(kept[k].size());
      floor.classify(kept[k], eval::true_floor(rig.world_from_left), classified);
      for (std::size_t j = 0; j < kept[k].size(); ++j) {
        const Eigen::Vector3d w = rig.world_from_left * kept[k][j].position.cast<double>();
        const perception::PointClass c = classified[j].point_class;
        frame_false[k] += (c == perception::PointClass::kObstacle ||
                           c == perception::PointClass::kHole) &&
                          (w.head<2>() - Eigen::Vector2d(x, y)).norm() < 2.0 &&
                          clearance(world, w.head<2>()) > 0.05;
      }
    }
    std::printf("view %d (%.2f m, %+.0f deg): %zu points; false obstacle points after the edge "
                "filter %d, with the speckles dropped first %d\n",
                i, range, bearing * 180 / std::numbers::pi, points.size(), frame_false[0],
                frame_false[1]);
    for (int k = 0; k < 2; ++k) false_points[k] += frame_false[k];
  }
  std::printf("seed %llu: false obstacle points %d -> %d, points kept %d -> %d\n",
              static_cast<unsigned long long>(seed), false_points[0], false_points[1],
              kept_points[0], kept_points[1]);
  ASSERT_GT(false_points[0], 0) << "seed " << seed;
  EXPECT_LT(false_points[1], 0.6 * false_points[0]) << "seed " << seed;
  EXPECT_GT(kept_points[1], 0.99 * kept_points[0]) << "seed " << seed;
}

}  // namespace
