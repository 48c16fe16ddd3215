// perception::FloorExtractor: the randomized Hough transform on exact synthetic planes, its
// choice among planes by the kinematic prior, and its accuracy and point classes on rendered
// scenes (through the bit-accurate engine model) against the renderer's ground truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "floor_scenes.hpp"
#include "stereowalk/perception/floor.hpp"
#include "stereowalk/scene/scenes.hpp"
#include "../common/test_seed.hpp"

namespace {

namespace geometry = stereowalk::geometry;
namespace perception = stereowalk::perception;
namespace scene = stereowalk::scene;
using stereowalk::test::test_seed;

constexpr double kDeg = std::numbers::pi / 180.0;

// Points of the default camera's image that lie on `plane` (where the pixel ray meets it in
// front of the camera, within `max_depth`), with depth noise of `depth_sigma` (relative).
std::vector<geometry::CameraPoint> plane_points(const geometry::StereoCamera& camera,
                                                const geometry::Plane3d& plane, int stride,
                                                double max_depth, std::mt19937_64* noise = nullptr,
                                                double depth_sigma = 0.0) {
  std::vector<geometry::CameraPoint> points;
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int v = 0; v < camera.image_height; v += stride)
    for (int u = 0; u < camera.image_width; u += stride) {
      const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
      const double denom = plane.normal.dot(ray);
      if (!(denom < -1e-9)) continue;
      double z = plane.distance / -denom;
      if (z > max_depth) continue;
      if (noise) z *= 1.0 + depth_sigma * gauss(*noise);
      points.push_back({(ray * z).cast<float>(), 255, static_cast<std::uint16_t>(u),
                        static_cast<std::uint16_t>(v)});
    }
  return points;
}

TEST(FloorExtractor, FindsAnExactPlane) {
  const geometry::StereoCamera camera;
  for (const auto& [height, pitch, roll] :
       {std::tuple{0.45, 30 * kDeg, 0.0}, {0.3, 15 * kDeg, 3 * kDeg}, {0.6, 50 * kDeg, -5 * kDeg}}) {
    const geometry::Plane3d truth = geometry::plane_below(height, pitch, roll);
    const auto points = plane_points(camera, truth, 1, 4.0);
    perception::FloorExtractor extractor(camera);
    const perception::FloorEstimate e = extractor.extract(points, std::nullopt);
    ASSERT_EQ(e.source, perception::FloorSource::kExtracted) << e.note;
    EXPECT_LT(geometry::normal_angle(e.floor, truth), 0.02 * kDeg);
    EXPECT_NEAR(e.floor.distance, height, 1e-4);
    const geometry::CameraAttitude a = geometry::attitude_over(e.floor);
    EXPECT_NEAR(a.pitch, pitch, 0.02 * kDeg);
    EXPECT_NEAR(a.roll, roll, 0.02 * kDeg);
    EXPECT_DOUBLE_EQ(e.inlier_fraction, 1.0);
    ASSERT_EQ(e.layers.size(), extractor.settings().layers.size());
    for (const perception::LayerReport& l : e.layers) EXPECT_TRUE(l.stopped);
  }
}

TEST(FloorExtractor, TheSameSeedGivesTheSamePlane) {
  const geometry::StereoCamera camera;
  std::mt19937_64 noise(test_seed(7));
  const auto points = plane_points(camera, geometry::plane_below(0.45, 0.5), 1, 3.0, &noise, 0.01);
  perception::FloorExtractor a(camera), b(camera);
  const auto ea = a.extract(points, std::nullopt);
  const auto eb = b.extract(points, std::nullopt);
  const auto ea2 = a.extract(points, std::nullopt);  // the tables left from a frame do not matter
  EXPECT_EQ(ea.floor.normal, eb.floor.normal);
  EXPECT_EQ(ea.floor.distance, eb.floor.distance);
  EXPECT_EQ(ea.floor.normal, ea2.floor.normal);
  EXPECT_EQ(ea.floor.distance, ea2.floor.distance);
}

