// SPDX-License-Identifier: Apache-2.0
// The rectified stereo camera as the host knows it: intrinsics shared by both cameras, the
// baseline, and optionally the prior of the camera's height above the floor and its pitch, and
// the calibration of the raw cameras it was rectified from. Read and written as OpenCV
// FileStorage YAML (camera.yaml, as `stereowalk render` and `stereowalk calibrate` write it).
// Disparity to 3D points in the left camera's optical frame (x right, y down, z forward).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/hls/stereo_model.hpp"

namespace stereowalk::geometry {

// One camera's raw (distorted) intrinsics, OpenCV's model.
struct LensIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3
};

// What calibration found (or the simulator's truth): both lenses, the right camera's pose in the
// left's frame (x_right = rotation * x_left + translation, OpenCV stereoCalibrate's R, T; metres),
// and the rectification (OpenCV stereoRectify's R1, R2, P1, P2).
struct StereoCalibration {
  LensIntrinsics left, right;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rect_left = Eigen::Matrix3d::Identity(),
                  rect_right = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> proj_left = Eigen::Matrix<double, 3, 4>::Zero(),
                              proj_right = Eigen::Matrix<double, 3, 4>::Zero();
  double reprojection_error_px = 0;  // stereo RMS, 0 for the simulator's truth
};

// The rectified geometry (fx, fy, cx, cy, baseline) is what all host code uses; for a calibrated
// camera it is the rectification's: P1's fx, fy, cx, cy and baseline = -P2(0,3) / P2(0,0).
struct StereoCamera {
  int image_width = 352;
  int image_height = 288;
  double fx = 200, fy = 200, cx = 175.5, cy = 143.5;  // pixels
  double baseline = 0.05;                             // metres, left to right camera centre
  std::optional<double> camera_height;  // metres above the floor (prior)
  std::optional<double> camera_pitch;   // radians, positive looking down (prior)
  std::optional<StereoCalibration> calibration;  // absent: input already rectified

  // A problem with the values (sizes, focal lengths, baseline not positive and finite, the
  // principal point outside the image; a calibration with non-finite numbers, lenses without a
  // positive focal length, rotations that are not rotations, or a rectified geometry that is
  // not its P1 / P2), or nullopt. Calibration messages name the camera.yaml key.
  std::optional<std::string> check() const;

  // z = fx * baseline / disparity (disparity in pixels, > 0).
  double depth(double disparity) const { return fx * baseline / disparity; }
  // The point seen at pixel (u, v) with this disparity, in the left camera's frame.
  Eigen::Vector3d back_project(double u, double v, double disparity) const;
};

// Throws io::IoError naming the file and the problem: unreadable, not FileStorage YAML, a key
// missing or not a number, a value StereoCamera::check refuses. The calibration's keys
// (left_camera_matrix, left_distortion, right_camera_matrix, right_distortion, stereo_rotation,
// stereo_translation, rect_left_rotation, rect_right_rotation, rect_left_projection,
// rect_right_projection: matrices; reprojection_error: a number) are all present or all absent.
StereoCamera read_camera_yaml(const std::filesystem::path& path);
// Throws io::IoError when the file cannot be written (callers that need all-or-nothing output
// write through io::OutputSet).
void write_camera_yaml(const std::filesystem::path& path, const StereoCamera& camera);

// One reconstructed point.
struct CameraPoint {
  Eigen::Vector3f position;  // metres, left camera frame
  std::uint8_t reliability = 0;
  std::uint16_t u = 0, v = 0;  // pixel
};

// Every pixel flagged VALID with reliability >= min_reliability and a positive disparity
// (1/16 px, as the engine sends it), in raster order. Throws std::invalid_argument when the
// frame's size is not the camera's.
std::vector<CameraPoint> disparity_to_points(const hls::DisparityFrame& frame,
                                             const StereoCamera& camera,
                                             std::uint8_t min_reliability = 0);
// The same into `points` (cleared first; its capacity is reused frame after frame).
void disparity_to_points(const hls::DisparityFrame& frame, const StereoCamera& camera,
                         std::uint8_t min_reliability, std::vector<CameraPoint>& points);

// The smallest disparity taken as a measurement: the engine's resolution, 1/16 px.
inline constexpr double kMinDisparity = 1.0 / 16.0;

// The same from a disparity image in pixels, as `stereowalk match` writes disparity.pfm (a pixel
// without disparity is +inf, NaN or below kMinDisparity), and a reliability image of the same size (nullptr:
// every pixel 255). Throws std::invalid_argument when a size is not the camera's.
std::vector<CameraPoint> disparity_to_points(const Plane<float>& disparity,
                                             const Plane<std::uint8_t>* reliability,
                                             const StereoCamera& camera,
                                             std::uint8_t min_reliability = 0);

}  // namespace stereowalk::geometry
