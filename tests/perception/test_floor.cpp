// SPDX-License-Identifier: Apache-2.0
// perception::FloorExtractor: the randomized Hough transform on exact synthetic planes, its
// choice among planes by the kinematic prior, and its accuracy and point classes on rendered
// scenes (through the bit-accurate engine model) against the renderer's ground truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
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
  EXPECT_NE(e.note.find("no plane agreed with the prior"), std::string::npos) << e.note;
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

TEST(FloorExtractor, RefusesPointsItCannotUse) {
  const geometry::StereoCamera camera;
  perception::FloorExtractor extractor(camera);
  auto points = plane_points(camera, geometry::plane_below(0.45, 0.5), 4, 4.0);
  auto outside = points;
  outside[3].u = 352;
  EXPECT_THROW(extractor.extract(outside, std::nullopt), std::invalid_argument);
  EXPECT_THROW(extractor.classify(outside, geometry::plane_below(0.45, 0.5)),
               std::invalid_argument);
  auto not_finite = points;
  not_finite[5].position.y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(extractor.extract(not_finite, std::nullopt), std::invalid_argument);
  auto behind = points;
  behind[7].position.z() = -1.0f;
  EXPECT_THROW(extractor.classify(behind, geometry::plane_below(0.45, 0.5)), std::invalid_argument);
  // The extractor still works after refusing.
  EXPECT_EQ(extractor.extract(points, std::nullopt).source, perception::FloorSource::kExtracted);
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

// From the nominal head, 12 random scenes: the paper's Hough peak alone and the refined plane
// both meet the goals (normal within 0.5 degree, camera height within 5 mm).
TEST(FloorOnRenderedScenes, HoughPeakAndRefinedPlaneOverRandomScenes) {
  const std::uint64_t seed = test_seed(2026);
  for (int s = 0; s < 12; ++s) {
    const scene::World world = scene::make_random_scene(seed + s);
    const scene::CameraRig rig = scene::make_head_rig(0.45, std::numbers::pi / 6);
    const auto f = stereowalk::test::make_floor_frame(world, rig, seed + s);
    perception::FloorExtractor extractor(f.camera);
    const auto e = extractor.extract(
        f.points, perception::KinematicPrior{geometry::plane_below(0.46, 32 * kDeg, 1 * kDeg)});
    ASSERT_EQ(e.source, perception::FloorSource::kExtracted) << "scene " << s << ": " << e.note;
    const double angle = geometry::normal_angle(e.floor, f.true_floor) / kDeg;
    const double dh = (e.floor.distance - f.true_floor.distance) * 1000;
    const double hough_angle = geometry::normal_angle(e.hough_floor, f.true_floor) / kDeg;
    const double hough_dh = (e.hough_floor.distance - f.true_floor.distance) * 1000;
    std::printf("scene %2d: %5zu points; Hough peak %.3f deg %+.1f mm, refined %.3f deg %+.1f mm\n",
                s, f.points.size(), hough_angle, hough_dh, angle, dh);
    EXPECT_LT(hough_angle, 0.5) << "scene " << s;
    EXPECT_LT(std::abs(hough_dh), 5.0) << "scene " << s;
    EXPECT_LT(angle, 0.5) << "scene " << s;
    EXPECT_LT(std::abs(dh), 5.0) << "scene " << s;
  }
}

// The goals with the robot's joint sensors each off by 2 degrees (eval::evaluate_floor,
// the same as `stereowalk evaluate-floor`): 95% of floor pixels within 10 mm at 0.3-0.5 m,
// 20 mm at 0.5-1 m, 30 mm beyond (to 3 m); every frame's plane within 0.5 degree and 5 mm; and
// the extracted plane better than the kinematics-only one, as the paper says.
TEST(FloorOnRenderedScenes, GoalsWithMiscalibratedJoints) {
  stereowalk::eval::FloorEvaluationOptions o;
  o.scenes = 10;
  o.seed = test_seed(5);
  o.calibration_error_rad = 2 * kDeg;
  const auto e = stereowalk::eval::evaluate_floor(o);
  double extracted_mean = 0, kinematics_mean = 0;
  for (std::size_t s = 0; s < e.scenes.size(); ++s) {
    const auto& r = e.scenes[s];
    std::printf("scene %zu: %-13s extracted %.3f deg %+.1f mm, kinematics %.3f deg %+.1f mm\n", s,
                r.source.c_str(), r.extracted.normal_deg, r.extracted.height_mm,
                r.kinematics.normal_deg, r.kinematics.height_mm);
    EXPECT_LT(r.extracted.normal_deg, 0.5) << "scene " << s << ": " << r.note;
    EXPECT_LT(std::abs(r.extracted.height_mm), 5.0) << "scene " << s << ": " << r.note;
    extracted_mean += r.extracted.normal_deg / static_cast<double>(e.scenes.size());
    kinematics_mean += r.kinematics.normal_deg / static_cast<double>(e.scenes.size());
  }
  EXPECT_LT(extracted_mean, kinematics_mean / 5);
  for (std::size_t b = 0; b < stereowalk::eval::kFloorBands.size(); ++b) {
    std::printf("%-10s %8zu floor pixels: %.2f%% within %.0f mm (kinematics only: %.2f%%)\n",
                stereowalk::eval::kFloorBands[b].name, e.extracted[b].size(),
                100 * e.within(b, true), stereowalk::eval::kFloorBands[b].limit * 1000,
                100 * e.within(b, false));
    EXPECT_GT(e.extracted[b].size(), 1000u);
    EXPECT_GE(e.within(b, true), 0.95) << stereowalk::eval::kFloorBands[b].name;
    EXPECT_GT(e.within(b, true), e.within(b, false)) << stereowalk::eval::kFloorBands[b].name;
  }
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
      const auto f = stereowalk::test::make_floor_frame(world, scene::make_head_rig(), rng());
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
