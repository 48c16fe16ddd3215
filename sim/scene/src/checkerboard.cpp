// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/scene/checkerboard.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "stereowalk/geometry/lens.hpp"

namespace stereowalk::scene {

namespace {

constexpr double kBoardThickness = 0.01;

double uniform(std::mt19937_64& engine, double lo, double hi) {
  // From the raw engine output, as scenes.cpp does: std:: distributions differ between
  // standard libraries, and a seed must give the same views everywhere.
  return lo + (hi - lo) * (static_cast<double>(engine() >> 11) * 0x1.0p-53);
}

// A point of the board's face at face coordinates (u, v), metres from its centre.
Eigen::Vector3d on_board(double u, double v) {
  // Face 0 (-x) of an unrotated box: uv = (local y, local z).
  return kBoardCentre + Eigen::Vector3d(0.0, u, v);
}

// Whether a world point is at least `margin` px inside the raw image of a camera.
bool inside(const CameraRig& rig, const Eigen::Isometry3d& world_from_camera,
            const geometry::LensIntrinsics& lens, const Eigen::Vector3d& world, double margin) {
  const Eigen::Vector3d p = world_from_camera.inverse() * world;
  if (p.z() <= 0.05) return false;
  const Eigen::Vector2d raw = geometry::project_raw(lens, p);
  return raw.x() >= margin && raw.y() >= margin && raw.x() <= rig.width - 1 - margin &&
         raw.y() <= rig.height - 1 - margin;
}

}  // namespace

World checkerboard_world(const CalibrationBoard& board) {
  World world;
  world.floor = Carpet{3};
  Box box;
  box.centre = kBoardCentre + Eigen::Vector3d(0.5 * kBoardThickness, 0.0, 0.0);
  box.size = Eigen::Vector3d(kBoardThickness, (board.columns + 1) * board.square + 2 * board.border,
                             (board.rows + 1) * board.square + 2 * board.border);
  box.texture = board;
  world.boxes.push_back(box);
  return world;
}

std::vector<Eigen::Vector3d> checkerboard_corners(const CalibrationBoard& board) {
  std::vector<Eigen::Vector3d> corners;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.columns; ++c)
      corners.push_back(on_board((c + 1 - 0.5 * (board.columns + 1)) * board.square,
                                 (r + 1 - 0.5 * (board.rows + 1)) * board.square));
  return corners;
}

std::vector<CameraRig> checkerboard_views(const CameraRig& rig, const CalibrationBoard& board,
                                          int count, std::uint64_t seed) {
  if (!rig.real) throw std::invalid_argument("checkerboard_views: the rig has no real cameras");
  constexpr double kPi = std::numbers::pi;
  constexpr double kMarginPx = 6.0;
  std::mt19937_64 engine(seed);
  const double half_u = 0.5 * (board.columns + 1) * board.square + 0.4 * board.border;
  const double half_v = 0.5 * (board.rows + 1) * board.square + 0.4 * board.border;
  std::vector<CameraRig> views;
  // Most random poses lose part of the board; the bound only stops a board that never fits.
  for (long attempt = 0; static_cast<int>(views.size()) < count; ++attempt) {
    if (attempt > 10000L * count)
      throw std::invalid_argument("checkerboard_views: the board does not fit the images");
    const double off_normal = uniform(engine, 0.0, 35.0) * kPi / 180;
    const double azimuth = uniform(engine, 0.0, 2 * kPi);
    const double distance = uniform(engine, 0.35, 0.7);
    const Eigen::Vector3d towards(-std::cos(off_normal), std::sin(off_normal) * std::cos(azimuth),
                                  std::sin(off_normal) * std::sin(azimuth));
    const Eigen::Vector3d position = kBoardCentre + distance * towards;
    const Eigen::Vector3d target =
        on_board(uniform(engine, -0.15, 0.15), uniform(engine, -0.12, 0.12));
    const Eigen::Vector3d z = (target - position).normalized();
    const Eigen::Vector3d y0 = (-Eigen::Vector3d::UnitZ() + z.z() * z).normalized();  // down
    const double roll = uniform(engine, -30.0, 30.0) * kPi / 180;
    const Eigen::Vector3d y = Eigen::AngleAxisd(roll, z) * y0;
    CameraRig view = rig;
    view.world_from_left.setIdentity();
    view.world_from_left.linear() << y.cross(z), y, z;
    view.world_from_left.translation() = position;
    const Eigen::Isometry3d right = world_from_right(view);
    bool fits = true;
    // The outline of squares and border, sampled along its edges: the lens bends it.
    for (int i = 0; i <= 16 && fits; ++i) {
      const double t = -1.0 + i / 8.0;
      for (const Eigen::Vector3d& p : {on_board(t * half_u, -half_v), on_board(t * half_u, half_v),
                                       on_board(-half_u, t * half_v), on_board(half_u, t * half_v)})
        fits = fits && inside(view, view.world_from_left, view.real->left, p, kMarginPx) &&
               inside(view, right, view.real->right, p, kMarginPx);
    }
    if (fits) views.push_back(view);
  }
  return views;
}

}  // namespace stereowalk::scene
