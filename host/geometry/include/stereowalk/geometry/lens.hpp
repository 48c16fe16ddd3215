// SPDX-License-Identifier: Apache-2.0
// OpenCV's lens model (radial k1 k2 k3, tangential p1 p2) as plain functions on Eigen types:
// a point's raw (distorted) pixel, the ray behind a raw pixel, and the raw pixel a rectified
// pixel comes from (what cv::initUndistortRectifyMap tabulates).
#pragma once

#include <Eigen/Core>

#include "stereowalk/geometry/stereo_camera.hpp"

namespace stereowalk::geometry {

// Normalized image coordinates (x/z, y/z) moved by the distortion.
Eigen::Vector2d distort_normalized(const LensIntrinsics& lens, const Eigen::Vector2d& xy);

// The raw pixel of a point in the camera's optical frame (x right, y down, z forward; z > 0).
Eigen::Vector2d project_raw(const LensIntrinsics& lens, const Eigen::Vector3d& point);

// The ray (z = 1) behind raw pixel (u, v): the distortion inverted by Newton's method to 1e-12
// in normalized coordinates (a few iterations for a lens like the simulator's). For a lens so
// strong that the model folds over there is no unique answer; the nearest to the undistorted
// guess is returned.
Eigen::Vector3d raw_ray(const LensIntrinsics& lens, double u, double v);

enum class Side { Left, Right };

// The raw pixel that rectified pixel (u, v) of one camera shows: the ray through (u, v) of
// P1 (P2), turned back by R1 (R2) into the raw camera's frame and projected through its lens.
Eigen::Vector2d raw_from_rectified(const StereoCalibration& calibration, Side side, double u,
                                   double v);

}  // namespace stereowalk::geometry
