// SPDX-License-Identifier: Apache-2.0
// The simulator's truth about real cameras (CameraRig::real): their exact calibration with its
// ideal rectification, and the ground truth of a rectified virtual camera, i.e. what a stereo
// system rectifying with a given calibration should measure.
#pragma once

#include <cstdint>

#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/plane.hpp"
#include "stereowalk/scene/camera_rig.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::scene {

// The exact calibration of a rig with real cameras (its lenses, R, T; reprojection error 0)
// and its ideal rectification (calibration::rectify: cv::stereoRectify, zero disparity, alpha
// 0), as the rectified StereoCamera camera.yaml holds. Throws std::invalid_argument for a rig
// without real cameras.
geometry::StereoCamera true_calibration(const CameraRig& rig);

// Ground truth per rectified left pixel (u, v) of a calibrated camera, with the true world and
// left camera pose of `rig`: the ray through (u, v) of P1 turned back by R1 into the left
// camera and cast from the true left centre.
struct RectifiedTruth {
  Plane<float> depth;      // metres along the rectified optical axis, +inf: no surface
  Plane<float> disparity;  // P1's fx * camera.baseline / depth: what the system should measure
  Plane<std::uint8_t> nonocc;  // 255: the point is in the raw right image and seen from the
                               // true right camera centre, else 0
};

// Throws std::invalid_argument when the rig has no real cameras or the camera no calibration.
RectifiedTruth render_rectified_truth(const World& world, const CameraRig& rig,
                                      const geometry::StereoCamera& camera, unsigned threads = 0);

}  // namespace stereowalk::scene
