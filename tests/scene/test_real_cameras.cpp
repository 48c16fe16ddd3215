// SPDX-License-Identifier: Apache-2.0
// Real cameras in the renderer: the distorted images against the forward lens model, the true
// calibration's rectification (how far it fetches), and the rectified virtual camera's ground
// truth against projection on a plane.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "scene_test_util.hpp"
#include "stereowalk/calibration/calibration.hpp"
#include "stereowalk/geometry/lens.hpp"
#include "stereowalk/scene/checkerboard.hpp"
#include "stereowalk/scene/real_cameras.hpp"
#include "stereowalk/scene/renderer.hpp"

namespace stereowalk::scene {
namespace {

CameraRig real_head_rig() {
  CameraRig rig = make_head_rig();
  rig.real = RealCameras{};
  return rig;
}

// The defaults keep the rectification's fetch within the FPGA's band: every rectified pixel's
// raw source is inside the raw image (alpha 0) and at most 6 rows away.
TEST(RealCameras, RectificationFetchesFromNearby) {
  const CameraRig rig = real_head_rig();
  const geometry::StereoCamera camera = true_calibration(rig);
  ASSERT_FALSE(camera.check()) << *camera.check();
  const geometry::StereoCamera with_priors = stereo_camera(rig, 0.45, 0.5);
  ASSERT_TRUE(with_priors.calibration);
  EXPECT_EQ(with_priors.fx, camera.fx);
  EXPECT_EQ(with_priors.camera_height, 0.45);
  const geometry::StereoCalibration& c = *camera.calibration;
  EXPECT_NEAR(camera.baseline,
              std::hypot(rig.baseline, rig.real->vertical_offset, rig.real->forward_offset), 1e-9);
  EXPECT_NEAR(c.proj_left(1, 2), c.proj_right(1, 2), 1e-9);  // one row for both
  for (const auto side : {geometry::Side::Left, geometry::Side::Right}) {
    double max_dx = 0, max_dy = 0, lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
    for (int v = 0; v < rig.height; ++v)
      for (int u = 0; u < rig.width; ++u) {
        const Eigen::Vector2d raw = geometry::raw_from_rectified(c, side, u, v);
        max_dx = std::max(max_dx, std::abs(raw.x() - u));
        max_dy = std::max(max_dy, std::abs(raw.y() - v));
        lo_x = std::min(lo_x, raw.x());
        hi_x = std::max(hi_x, raw.x());
        lo_y = std::min(lo_y, raw.y());
        hi_y = std::max(hi_y, raw.y());
      }
    std::printf("%s: |source - rectified| up to %.2f px horizontally, %.2f px vertically; "
                "sources x %.2f..%.2f, y %.2f..%.2f\n",
                side == geometry::Side::Left ? "left" : "right", max_dx, max_dy, lo_x, hi_x,
                lo_y, hi_y);
    EXPECT_LE(max_dy, 6.0);
    // alpha 0: no rectified pixel is fetched from outside the raw image (0.5 px of slack: the
    // outermost pixels' own extent).
    EXPECT_GE(lo_x, -0.5);
    EXPECT_GE(lo_y, -0.5);
    EXPECT_LE(hi_x, rig.width - 0.5);
    EXPECT_LE(hi_y, rig.height - 0.5);
  }
}

// Inner corners of the rendered board, found as calibration finds them, lie where the lens
// model projects the true corners.
TEST(RealCameras, RenderedCornersAreWhereTheLensProjectsThem) {
  const std::uint64_t seed = test::test_seed(21);
  const CalibrationBoard board;
  const World world = checkerboard_world(board);
  const auto views = checkerboard_views(real_head_rig(), board, 4, seed);
  const auto corners = checkerboard_corners(board);
  const calibration::BoardPattern pattern{board.columns, board.rows, board.square};
  double sum_sq = 0, worst = 0;
  long n = 0;
  for (const CameraRig& view : views) {
    SensorModel sensor;
    sensor.supersample = 6;  // at 4: 0.084 px RMS, 0.25 px worst (edges placed to 1/4 px)
    const RenderedPair pair = render(world, view, sensor, seed, 2);
    for (int side = 0; side < 2; ++side) {
      const auto found = calibration::find_corners(side == 0 ? pair.left : pair.right, pattern);
      ASSERT_TRUE(found);
      const Eigen::Isometry3d pose = side == 0 ? view.world_from_left : world_from_right(view);
      const geometry::LensIntrinsics& lens = side == 0 ? view.real->left : view.real->right;
      std::vector<Eigen::Vector2d> projected;
      for (const Eigen::Vector3d& p : corners)
        projected.push_back(geometry::project_raw(lens, pose.inverse() * p));
      // findChessboardCorners may number the board from either end.
      if ((found->front() - projected.front()).norm() > (found->front() - projected.back()).norm())
        std::reverse(projected.begin(), projected.end());
      for (std::size_t i = 0; i < projected.size(); ++i) {
        const double e = ((*found)[i] - projected[i]).norm();
        sum_sq += e * e;
        worst = std::max(worst, e);
        ++n;
      }
    }
  }
  const double rms = std::sqrt(sum_sq / static_cast<double>(n));
  std::printf("%ld corners: found vs projected %.3f px RMS, %.3f px worst\n", n, rms, worst);
  EXPECT_LT(rms, 0.1);
  EXPECT_LT(worst, 0.3);
}

// A tilted wall across the whole view: the rectified truth's points lie on it, and the true
// right camera, rectified by R2 and P2, sees each one on the same row, `disparity` to the left.
// The raw truth's points lie on it too.
TEST(RealCameras, RectifiedTruthMatchesProjectionOnAPlane) {
  CameraRig rig = make_head_rig(0.8, 0.1);
  rig.real = RealCameras{};
  World world;
  world.floor_half_extent = 0.0;  // no floor: the wall is the only surface
  const double yaw = 0.4;
  world.boxes.push_back(Box{{1.2, 0.0, 0.8}, {0.02, 6.0, 6.0}, yaw, Speckle{}});
  const Eigen::Vector3d normal(std::cos(yaw), std::sin(yaw), 0.0);
  const double offset = normal.dot(Eigen::Vector3d(1.2, 0, 0.8)) - 0.01;  // the near face

  const geometry::StereoCamera camera = true_calibration(rig);
  const geometry::StereoCalibration& c = *camera.calibration;
  const RectifiedTruth truth = render_rectified_truth(world, rig, camera, 2);
  const Eigen::Isometry3d right = world_from_right(rig);
  double worst_plane = 0, worst_row = 0, worst_disparity = 0;
  long visible = 0;
  for (int v = 0; v < rig.height; ++v)
    for (int u = 0; u < rig.width; ++u) {
      const double z = truth.depth.at(u, v);
      ASSERT_TRUE(std::isfinite(z)) << u << "," << v;
      const Eigen::Vector3d in_rect((u - camera.cx) / camera.fx * z,
                                    (v - camera.cy) / camera.fy * z, z);
      const Eigen::Vector3d world_point = rig.world_from_left * (c.rect_left.transpose() * in_rect);
      worst_plane = std::max(worst_plane, std::abs(normal.dot(world_point) - offset));
      const Eigen::Vector3d in_right_rect = c.rect_right * (right.inverse() * world_point);
      // P2's first three columns are the rectified right camera's intrinsics (its last column
      // moves points from the rectified left frame into it).
      const Eigen::Vector3d h = c.proj_right.leftCols<3>() * in_right_rect;
      const Eigen::Vector2d right_pixel = h.head<2>() / h.z();
      worst_row = std::max(worst_row, std::abs(right_pixel.y() - v));
      worst_disparity =
          std::max(worst_disparity, std::abs(u - right_pixel.x() - truth.disparity.at(u, v)));
      visible += truth.nonocc.at(u, v) != 0;
    }
  std::printf("plane %.2e m, row %.2e px, disparity %.2e px off; %ld of %d visible\n",
              worst_plane, worst_row, worst_disparity, visible, rig.width * rig.height);
  EXPECT_LT(worst_plane, 1e-6);  // float depth
  EXPECT_LT(worst_row, 1e-6);
  EXPECT_LT(worst_disparity, 1e-4);  // float storage of ~20 px
  EXPECT_GT(visible, rig.width * rig.height * 9 / 10);  // only the left edge is unseen

  SensorModel sensor;
  sensor.supersample = 1;
  const RenderedPair raw = render(world, rig, sensor, 1, 2);
  double worst_raw = 0;
  for (int v = 0; v < rig.height; v += 7)
    for (int x = 0; x < rig.width; x += 7) {
      const Eigen::Vector3d p =
          rig.world_from_left * (raw.gt_depth.at(x, v) * geometry::raw_ray(rig.real->left, x, v));
      worst_raw = std::max(worst_raw, std::abs(normal.dot(p) - offset));
      const Eigen::Vector2d in_right = geometry::project_raw(rig.real->right, right.inverse() * p);
      EXPECT_NEAR(x - in_right.x(), raw.gt_disparity.at(x, v), 1e-4);
    }
  EXPECT_LT(worst_raw, 1e-6);  // float depth
}

}  // namespace
}  // namespace stereowalk::scene
