// SPDX-License-Identifier: Apache-2.0
// The floor in the camera frame: sim/scene's nominal head, random camera poses against floor
// points found by casting pixel rays in the world, and the attitude read from the world axes.
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/kinematics/floor_plane.hpp"
#include "stereowalk/scene/camera_rig.hpp"

namespace {

using namespace stereowalk::kinematics;
using stereowalk::test::test_seed;
namespace scene = stereowalk::scene;
namespace geometry = stereowalk::geometry;

TEST(FloorPlane, NominalHeadRig) {
  const scene::CameraRig rig = scene::make_head_rig(0.45, std::numbers::pi / 6);
  // The world is the floor frame (z up, floor z = 0).
  const geometry::Plane3d floor = floor_in_camera(rig.world_from_left);
  const geometry::CameraAttitude a = geometry::attitude_over(floor);
  EXPECT_NEAR(a.height, 0.45, 1e-15);
  EXPECT_NEAR(a.pitch, std::numbers::pi / 6, 1e-15);
  EXPECT_NEAR(a.roll, 0.0, 1e-15);
  // Level camera looking down 30 degrees: up is (0, -cos 30, -sin 30) in the optical frame.
  EXPECT_LT((floor.normal - Eigen::Vector3d(0, -std::cos(std::numbers::pi / 6),
                                            -std::sin(std::numbers::pi / 6)))
                .norm(),
            1e-15);
  EXPECT_NEAR(floor.height(Eigen::Vector3d::Zero()), 0.45, 1e-15);
}

TEST(FloorPlane, AgreesWithRayCastFloorPoints) {
  std::mt19937_64 rng(test_seed(511));
  std::uniform_real_distribution<double> yaw(-3.0, 3.0), pitch(0.2, 1.2), roll(-0.3, 0.3),
      height(0.2, 1.0), xy(-2.0, 2.0), u(0.0, 351.0), v(0.0, 287.0), lift(-0.2, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    // A camera pose built from its own angles: pitch about the floor's y, then roll about the
    // optical axis.
    // (Drawn one by one: the order of evaluation of function arguments is unspecified.)
    const double h = height(rng), p = pitch(rng), x = xy(rng), y = xy(rng), heading = yaw(rng);
    scene::CameraRig rig = scene::make_head_rig(h, p, x, y, heading);
    const double r = roll(rng);
    rig.world_from_left.rotate(Eigen::AngleAxisd(r, Eigen::Vector3d::UnitZ()));
    const Eigen::Isometry3d& world_from_camera = rig.world_from_left;
    const geometry::Plane3d floor = floor_in_camera(world_from_camera);
    EXPECT_NEAR(floor.normal.norm(), 1.0, 1e-12);

    // The attitude from the camera's axes in the world.
    const geometry::CameraAttitude a = geometry::attitude_over(floor);
    const Eigen::Matrix3d axes = world_from_camera.linear();
    EXPECT_NEAR(a.height, world_from_camera.translation().z(), 1e-12);
    EXPECT_NEAR(a.pitch, -std::asin(axes(2, 2)), 1e-12);  // optical axis below the horizon
    EXPECT_NEAR(a.roll, r, 1e-12);  // about the optical axis, clockwise seen from behind
    const geometry::Plane3d same = geometry::plane_below(a.height, a.pitch, a.roll);
    EXPECT_LT((same.normal - floor.normal).norm(), 1e-12);

    // Pixel rays cast onto the floor in the world, brought back to the camera frame.
    const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
    for (int k = 0; k < 20; ++k) {
      const double pixel_u = u(rng), pixel_v = v(rng);
      const Eigen::Vector3d ray =
          world_from_camera.linear() * scene::pixel_ray(rig, pixel_u, pixel_v);
      if (ray.z() > -1e-3) continue;  // above the horizon
      const Eigen::Vector3d origin = world_from_camera.translation();
      const Eigen::Vector3d on_floor = origin + ray * (-origin.z() / ray.z());
      EXPECT_NEAR(floor.height(camera_from_world * on_floor), 0.0, 1e-9);
      const double above = lift(rng);
      EXPECT_NEAR(floor.height(camera_from_world * (on_floor + Eigen::Vector3d(0, 0, above))),
                  above, 1e-9);
    }
  }
}

}  // namespace

namespace {

double bearing_of(const Eigen::Matrix3d& world_from_camera) {
  const Eigen::Vector3d f = world_from_camera.col(2);
  return std::atan2(f.y(), f.x());
}

}  // namespace

// The kinematic camera off by a tilt about a horizontal axis (the joints' calibration errors):
// its own view bearing is off by up to a few tenths of a degree, the levelled bearing is exact;
// off by a turn about the vertical, the levelled bearing is off by that turn.
TEST(FloorPlane, LevelledBearingTakesTiltFromTheFloorAndYawFromTheKinematics) {
  std::mt19937_64 rng(test_seed(517));
  std::uniform_real_distribution<double> yaw(-3.0, 3.0), pitch(0.2, 1.0), roll(-0.2, 0.2),
      err(-0.03, 0.03), axis_angle(-std::numbers::pi, std::numbers::pi);
  double largest_kinematic_error = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d truth =
        scene::make_head_rig(0.45, pitch(rng), 0.0, 0.0, yaw(rng)).world_from_left.linear() *
        Eigen::AngleAxisd(roll(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d floor_normal = truth.transpose() * Eigen::Vector3d::UnitZ();
    const double a = axis_angle(rng);
    const Eigen::Matrix3d tilt =
        Eigen::AngleAxisd(err(rng), Eigen::Vector3d(std::cos(a), std::sin(a), 0)).toRotationMatrix();
    const Eigen::Matrix3d tilted = tilt * truth;
    largest_kinematic_error =
        std::max(largest_kinematic_error,
                 std::abs(std::remainder(bearing_of(tilted) - bearing_of(truth), 2 * std::numbers::pi)));
    EXPECT_NEAR(std::remainder(levelled_bearing(tilted, floor_normal) - bearing_of(truth),
                               2 * std::numbers::pi),
                0.0, 1e-12)
        << "trial " << trial;
    const double turn = err(rng);
    const Eigen::Matrix3d turned =
        Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilted;
    EXPECT_NEAR(std::remainder(levelled_bearing(turned, floor_normal) - bearing_of(truth) - turn,
                               2 * std::numbers::pi),
                0.0, 1e-12)
        << "trial " << trial;
  }
  EXPECT_GT(largest_kinematic_error, 0.005);  // the kinematic bearing alone is off
  // A camera whose kinematic up already is the floor's: its own bearing.
  const Eigen::Matrix3d level = scene::make_head_rig(0.45, 0.5, 0, 0, 0.7).world_from_left.linear();
  EXPECT_NEAR(levelled_bearing(level, level.transpose() * Eigen::Vector3d::UnitZ()), 0.7, 1e-12);
}