// A wall nearer than the floor holds more points than the floor: the prior decides.
TEST(FloorExtractor, ThePriorPicksTheFloorAmongPlanes) {
  const geometry::StereoCamera camera;
  const geometry::Plane3d floor = geometry::plane_below(0.45, 20 * kDeg);
  // A wall 0.8 m ahead facing the camera: normal is the horizontal forward direction, reversed.
  const Eigen::Vector3d forward = Eigen::Vector3d::UnitZ() - floor.normal * floor.normal.z();
  const geometry::Plane3d wall{-forward.normalized(), 0.8};
  std::vector<geometry::CameraPoint> points;
  for (const auto& p : plane_points(camera, floor, 1, 10.0))
    if (wall.height(p.position.cast<double>()) > 0) points.push_back(p);  // in front of the wall
  const std::size_t floor_points = points.size();
  for (const auto& p : plane_points(camera, wall, 1, 10.0))
    if (floor.height(p.position.cast<double>()) > 0) points.push_back(p);  // above the floor
  ASSERT_GT(points.size() - floor_points, floor_points);

  perception::FloorExtractor extractor(camera);
  const perception::KinematicPrior prior{geometry::plane_below(0.47, 23 * kDeg, 2 * kDeg)};
  const auto e = extractor.extract(points, prior);
  ASSERT_EQ(e.source, perception::FloorSource::kExtracted) << e.note;
  EXPECT_LT(geometry::normal_angle(e.floor, floor), 0.05 * kDeg);
  EXPECT_NEAR(e.floor.distance, 0.45, 5e-4);
  EXPECT_NEAR(e.inlier_fraction, double(floor_points) / double(points.size()), 0.02);

  // Without a prior the strongest plane wins: the wall.
  const auto no_prior = extractor.extract(points, std::nullopt);
  EXPECT_LT(geometry::normal_angle(no_prior.floor, wall), 0.5 * kDeg);
}

TEST(FloorExtractor, APriorNoPlaneAgreesWithStands) {
  const geometry::StereoCamera camera;
  const auto points = plane_points(camera, geometry::plane_below(0.45, 30 * kDeg), 1, 4.0);
  perception::FloorExtractor extractor(camera);
  const perception::KinematicPrior prior{geometry::plane_below(0.45, 45 * kDeg)};
  const auto e = extractor.extract(points, prior);
  EXPECT_EQ(e.source, perception::FloorSource::kPrior);
  EXPECT_NE(e.note.find("off the prior"), std::string::npos) << e.note;
  EXPECT_EQ(e.floor.normal, prior.floor.normal);
}

TEST(FloorExtractor, NoPointsNoFloor) {
  const geometry::StereoCamera camera;
  perception::FloorExtractor extractor(camera);
  const auto e = extractor.extract({}, std::nullopt);
  EXPECT_EQ(e.source, perception::FloorSource::kNone);
  EXPECT_NE(e.note.find("too few points"), std::string::npos) << e.note;
  const auto with_prior = extractor.extract({}, perception::KinematicPrior{geometry::plane_below(0.4, 0.5)});
  EXPECT_EQ(with_prior.source, perception::FloorSource::kPrior);
}

TEST(FloorExtractor, RefusesSettingsThatCannotWork) {
  const geometry::StereoCamera camera;
  perception::FloorSettings s;
  s.layers.clear();
  EXPECT_THROW((perception::FloorExtractor{camera, s}), std::invalid_argument);
  s = {};
  s.layers[1].band = 0;
  EXPECT_THROW((perception::FloorExtractor{camera, s}), std::invalid_argument);
  s = {};
  s.layers[0].angle_bin = -1;
  EXPECT_THROW((perception::FloorExtractor{camera, s}), std::invalid_argument);
  geometry::StereoCamera bad;
  bad.baseline = 0;
  EXPECT_THROW(perception::FloorExtractor{bad}, std::invalid_argument);
}

// ---- Rendered scenes --------------------------------------------------------------------------

struct BandStats {
  double lo, hi, limit;
  long n = 0, within = 0;
};

