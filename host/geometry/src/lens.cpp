// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/geometry/lens.hpp"

#include <cmath>

#include <Eigen/LU>

namespace stereowalk::geometry {

Eigen::Vector2d distort_normalized(const LensIntrinsics& lens, const Eigen::Vector2d& xy) {
  const auto& [k1, k2, p1, p2, k3] = lens.distortion;
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Vector2d project_raw(const LensIntrinsics& lens, const Eigen::Vector3d& point) {
  const Eigen::Vector2d d = distort_normalized(lens, point.head<2>() / point.z());
  return {lens.fx * d.x() + lens.cx, lens.fy * d.y() + lens.cy};
}

Eigen::Vector3d raw_ray(const LensIntrinsics& lens, double u, double v) {
  const auto& [k1, k2, p1, p2, k3] = lens.distortion;
  const Eigen::Vector2d target((u - lens.cx) / lens.fx, (v - lens.cy) / lens.fy);
  Eigen::Vector2d xy = target;
  // Newton on distort(xy) = target: quadratic convergence, so a strong lens converges too
  // (OpenCV's fixed-point iteration takes 6 steps to 1e-12 at the simulator's image corner).
  constexpr int kMaxIterations = 30;
  for (int i = 0; i < kMaxIterations; ++i) {
    const double x = xy.x(), y = xy.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double slope = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);  // d radial / d r2
    const Eigen::Vector2d residual = distort_normalized(lens, xy) - target;
    Eigen::Matrix2d jacobian;
    jacobian(0, 0) = radial + 2.0 * slope * x * x + 2.0 * p1 * y + 6.0 * p2 * x;
    jacobian(0, 1) = 2.0 * slope * x * y + 2.0 * p1 * x + 2.0 * p2 * y;
    jacobian(1, 0) = jacobian(0, 1);
    jacobian(1, 1) = radial + 2.0 * slope * y * y + 6.0 * p1 * y + 2.0 * p2 * x;
    const Eigen::Vector2d step = jacobian.inverse() * residual;
    xy -= step;
    if (step.squaredNorm() < 1e-26) break;  // 1e-13: below the 1e-12 promised
  }
  return {xy.x(), xy.y(), 1.0};
}

Eigen::Vector2d raw_from_rectified(const StereoCalibration& c, Side side, double u, double v) {
  const bool left = side == Side::Left;
  const Eigen::Matrix<double, 3, 4>& p = left ? c.proj_left : c.proj_right;
  const Eigen::Matrix3d& rect = left ? c.rect_left : c.rect_right;
  // P = [f 0 cx tx; 0 f cy 0; 0 0 1 0]: tx only shifts the camera centre, not the ray.
  const Eigen::Vector3d ray_rect((u - p(0, 2)) / p(0, 0), (v - p(1, 2)) / p(1, 1), 1.0);
  return project_raw(left ? c.left : c.right, rect.transpose() * ray_rect);
}

}  // namespace stereowalk::geometry
