// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/mapping/scan_match.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stereowalk::mapping {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("ScanMatchSettings: ") + what);
}

bool is_obstacle(perception::PointClass c) {
  return c == perception::PointClass::kObstacle || c == perception::PointClass::kHole;
}

}  // namespace

ScanMatcher::ScanMatcher(ScanMatchSettings settings) : settings_(settings) {
  require(settings_.max_yaw >= 0 && settings_.max_shift >= 0, "max_yaw and max_shift must be >= 0");
  require(settings_.yaw_step > 0 && settings_.shift_step > 0,
          "yaw_step and shift_step must be positive");
  require(settings_.max_range > 0, "max_range must be positive");
  require(settings_.min_points >= 1 && settings_.max_points >= settings_.min_points,
          "min_points must be >= 1 and max_points >= min_points");
  require(settings_.reference_every >= 1, "reference_every must be >= 1");
  require(settings_.min_score >= 0 && settings_.min_gain >= 0 && settings_.floor_weight >= 0,
          "min_score, min_gain and floor_weight must be >= 0");
}

double ScanMatcher::field_sum(const std::vector<Eigen::Vector2d>& cells, double yaw,
                              const Eigen::Vector2d& shift_cells) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  // Cell (ix, iy)'s value stands at its centre (ix + 0.5, iy + 0.5).
  const Eigen::Vector2d offset = robot_cells_ + shift_cells - Eigen::Vector2d::Constant(0.5);
  const int last = n_ - 1;
  double sum = 0.0;
  for (const Eigen::Vector2d& q : cells) {
    const double u = c * q.x() - s * q.y() + offset.x();
    const double v = s * q.x() + c * q.y() + offset.y();
    const double fu = std::floor(u), fv = std::floor(v);
    const int i = static_cast<int>(fu), j = static_cast<int>(fv);
    if (i < 0 || j < 0 || i >= last || j >= last) continue;  // off the grid: scores nothing
    const double au = u - fu, av = v - fv;
    const float* row = field_.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(n_) +
                       static_cast<std::size_t>(i);
    const float* next = row + n_;
    sum += (1 - av) * ((1 - au) * row[0] + au * row[1]) + av * ((1 - au) * next[0] + au * next[1]);
  }
  return sum;
}

double ScanMatcher::score(double yaw, const Eigen::Vector2d& shift_cells) const {
  if (cells_.empty()) return 0.0;
  double sum = field_sum(cells_, yaw, shift_cells);
  if (floor_weight_ > 0) sum -= floor_weight_ * field_sum(floor_cells_, yaw, shift_cells);
  return sum / static_cast<double>(cells_.size());
}

