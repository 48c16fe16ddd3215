// The floor as the joint angles put it (the kinematic prior of the plane extractor): the support
// foot's sole plane expressed in the left camera's optical frame (x right, y down, z forward), as
// a geometry::Plane3d (unit normal up, towards the camera; distance = the camera's height).
#pragma once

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

}  // namespace stereowalk::kinematics
