// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "scene_test_util.hpp"
#include "stereowalk/io/io_error.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk::scene {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(CameraRig, HeadRigPoseFollowsRep103AndOpticalFrames) {
  const double pitch = 30.0 * kPi / 180.0;
  const CameraRig rig = make_head_rig(0.45, pitch);
  const Eigen::Matrix3d r = rig.world_from_left.linear();
  // Optical x (right) is world -y for a camera looking along +x; optical z is pitched down.
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d(std::cos(pitch), 0, -std::sin(pitch)), 1e-12));
  EXPECT_NEAR(r.col(1).z(), -std::cos(pitch), 1e-12);  // image down is mostly world down
  EXPECT_TRUE(rig.world_from_left.translation().isApprox(Eigen::Vector3d(0, 0, 0.45)));
  // The right camera sits baseline to the right, i.e. towards world -y.
  EXPECT_TRUE(world_from_right(rig).translation().isApprox(Eigen::Vector3d(0, -0.05, 0.45)));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);

  const CameraRig turned = make_head_rig(0.3, 0.0, 1.0, 2.0, kPi / 2);
  EXPECT_TRUE(turned.world_from_left.linear().col(2).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(turned.world_from_left.translation().isApprox(Eigen::Vector3d(1, 2, 0.3)));
}

TEST(CameraRig, ProjectionInvertsBackProjectionAndDisparityMatchesRight) {
  const CameraRig rig = make_head_rig();
  const Eigen::Isometry3d right_from_world = world_from_right(rig).inverse();
  for (const auto& [u, v, z] : {std::tuple{0.0, 0.0, 0.5}, std::tuple{175.5, 143.5, 1.0},
                                std::tuple{351.0, 287.0, 2.5}, std::tuple{12.25, 200.75, 0.3}}) {
    const Eigen::Vector3d p = back_project(rig, u, v, z);
    EXPECT_DOUBLE_EQ(p.z(), z);
    const Eigen::Vector2d back = project(rig, p);
    EXPECT_NEAR(back.x(), u, 1e-9);
    EXPECT_NEAR(back.y(), v, 1e-9);
    // The same world point in the right image: same row, x shifted by the disparity.
    const Eigen::Vector2d right = project(rig, right_from_world * world_point(rig, u, v, z));
    EXPECT_NEAR(right.x(), u - disparity_from_depth(rig, z), 1e-9);
    EXPECT_NEAR(right.y(), v, 1e-9);
  }
  EXPECT_DOUBLE_EQ(disparity_from_depth(rig, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(depth_from_disparity(rig, 10.0), 1.0);
}

// The floor seen from height h, pitched down by p: a left ray through row v leaves the camera
// at angle p + atan((v - cy) / fy) below the horizontal and meets the floor at range
// h / tan(angle); its depth along the optical axis is that range's projection onto the axis.
double analytic_floor_depth(double h, double p, double fy, double cy, double v) {
  const double below_axis = std::atan((v - cy) / fy);
  const double below_horizon = p + below_axis;
  if (below_horizon <= 0.0) return std::numeric_limits<double>::infinity();
  const double slant = h / std::sin(below_horizon);  // along the ray in the x = cx column
  return slant * std::cos(below_axis);
}

TEST(Renderer, FlatFloorGroundTruthEqualsAnalyticDisparityPerRow) {
  for (const auto& [h, pitch_deg] : {std::pair{0.45, 30.0}, std::pair{0.30, 45.0},
                                     std::pair{0.60, 20.0}}) {
    SCOPED_TRACE("head height " + std::to_string(h) + " m, pitch " + std::to_string(pitch_deg));
    const double pitch = pitch_deg * kPi / 180.0;
    const CameraRig rig = make_head_rig(h, pitch);
    SensorModel sensor;
    sensor.supersample = 1;
    const RenderedPair pair = render(make_scene("carpet"), rig, sensor, 1);
    int rows_checked = 0;
    for (int y = 0; y < rig.height; ++y) {
      const double depth = analytic_floor_depth(h, pitch, rig.fy, rig.cy, y);
      // Beyond 20 m the floor's finite extent (50 m) may end the ray; not a floor row then.
      if (std::isfinite(depth) && depth > 20.0) continue;
      for (int x = 0; x < rig.width; x += 7) {
        const float d = pair.gt_disparity.at(x, y);
        const float z = pair.gt_depth.at(x, y);
        if (!std::isfinite(depth)) {
          EXPECT_TRUE(std::isinf(d) && std::isinf(z)) << "row " << y << " sees above the horizon";
          continue;
        }
        const double expected = rig.fx * rig.baseline / depth;
        ASSERT_NEAR(d, expected, 1e-4 * expected + 1e-5) << "x " << x << " y " << y;
        ASSERT_NEAR(z, depth, 1e-5 * depth) << "x " << x << " y " << y;
      }
      ++rows_checked;
    }
    EXPECT_GT(rows_checked, rig.height / 2);
  }
}

TEST(Renderer, DefaultHeadFloorDisparitiesStayInRange) {
  // At 200 px, 5 cm, 0.45 m and 30 degrees the nearest floor row has ~24.9 px.
  const CameraRig rig = make_head_rig();
  const double nearest = rig.fx * rig.baseline /
                         analytic_floor_depth(0.45, kPi / 6, rig.fy, rig.cy, rig.height - 1);
  EXPECT_NEAR(nearest, 24.9, 0.1);
  EXPECT_LT(nearest, 63.0);
}

TEST(CameraRig, CameraYamlRoundTripsThroughFileStorage) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("stereowalk_scene_yaml_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "camera.yaml";
  CameraRig rig = make_head_rig(0.42, 0.5);
  rig.fx = 210.5;
  rig.fy = 209.25;
  rig.baseline = 0.048;
  write_camera_yaml(path, rig, 0.42, 0.5);

  cv::FileStorage fs(path.string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 352);
  EXPECT_EQ(static_cast<int>(fs["image_height"]), 288);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["fx"]), 210.5);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["fy"]), 209.25);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["cx"]), 175.5);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["cy"]), 143.5);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["baseline"]), 0.048);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["camera_height"]), 0.42);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["camera_pitch"]), 0.5);
  fs.release();
  std::filesystem::remove_all(dir);

  EXPECT_THROW(write_camera_yaml(dir / "no" / "such" / "dir" / "camera.yaml", rig, 0.42, 0.5),
               io::IoError);
}

}  // namespace
}  // namespace stereowalk::scene