ScanMatch ScanMatcher::match(const OccupancyGrid& grid,
                             std::span<const perception::FloorPoint> points,
                             const Eigen::Isometry2d& grid_from_floor,
                             const Eigen::Vector2d& robot_position) {
  if (!grid_from_floor.matrix().allFinite() || !robot_position.allFinite())
    throw std::invalid_argument(
        "ScanMatcher::match: grid_from_floor and robot_position must be finite");
  ScanMatch result;
  const float range2 = static_cast<float>(settings_.max_range * settings_.max_range);
  const auto in_range = [&](const perception::FloorPoint& p) {
    return p.position.x() * p.position.x() + p.position.y() * p.position.y() <= range2;
  };
  int eligible = 0, floor_eligible = 0;
  for (const perception::FloorPoint& p : points) {
    if (!in_range(p)) continue;  // also drops NaN
    eligible += is_obstacle(p.point_class);
    floor_eligible += p.point_class == perception::PointClass::kFloor;
  }
  if (eligible < settings_.min_points) return result;

  // The points, thinned evenly, in cell units from the robot. The floor points are thinned by
  // the same stride (so that they weigh against the obstacle points as many as they are), or
  // more to stay within 4 * max_points, each then standing for that many more.
  const double inv_cell = 1.0 / grid.cell_size();
  const int every = (eligible + settings_.max_points - 1) / settings_.max_points;
  const int floor_every =
      settings_.floor_weight > 0
          ? std::max(every, (floor_eligible + 4 * settings_.max_points - 1) / (4 * settings_.max_points))
          : 0;
  floor_weight_ = settings_.floor_weight * floor_every / every;
  cells_.clear();
  floor_cells_.clear();
  int k = 0, kf = 0;
  for (const perception::FloorPoint& p : points) {
    if (!in_range(p)) continue;
    const auto in_grid = [&]() -> Eigen::Vector2d {  // (not an expression of a temporary)
      return grid_from_floor * p.position.head<2>().cast<double>() * inv_cell;
    };
    if (is_obstacle(p.point_class)) {
      if (k++ % every == 0) cells_.push_back(in_grid());
    } else if (p.point_class == perception::PointClass::kFloor && floor_every > 0) {
      if (kf++ % floor_every == 0) floor_cells_.push_back(in_grid());
    }
  }
  result.points = static_cast<int>(cells_.size());

  // The field: obstacle evidence only (a free or unknown cell says nothing about where an
  // obstacle point belongs), rebuilt every reference_every calls.
  const Eigen::Vector2d robot_in_grid =
      grid.position_in_cell() * inv_cell + Eigen::Vector2d::Constant(grid.centre_cell());
  if (++calls_since_field_ >= settings_.reference_every || n_ != grid.cells_per_side()) {
    calls_since_field_ = 0;
    n_ = grid.cells_per_side();
    field_.resize(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_));
    field_top_ = 0.0f;
    for (int iy = 0; iy < n_; ++iy)
      for (int ix = 0; ix < n_; ++ix) {
        const float l = grid.known(ix, iy) ? std::max(grid.log_odds(ix, iy), 0.0f) : 0.0f;
        field_[static_cast<std::size_t>(ix) + static_cast<std::size_t>(iy) * n_] = l;
        field_top_ = std::max(field_top_, l);
      }
    field_robot_cells_ = robot_in_grid;
    field_robot_position_ = robot_position;
  }
  const float top = field_top_;
  if (top <= 0.0f) return result;
  robot_cells_ = field_robot_cells_ + (robot_position - field_robot_position_) * inv_cell;

  // Coarse to fine, each a joint search of turn and shift (the two trade against each other: a
  // search of one at a time settles on a wrong turn that makes up for a shift): a coarse grid
  // (3 yaw steps, 2 shift steps) over the whole range, then the fine steps around its best.
  result.uncorrected_score = score(0.0, Eigen::Vector2d::Zero());
  double best = result.uncorrected_score;
  double best_yaw = 0.0;
  Eigen::Vector2d best_shift = Eigen::Vector2d::Zero();  // cells
  const auto search = [&](double yaw_centre, double yaw_step, int yaw_count,
                          const Eigen::Vector2d& shift_centre, double shift_step, int shift_count) {
    for (int a = -yaw_count; a <= yaw_count; ++a) {
      const double yaw = yaw_centre + a * yaw_step;
      if (std::abs(yaw) > settings_.max_yaw + 1e-12) continue;
      for (int by = -shift_count; by <= shift_count; ++by)
        for (int bx = -shift_count; bx <= shift_count; ++bx) {
          const Eigen::Vector2d shift = shift_centre + Eigen::Vector2d(bx, by) * shift_step;
          if (shift.cwiseAbs().maxCoeff() > settings_.max_shift * inv_cell + 1e-12) continue;
          const double sc = score(yaw, shift);
          if (sc > best) best = sc, best_yaw = yaw, best_shift = shift;
        }
    }
  };
  const double coarse_yaw = 3 * settings_.yaw_step;
  const double coarse_shift = 2 * settings_.shift_step * inv_cell;
  search(0.0, coarse_yaw, static_cast<int>(std::floor(settings_.max_yaw / coarse_yaw + 1e-9)),
         Eigen::Vector2d::Zero(), coarse_shift,
         static_cast<int>(std::floor(settings_.max_shift * inv_cell / coarse_shift + 1e-9)));
  const double coarse_best_yaw = best_yaw;
  const Eigen::Vector2d coarse_best_shift = best_shift;
  search(coarse_best_yaw, settings_.yaw_step, 3, coarse_best_shift,
         settings_.shift_step * inv_cell, settings_.max_shift > 0 ? 2 : 0);

  result.score = best;
  result.yaw = best_yaw;
  result.shift = best_shift * grid.cell_size();
  result.accepted = best >= settings_.min_score * top &&
                    best - result.uncorrected_score >= settings_.min_gain * top &&
                    (best_yaw != 0.0 || !best_shift.isZero());
  return result;
}

}  // namespace stereowalk::mapping