TEST(FloorOnRenderedScenes, AccuracyOverRandomScenes) {
  const std::uint64_t seed = test_seed(2026);
  std::vector<BandStats> bands = {{0.3, 0.5, 0.010}, {0.5, 1.0, 0.020}, {1.0, 1.5, 0.030}, {1.5, 2.0, 0.030}, {2.0, 3.0, 0.030}, {3.0, 1e9, 0.030}};
  double worst_angle = 0, worst_height = 0;
  for (int s = 0; s < 12; ++s) {
    const scene::World world = scene::make_random_scene(seed + s);
    const scene::CameraRig rig = scene::make_head_rig(0.45, std::numbers::pi / 6);
    auto f = stereowalk::test::make_floor_frame(world, rig, seed + s);
    stereowalk::test::drop_edge_bands(f);
    perception::FloorExtractor extractor(f.camera);
    const auto e = extractor.extract(f.points, perception::KinematicPrior{geometry::plane_below(0.46, 32 * kDeg, 1 * kDeg)});
    ASSERT_EQ(e.source, perception::FloorSource::kExtracted) << e.note;
    const double angle = geometry::normal_angle(e.floor, f.true_floor);
    const double dh = e.floor.distance - f.true_floor.distance;
    worst_angle = std::max(worst_angle, angle);
    worst_height = std::max(worst_height, std::abs(dh));
    for (std::size_t i = 0; i < f.points.size(); ++i) {
      if (!f.truth[i].on_floor) continue;
      const double h = e.floor.height(f.points[i].position.cast<double>());
      for (auto& b : bands)
        if (f.truth[i].floor_range >= b.lo && f.truth[i].floor_range < b.hi) {
          ++b.n;
          b.within += std::abs(h) <= b.limit;
        }
    }
    std::printf("scene %d: %zu points, angle %.3f deg, height err %.1f mm (hough %.3f deg %.1f mm), inliers %.3f, layers",
                s, f.points.size(), angle / kDeg, dh * 1000, geometry::normal_angle(e.hough_floor, f.true_floor) / kDeg, (e.hough_floor.distance - f.true_floor.distance) * 1000, e.inlier_fraction);
    for (const auto& l : e.layers) std::printf(" [%d pts %d samples %.0f w %s]", l.points, l.samples, l.peak_weight, l.stopped ? "stop" : "budget");
    std::printf("\n");
  }
  for (const auto& b : bands)
    std::printf("%.1f..%.1f m: %ld floor pixels, %.2f%% within %.0f mm\n", b.lo, b.hi, b.n,
                100.0 * b.within / std::max(1L, b.n), b.limit * 1000);
  EXPECT_LT(worst_angle, 0.5 * kDeg);
  EXPECT_LT(worst_height, 0.005);
}

// Low boxes at several ranges: classified as obstacle on their visible, reliable pixels; the
// floor around them stays floor.
TEST(FloorOnRenderedScenes, LowBoxesAreObstacles) {
  const std::uint64_t seed = test_seed(11);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  long floor_n = 0, floor_obstacle = 0;
  for (double box_height : {0.03, 0.05, 0.10, 0.20}) {
    long n = 0, obstacle = 0;
    for (int trial = 0; trial < 3; ++trial) {
      scene::World world;
      world.floor = scene::Carpet{rng()};
      for (double range : {0.6, 0.9, 1.3}) {
        const double bearing = -0.4 + 0.8 * unit(rng);
        const Eigen::Vector3d size(0.12 + 0.15 * unit(rng), 0.12 + 0.15 * unit(rng), box_height);
        world.boxes.push_back({{(range + 0.5 * size.x()) * std::cos(bearing),
                                (range + 0.5 * size.x()) * std::sin(bearing), 0.5 * box_height},
                               size, unit(rng) * 3.0,
                               scene::Speckle{rng(), 128.0, 70.0, 0.008}});
      }
      auto f = stereowalk::test::make_floor_frame(world, scene::make_head_rig(), rng());
      stereowalk::test::drop_edge_bands(f);
      perception::FloorExtractor extractor(f.camera);
      const auto e = extractor.extract(f.points, std::nullopt);
      ASSERT_EQ(e.source, perception::FloorSource::kExtracted) << e.note;
      const auto classes = extractor.classify(f.points, e.floor);
      for (std::size_t i = 0; i < f.points.size(); ++i) {
        const bool is_obstacle = classes[i].point_class == perception::PointClass::kObstacle;
        if (f.truth[i].box >= 0) {
          ++n;
          obstacle += is_obstacle;
        } else if (f.truth[i].on_floor && f.truth[i].floor_range < 2.0) {
          ++floor_n;
          floor_obstacle += is_obstacle;
        }
      }
    }
    std::printf("boxes %.0f mm high: %ld pixels, %.2f%% obstacle\n", box_height * 1000, n,
                100.0 * obstacle / std::max(1L, n));
    EXPECT_GE(obstacle, 0.95 * n) << "boxes " << box_height << " m high";
  }
  std::printf("floor within 2 m: %ld pixels, %.3f%% obstacle\n", floor_n,
              100.0 * floor_obstacle / std::max(1L, floor_n));
  EXPECT_LT(floor_obstacle, 0.01 * floor_n);
}

}  // namespace
