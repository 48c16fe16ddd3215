// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/scene/real_cameras.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "stereowalk/calibration/calibration.hpp"
#include "stereowalk/geometry/lens.hpp"

namespace stereowalk::scene {

geometry::StereoCamera true_calibration(const CameraRig& rig) {
  if (!rig.real) throw std::invalid_argument("true_calibration: the rig has no real cameras");
  geometry::StereoCalibration c;
  c.left = rig.real->left;
  c.right = rig.real->right;
  c.rotation = right_from_left_rotation(*rig.real);
  c.translation = right_from_left_translation(*rig.real, rig.baseline);
  calibration::rectify(c, rig.width, rig.height);
  return calibration::rectified_camera(c, rig.width, rig.height);
}

RectifiedTruth render_rectified_truth(const World& world, const CameraRig& rig,
                                      const geometry::StereoCamera& camera, unsigned threads) {
  if (!rig.real || !camera.calibration)
    throw std::invalid_argument(
        "render_rectified_truth: needs a rig with real cameras and a calibrated camera");
  const int w = camera.image_width, h = camera.image_height;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  RectifiedTruth out{Plane<float>(w, h, kInf), Plane<float>(w, h, kInf),
                     Plane<std::uint8_t>(w, h, 0)};
  const RayCaster caster(world);
  const geometry::StereoCalibration& cal = *camera.calibration;
  // World from the rectified left frame: x_rect = R1 x_left.
  const Eigen::Matrix3d world_from_rect = rig.world_from_left.linear() * cal.rect_left.transpose();
  const Eigen::Vector3d left_centre = rig.world_from_left.translation();
  const Eigen::Isometry3d right_pose = world_from_right(rig);
  const Eigen::Matrix3d right_from_world = right_pose.linear().transpose();
  const Eigen::Vector3d right_centre = right_pose.translation();
  const geometry::LensIntrinsics& right_lens = rig.real->right;

  const auto row = [&](int v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray_rect((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1);
      const Eigen::Vector3d unit = ray_rect.normalized();
      const auto hit = caster.cast(left_centre, world_from_rect * unit);
      if (!hit) continue;
      const double depth = hit->distance * unit.z();
      out.depth.at(u, v) = static_cast<float>(depth);
      out.disparity.at(u, v) = static_cast<float>(camera.fx * camera.baseline / depth);
      const Eigen::Vector3d in_right = right_from_world * (hit->point - right_centre);
      if (in_right.z() <= 0) continue;
      const Eigen::Vector2d raw = geometry::project_raw(right_lens, in_right);
      if (raw.x() < -0.5 || raw.x() > w - 0.5 || raw.y() < -0.5 || raw.y() > h - 0.5) continue;
      const Eigen::Vector3d to_point = hit->point - right_centre;
      const double distance = to_point.norm();
      const auto seen = caster.cast(right_centre, to_point / distance);
      // The renderer's tolerance: 1 um at 1 m.
      if (!seen || seen->distance >= distance * (1.0 - 1e-6)) out.nonocc.at(u, v) = 255;
    }
  };
  if (threads == 0) threads = std::clamp(std::thread::hardware_concurrency(), 1U, 8U);
  threads = std::min(threads, static_cast<unsigned>(h));
  {
    std::vector<std::jthread> workers;  // joined at the end of this block, before the return
    for (unsigned t = 0; t < threads; ++t)
      workers.emplace_back([&row, t, threads, h] {
        for (int v = static_cast<int>(t); v < h; v += static_cast<int>(threads)) row(v);
      });
  }
  return out;
}

}  // namespace stereowalk::scene
