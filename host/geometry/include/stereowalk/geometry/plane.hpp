// SPDX-License-Identifier: Apache-2.0
// A plane in the left camera's optical frame (x right, y down, z forward), as the floor is
// seen: n.p + distance is the signed height of a point p above the plane, with the unit normal
// n pointing to the camera's side, so `distance` is the camera's own height above the plane.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace stereowalk::geometry {

struct Plane3d {
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitY();  // unit; level camera: up is -y
  double distance = 0.0;                               // metres, camera to plane

  double height(const Eigen::Vector3d& p) const { return normal.dot(p) + distance; }

  // The plane through three points, its normal turned to the camera's side; a zero normal
  // when the points are collinear.
  static Plane3d through(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c) {
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (!(norm > 0)) return {Eigen::Vector3d::Zero(), 0.0};
    n /= norm;
    double d = -n.dot(a);
    if (d < 0) {
      n = -n;
      d = -d;
    }
    return {n, d};
  }
};

// The camera's attitude over a floor plane: its height, its pitch (the optical axis's angle
// below the plane, positive looking down) and its roll about the optical axis (positive when the
// camera turned clockwise as seen from behind, so the horizon runs down to the image's left).
struct CameraAttitude {
  double height = 0.0;  // metres
  double pitch = 0.0;   // radians
  double roll = 0.0;    // radians
};

inline CameraAttitude attitude_over(const Plane3d& floor) {
  const Eigen::Vector3d& n = floor.normal;
  // Up seen from a camera pitched by p and then rolled by r about its optical axis is
  // (-sin r cos p, -cos r cos p, -sin p).
  return {floor.distance, std::asin(std::clamp(-n.z(), -1.0, 1.0)), std::atan2(-n.x(), -n.y())};
}

// The floor seen by a camera at `height` over it, pitched down by `pitch` and rolled by `roll`
// (the inverse of attitude_over).
inline Plane3d plane_below(double height, double pitch, double roll = 0.0) {
  const Eigen::Vector3d n(-std::sin(roll) * std::cos(pitch), -std::cos(roll) * std::cos(pitch),
                          -std::sin(pitch));
  return {n, height};
}

// Angle between two planes' normals, radians.
inline double normal_angle(const Plane3d& a, const Plane3d& b) {
  return std::atan2(a.normal.cross(b.normal).norm(), a.normal.dot(b.normal));
}

// The floor frame under the camera: origin at the camera centre's foot on the plane, z along the
// normal (up), x the optical axis projected onto the plane (forward), y = z x x (left). Returns
// floor_from_camera. The optical axis must not be perpendicular to the plane.
inline Eigen::Isometry3d floor_from_camera(const Plane3d& floor) {
  const Eigen::Vector3d z = floor.normal;
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - z * z.z();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d floor_from_camera_rotation;
  floor_from_camera_rotation.row(0) = x.transpose();
  floor_from_camera_rotation.row(1) = y.transpose();
  floor_from_camera_rotation.row(2) = z.transpose();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = floor_from_camera_rotation;
  t.translation() = Eigen::Vector3d(0, 0, floor.distance);  // the camera is `distance` above
  return t;
}

}  // namespace stereowalk::geometry
