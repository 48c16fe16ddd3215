// SPDX-License-Identifier: Apache-2.0
// The floor as the joint angles put it (the kinematic prior of the plane extractor): the support
// foot's sole plane expressed in the left camera's optical frame (x right, y down, z forward), as
// a geometry::Plane3d (unit normal up, towards the camera; distance = the camera's height).
#pragma once

#include <cmath>

#include <Eigen/Geometry>

#include "stereowalk/geometry/plane.hpp"

namespace stereowalk::kinematics {

// The sole plane (z = 0 of the foot sole frame) in the frame of a camera at foot_from_camera.
inline geometry::Plane3d floor_in_camera(const Eigen::Isometry3d& foot_from_camera) {
  // Up in camera coordinates is the foot's z axis seen from the camera: the third row of the
  // camera-to-foot rotation. The camera's height is its z in the foot frame.
  const Eigen::Vector3d up = foot_from_camera.linear().row(2).transpose();
  return {up.normalized(), foot_from_camera.translation().z()};
}

// The bearing on the floor (radians about world z, 0 = world +x) of a camera's view direction,
// its tilt and roll taken from the floor it sees and its yaw from the kinematics: the camera
// world_from_camera (the joints' estimate) is first turned, in its own frame, by the smallest
// rotation that lays its kinematic up onto `floor_normal` (the extracted floor's unit normal, up,
// in the camera frame). Why: the joints' calibration errors tilt the kinematic camera by a degree
// or so, and a tilt of a camera looking down turns the bearing of its view direction (a roll
// error by about itself times tan(pitch)), by an amount that changes as the head pans. An error
// that is a pure tilt (about a horizontal axis) then leaves the bearing exact; a turn about the
// vertical (the odometry's) stays.
inline double levelled_bearing(const Eigen::Matrix3d& world_from_camera,
                               const Eigen::Vector3d& floor_normal) {
  const Eigen::Vector3d kinematic_up = world_from_camera.transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = floor_normal.cross(kinematic_up);
  const double sin_tilt = axis.norm();
  const Eigen::Vector3d view =
      sin_tilt > 1e-12 ? Eigen::Vector3d(Eigen::AngleAxisd(std::atan2(sin_tilt, floor_normal.dot(kinematic_up)),
                                                           axis / sin_tilt) *
                                         Eigen::Vector3d::UnitZ())
                       : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d forward = world_from_camera * view;
  return std::atan2(forward.y(), forward.x());
}

}  // namespace stereowalk::kinematics
