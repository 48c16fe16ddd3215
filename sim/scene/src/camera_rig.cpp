// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/scene/camera_rig.hpp"

#include "stereowalk/scene/real_cameras.hpp"

namespace stereowalk::scene {

CameraRig make_head_rig(double head_height, double pitch_rad, double x, double y, double yaw) {
  // Optical axes in world terms for a level camera looking along world +x:
  // optical x (right) = world -y, optical y (down) = world -z, optical z (forward) = world +x.
  Eigen::Matrix3d level;
  level.col(0) = -Eigen::Vector3d::UnitY();
  level.col(1) = -Eigen::Vector3d::UnitZ();
  level.col(2) = Eigen::Vector3d::UnitX();
  // A positive rotation about world y (left) tilts +x towards -z: looking down.
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()))
          .toRotationMatrix() *
      level;
  CameraRig rig;
  rig.world_from_left.setIdentity();
  rig.world_from_left.linear() = rotation;
  rig.world_from_left.translation() = Eigen::Vector3d(x, y, head_height);
  return rig;
}

Eigen::Isometry3d world_from_right(const CameraRig& rig) {
  if (!rig.real) return rig.world_from_left * Eigen::Translation3d(rig.baseline, 0.0, 0.0);
  Eigen::Isometry3d left_from_right = Eigen::Isometry3d::Identity();
  left_from_right.linear() = right_from_left_rotation(*rig.real).transpose();
  left_from_right.translation() =
      Eigen::Vector3d(rig.baseline, rig.real->vertical_offset, rig.real->forward_offset);
  return rig.world_from_left * left_from_right;
}

Eigen::Matrix3d right_from_left_rotation(const RealCameras& cameras) {
  const double angle = cameras.right_rotation.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, cameras.right_rotation / angle).toRotationMatrix();
}

Eigen::Vector3d right_from_left_translation(const RealCameras& cameras, double baseline) {
  // x_right = R (x_left - c) with c the right centre in the left frame.
  const Eigen::Vector3d centre(baseline, cameras.vertical_offset, cameras.forward_offset);
  return -right_from_left_rotation(cameras) * centre;
}

Eigen::Vector3d pixel_ray(const CameraRig& rig, double u, double v) {
  return {(u - rig.cx) / rig.fx, (v - rig.cy) / rig.fy, 1.0};
}

Eigen::Vector3d back_project(const CameraRig& rig, double u, double v, double depth) {
  return depth * pixel_ray(rig, u, v);
}

Eigen::Vector2d project(const CameraRig& rig, const Eigen::Vector3d& p) {
  return {rig.fx * p.x() / p.z() + rig.cx, rig.fy * p.y() / p.z() + rig.cy};
}

Eigen::Vector3d world_point(const CameraRig& rig, double u, double v, double depth) {
  return rig.world_from_left * back_project(rig, u, v, depth);
}

double disparity_from_depth(const CameraRig& rig, double depth) {
  return rig.fx * rig.baseline / depth;
}

double depth_from_disparity(const CameraRig& rig, double disparity) {
  return rig.fx * rig.baseline / disparity;
}

geometry::StereoCamera stereo_camera(const CameraRig& rig, double head_height, double pitch_rad) {
  if (rig.real) {
    geometry::StereoCamera c = true_calibration(rig);
    c.camera_height = head_height;
    c.camera_pitch = pitch_rad;
    return c;
  }
  geometry::StereoCamera c;
  c.image_width = rig.width;
  c.image_height = rig.height;
  c.fx = rig.fx;
  c.fy = rig.fy;
  c.cx = rig.cx;
  c.cy = rig.cy;
  c.baseline = rig.baseline;
  c.camera_height = head_height;
  c.camera_pitch = pitch_rad;
  return c;
}

void write_camera_yaml(const std::filesystem::path& path, const CameraRig& rig,
                       double head_height, double pitch_rad) {
  geometry::write_camera_yaml(path, stereo_camera(rig, head_height, pitch_rad));
}

}  // namespace stereowalk::scene
