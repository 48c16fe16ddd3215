// SPDX-License-Identifier: Apache-2.0
// Poses on the floor: x, y and yaw about the vertical, as an Eigen::Isometry3d (z = 0, no roll or
// pitch), the form in which feet stand and odometry integrates.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

namespace stereowalk::kinematics {

// Translation (x, y, 0) then rotation by `yaw` about z.
inline Eigen::Isometry3d planar_pose(double x, double y, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, 0.0);
  return pose;
}

// Heading of a pose: the angle of its x axis projected onto the floor, in (-pi, pi].
inline double yaw_of(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  return std::atan2(r(1, 0), r(0, 0));
}

// The pose's shadow on the floor: its x, y and yaw; height, roll and pitch dropped.
inline Eigen::Isometry3d project_onto_floor(const Eigen::Isometry3d& pose) {
  return planar_pose(pose.translation().x(), pose.translation().y(), yaw_of(pose));
}

}  // namespace stereowalk::kinematics
