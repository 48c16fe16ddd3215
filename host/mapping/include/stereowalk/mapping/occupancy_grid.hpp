// SPDX-License-Identifier: Apache-2.0
// The egocentric occupancy grid of the paper's section VI: a square grid of obstacle
// probabilities centred on the robot, kept by Bayesian updates in log-odds, that moves with the
// robot by whole cells (eqs. (1), (2)) while the robot's sub-cell position and its global
// orientation are kept apart.
//
// Frames. The grid's axes are world-aligned: turning the robot only changes `orientation()`.
// Grid coordinates (ix, iy) run over 0 .. n-1 along x and y; the robot is always in the centre
// cell (c, c) with c = n / 2 (integer division: for an even n, 100 by default, the robot's cell
// has c cells below it and c - 1 above). The robot's position inside that cell is (Bx, By) in
// [0, cell) from the cell's lower corner. Metric positions (`world_to_cell`, `cell_centre`,
// the snapshot's origin, `update`'s target frame) are relative to the robot: world-aligned axes,
// the robot at (0, 0).
//
// Storage is one flat array per quantity, addressed through an offset (ox, oy) as a torus:
// grid cell (ix, iy) lives at ((ix + ox) mod n) + ((iy + oy) mod n) * n. Moving across cells adds
// the shift to the offset and resets only the rows and columns that enter at the border; no cell
// is copied (the paper: "no data has to be moved physically").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "stereowalk/mapping/grid_map.hpp"
#include "stereowalk/perception/floor.hpp"

namespace stereowalk::mapping {

struct OccupancyGridSettings {
  double size = 4.0;   // metres per side (the paper's 4 m x 4 m)
  double cell = 0.04;  // metres; cells per side = round(size / cell), any count >= 1
  // Inverse sensor model: the obstacle probability one frame's evidence stands for.
  double hit_probability = 0.7;   // the cell held obstacle or hole points
  double miss_probability = 0.4;  // the cell held floor points only
  // Clamp of the belief, so that enough opposite evidence turns a cell (a moved obstacle, an
  // early misclassification) instead of it saturating for ever.
  double min_probability = 0.12;
  double max_probability = 0.97;
  // Points farther than this from the camera's foot point are left out (their disparity is too
  // coarse: at 2 m a tenth of a pixel is centimetres of height).
  double max_range = 2.0;  // metres
  // Points of a class a cell needs in one frame for that frame to count, so that one stray
  // point does not mark a cell.
  int min_points = 2;
  // And the share of a cell's points in one frame that must be obstacle or hole for a hit: a
  // cell of 30 floor points at 1 m holds a stray misclassified point or two in every few frames
  // (about 1% of floor points are), which would otherwise mark it; a cell on an obstacle's edge
  // holds a third or more.
  double min_obstacle_fraction = 0.2;
};

// Eqs. (1) and (2): the whole cells the robot crosses and its new position inside its cell.
struct CellShift {
  Eigen::Vector2i shift = Eigen::Vector2i::Zero();               // (Sx, Sy)
  Eigen::Vector2d position_in_cell = Eigen::Vector2d::Zero();  // new (Bx, By), in [0, cell)
};
// (Sx, Sy) = floor((B + d) / CS), B <- B + d - CS * S (the paper's eq. (2) as printed drops B).
// Rounding is corrected so that the new position always lies in [0, cell). Throws
// std::invalid_argument for a cell size that is not positive or a non-finite displacement.
CellShift cell_shift(const Eigen::Vector2d& position_in_cell, const Eigen::Vector2d& displacement,
                     double cell_size);

class OccupancyGrid {
 public:
  // Starts with every cell at probability 0.5 and time 0 (never seen), the robot in the middle
  // of the centre cell with orientation 0. Throws std::invalid_argument naming the setting for
  // settings that cannot work (sizes not positive, probabilities out of order, min_points < 1).
  explicit OccupancyGrid(OccupancyGridSettings settings = {});

  // --- Motion (section VI.B) -------------------------------------------------------------------
  // Displacement (dx, dy) in the grid's world-aligned frame, metres, and the change of the global
  // orientation, radians. Shifts the grid by whole cells when the robot leaves its cell; the
  // cells entering at the border start unknown again. Returns the shift (Sx, Sy). Throws
  // std::invalid_argument for non-finite arguments.
  Eigen::Vector2i move(double dx, double dy, double dalpha);
  // One step as odometry gives it: the translation in the robot's frame before the step (x
  // forward, y left), then the turn.
  Eigen::Vector2i move_robot(const Eigen::Vector2d& step_in_robot_frame, double dyaw);

