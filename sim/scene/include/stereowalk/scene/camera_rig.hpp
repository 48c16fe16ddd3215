// SPDX-License-Identifier: Apache-2.0
// The simulated stereo head: a rectified pinhole pair and the projections between pixels,
// camera frames and the world; optionally (RealCameras) two real cameras instead, with lens
// distortion, their own intrinsics and a right camera slightly turned and offset.
//
// Frames: the world is x forward, y left, z up (ROS REP 103) with the floor at z = 0. A camera's
// optical frame is x right, y down, z forward. The right camera is the left one translated by
// +baseline along the left camera's x axis, so a left pixel (x, y) with disparity d matches the
// right pixel (x - d, y), and d = fx * baseline / Z with Z the depth along the optical axis.
// Pixel (x, y) has its centre at the integer coordinates (x, y).
#pragma once

#include <filesystem>
#include <numbers>
#include <optional>

#include <Eigen/Geometry>

#include "stereowalk/geometry/stereo_camera.hpp"

namespace stereowalk::scene {

// Two real cameras, as a head assembled from two sensor boards would be: OpenCV's lens model
// per camera (barrel k1 -0.02, k2 0.005, tangential 1.5-3e-4), focal lengths 0.45-0.6% apart,
// principal points 1-2 px off centre, and the right camera turned by (0.2, -0.25, -0.3) degrees
// about the left's x, y, z and offset 0.5 mm down and 0.3 mm forward. With these defaults the
// ideal rectification (scene::true_calibration, alpha 0) fetches each rectified pixel of the
// 352x288 pair from at most 5.8 (left) / 5.9 (right) px away vertically and 7.6 / 7.5 px
// horizontally in the raw images (tests/scene prints it; the FPGA's band corrects +-7 rows).
struct RealCameras {
  geometry::LensIntrinsics left{201.3, 200.6, 177.4, 142.9,
                                {-0.020, 0.0050, 2.0e-4, -3.0e-4, 0.0}};
  geometry::LensIntrinsics right{200.1, 199.7, 173.9, 144.3,
                                 {-0.018, 0.0045, -1.5e-4, 2.5e-4, 0.0}};
  // The right camera's orientation: x_right = R * x_left with R = exp([right_rotation]x), a
  // rotation vector in the left camera's optical frame, radians.
  Eigen::Vector3d right_rotation{0.2 * std::numbers::pi / 180, -0.25 * std::numbers::pi / 180,
                                 -0.3 * std::numbers::pi / 180};
  // The right camera centre is at (baseline, vertical_offset, forward_offset) in the left
  // camera's optical frame (y down, z forward), metres.
  double vertical_offset = 0.0005;
  double forward_offset = 0.0003;
};

struct CameraRig {
  int width = 352;
  int height = 288;
  double fx = 200, fy = 200, cx = 175.5, cy = 143.5;  // pixels, shared by both cameras
  double baseline = 0.05;                             // metres, left to right camera centre
  Eigen::Isometry3d world_from_left = Eigen::Isometry3d::Identity();
  // Absent: the ideal rectified pair above (fx..cy shared, the right camera at +baseline along
  // x). Present: the cameras render raw, distorted images and fx..cy are unused by the renderer.
  std::optional<RealCameras> real;
};

// The head camera pose of the robot standing on the floor: the left camera centre at
// (x, y, head_height), looking along the heading `yaw` (about world z, 0 = world +x) and tilted
// down by `pitch_rad` (positive looks down), no roll. Intrinsics and baseline are the defaults.
CameraRig make_head_rig(double head_height = 0.45, double pitch_rad = std::numbers::pi / 6.0,
                        double x = 0.0, double y = 0.0, double yaw = 0.0);

// Pose of the right camera: the left one moved by +baseline along its own x axis; with real
// cameras, turned and offset as RealCameras says.
Eigen::Isometry3d world_from_right(const CameraRig& rig);

// The real right camera in the left camera's frame: x_right = rotation * x_left + translation
// (OpenCV stereoCalibrate's R, T).
Eigen::Matrix3d right_from_left_rotation(const RealCameras& cameras);
Eigen::Vector3d right_from_left_translation(const RealCameras& cameras, double baseline);

// Unnormalized direction (z = 1) of the ray through pixel coordinates (u, v), in the optical
// frame of either camera (both share the intrinsics).
Eigen::Vector3d pixel_ray(const CameraRig& rig, double u, double v);

// The point at depth z (along the optical axis) seen at pixel (u, v), in that camera's frame.
Eigen::Vector3d back_project(const CameraRig& rig, double u, double v, double depth);

// Pixel coordinates of a point given in a camera's optical frame; its z must be > 0.
Eigen::Vector2d project(const CameraRig& rig, const Eigen::Vector3d& point_in_camera);

// The world point seen by the left camera at pixel (u, v) and depth z.
Eigen::Vector3d world_point(const CameraRig& rig, double u, double v, double depth);

double disparity_from_depth(const CameraRig& rig, double depth);  // fx * baseline / depth
double depth_from_disparity(const CameraRig& rig, double disparity);

// The calibration the host knows (host/geometry), with the head's height and pitch as priors;
// with real cameras their true calibration (true_calibration in real_cameras.hpp).
geometry::StereoCamera stereo_camera(const CameraRig& rig, double head_height, double pitch_rad);

// Writes it as the host reads it (geometry::write_camera_yaml: cv::FileStorage YAML with
// image_width, image_height, fx, fy, cx, cy, baseline (m), camera_height (m), camera_pitch
// (rad, positive looks down)). Throws io::IoError when the file cannot be written.
void write_camera_yaml(const std::filesystem::path& path, const CameraRig& rig,
                       double head_height, double pitch_rad);

}  // namespace stereowalk::scene