  // --- Observation (section VI.A) --------------------------------------------------------------
  // One frame's classified points, in the floor frame of the camera that saw them (as
  // perception::FloorExtractor::classify gives them). grid_from_floor takes that frame to the
  // robot-centred, world-aligned frame (see grid_from_camera_floor). Per cell: at least
  // min_points obstacle or hole points, at least min_obstacle_fraction of the cell's points, make
  // one hit update, else at least min_points floor
  // points one miss update; either sets the cell's time to frame_number. Overhead points,
  // points beyond max_range from the camera's foot point (the floor frame's origin) and points
  // outside the grid are left out. Allocates nothing. Throws std::invalid_argument for
  // frame_number 0 (reserved: never seen) or a non-finite grid_from_floor.
  void update(std::span<const perception::FloorPoint> points,
              const Eigen::Isometry2d& grid_from_floor, std::uint32_t frame_number);
  // One hit (obstacle) or miss update of one cell from evidence other than points: the loop's
  // "looked at it and never saw floor there" (a texture-poor surface). Grid coordinates must lie
  // in 0 .. n-1 (std::invalid_argument otherwise, and for frame_number 0).
  void add_evidence(int ix, int iy, bool obstacle, std::uint32_t frame_number);
  // grid_from_floor of a camera whose foot point lies at `foot_in_robot_frame` (metres, robot
  // frame: x forward, y left) and whose view direction is turned by `camera_yaw` from the
  // robot's heading (the head's pan): the rotation is orientation() + camera_yaw.
  Eigen::Isometry2d grid_from_camera_floor(const Eigen::Vector2d& foot_in_robot_frame,
                                           double camera_yaw) const;

  // --- Cells -----------------------------------------------------------------------------------
  int cells_per_side() const { return n_; }
  int centre_cell() const { return n_ / 2; }
  double cell_size() const { return settings_.cell; }
  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < n_ && iy < n_; }
  // Grid coordinates must lie in 0 .. n-1 (std::invalid_argument otherwise).
  float probability(int ix, int iy) const;
  float log_odds(int ix, int iy) const;
  std::uint32_t last_update(int ix, int iy) const;  // 0: never seen
  bool known(int ix, int iy) const { return last_update(ix, iy) != 0; }

  // The cell holding a point given relative to the robot (world-aligned metres); may lie
  // outside the grid.
  Eigen::Vector2i world_to_cell(const Eigen::Vector2d& relative_to_robot) const;
  // A cell's centre relative to the robot (world-aligned metres).
  Eigen::Vector2d cell_centre(int ix, int iy) const;

  // --- Robot -----------------------------------------------------------------------------------
  Eigen::Vector2d position_in_cell() const { return position_in_cell_; }  // (Bx, By)
  double orientation() const { return orientation_; }  // alpha, radians in (-pi, pi]

  // --- Snapshot --------------------------------------------------------------------------------
  // The dense map (width = height = n, x along the grid's x): probability per cell, kUnknown
  // where never seen; origin is cell (0, 0)'s corner relative to the robot.
  GridMap snapshot() const;
  // Every cell's last update in the snapshot's layout (index ix + iy * n).
  std::vector<std::uint32_t> last_updates() const;

  // --- Storage (for tests of the torus) --------------------------------------------------------
  const float* storage() const { return log_odds_.data(); }  // log-odds, n * n
  std::size_t storage_index(int ix, int iy) const;
  Eigen::Vector2i offset() const { return offset_; }  // (ox, oy) in 0 .. n-1

  const OccupancyGridSettings& settings() const { return settings_; }

 private:
  struct CellCounts {
    std::uint32_t obstacle = 0;  // obstacle and hole points this frame
    std::uint32_t floor = 0;
  };
  std::size_t storage_index_unchecked(int ix, int iy) const {
    const int sx = ix + offset_.x();
    const int sy = iy + offset_.y();
    return static_cast<std::size_t>(sx >= n_ ? sx - n_ : sx) +
           static_cast<std::size_t>(sy >= n_ ? sy - n_ : sy) * static_cast<std::size_t>(n_);
  }
  void check_cell(int ix, int iy) const;
  void reset_columns(int first, int count);  // grid columns first .. first+count-1, all rows
  void reset_rows(int first, int count);

  OccupancyGridSettings settings_;
  int n_;
  float hit_log_odds_;
  float miss_log_odds_;
  float min_log_odds_;
  float max_log_odds_;

  std::vector<float> log_odds_;         // storage order (the torus)
  std::vector<std::uint32_t> updated_;  // storage order: frame of the last update, 0 never
  Eigen::Vector2i offset_ = Eigen::Vector2i::Zero();
  Eigen::Vector2d position_in_cell_;
  double orientation_ = 0.0;

  // update's scratch, kept between frames: counts per grid cell (all zero between calls) and
  // the cells that got any point this frame.
  std::vector<CellCounts> counts_;
  std::vector<std::uint32_t> touched_;
};

}  // namespace stereowalk::mapping
