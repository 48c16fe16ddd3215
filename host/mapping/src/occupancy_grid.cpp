// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/mapping/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace stereowalk::mapping {

namespace {

float log_odds_of(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

float probability_of(float log_odds) { return 1.0f - 1.0f / (1.0f + std::exp(log_odds)); }

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

int positive_mod(long long v, int n) {
  const long long r = v % n;
  return static_cast<int>(r < 0 ? r + n : r);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("OccupancyGridSettings: " + what);
}

int checked_cells_per_side(const OccupancyGridSettings& s) {
  require(std::isfinite(s.size) && s.size > 0, "size must be positive");
  require(std::isfinite(s.cell) && s.cell > 0, "cell must be positive");
  const double n = std::round(s.size / s.cell);
  require(n >= 1, "size / cell must round to at least one cell");
  require(n <= 16384, "size / cell must round to at most 16384 cells");
  return static_cast<int>(n);
}

const OccupancyGridSettings& checked(const OccupancyGridSettings& s) {
  const auto in_open_unit = [](double p) { return p > 0.0 && p < 1.0; };
  require(in_open_unit(s.hit_probability) && s.hit_probability > 0.5,
          "hit_probability must lie in (0.5, 1)");
  require(in_open_unit(s.miss_probability) && s.miss_probability < 0.5,
          "miss_probability must lie in (0, 0.5)");
  require(in_open_unit(s.min_probability) && s.min_probability < 0.5,
          "min_probability must lie in (0, 0.5)");
  require(in_open_unit(s.max_probability) && s.max_probability > 0.5,
          "max_probability must lie in (0.5, 1)");
  require(std::isfinite(s.max_range) && s.max_range > 0, "max_range must be positive");
  require(s.min_points >= 1, "min_points must be at least 1");
  require(s.min_obstacle_fraction >= 0 && s.min_obstacle_fraction <= 1,
          "min_obstacle_fraction must be in [0, 1]");
  return s;
}

}  // namespace

CellShift cell_shift(const Eigen::Vector2d& position_in_cell, const Eigen::Vector2d& displacement,
                     double cell_size) {
  if (!(std::isfinite(cell_size) && cell_size > 0))
    throw std::invalid_argument("cell_shift: cell_size must be positive");
  if (!displacement.allFinite())
    throw std::invalid_argument("cell_shift: displacement must be finite");
  CellShift r;
  for (int k = 0; k < 2; ++k) {
    const double v = position_in_cell[k] + displacement[k];
    double s = std::floor(v / cell_size);  // eq. (1)
    double b = v - cell_size * s;          // eq. (2), with B
    // v / cell_size may round across an integer: bring b back into [0, cell).
    if (b < 0) {
      b += cell_size;
      s -= 1;
    } else if (b >= cell_size) {
      b -= cell_size;
      s += 1;
    }
    if (!(std::fabs(s) < 1e9)) throw std::invalid_argument("cell_shift: displacement too large");
    r.shift[k] = static_cast<int>(s);
    r.position_in_cell[k] = std::clamp(b, 0.0, std::nextafter(cell_size, 0.0));
  }
  return r;
}

OccupancyGrid::OccupancyGrid(OccupancyGridSettings settings)
    : settings_(checked(settings)),
      n_(checked_cells_per_side(settings_)),
      hit_log_odds_(log_odds_of(settings_.hit_probability)),
      miss_log_odds_(log_odds_of(settings_.miss_probability)),
      min_log_odds_(log_odds_of(settings_.min_probability)),
      max_log_odds_(log_odds_of(settings_.max_probability)),
      log_odds_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0.0f),
      updated_(log_odds_.size(), 0u),
      position_in_cell_(Eigen::Vector2d::Constant(0.5 * settings_.cell)),
      counts_(log_odds_.size()) {
  touched_.reserve(log_odds_.size());
}

Eigen::Vector2i OccupancyGrid::move(double dx, double dy, double dalpha) {
  if (!std::isfinite(dx) || !std::isfinite(dy))
    throw std::invalid_argument("OccupancyGrid::move: displacement (dx, dy) must be finite");
  if (!std::isfinite(dalpha))
    throw std::invalid_argument("OccupancyGrid::move: dalpha must be finite");
  const CellShift s = cell_shift(position_in_cell_, {dx, dy}, settings_.cell);
  position_in_cell_ = s.position_in_cell;
  orientation_ = wrap_angle(orientation_ + dalpha);
  const int sx = s.shift.x();
  const int sy = s.shift.y();
  if (sx == 0 && sy == 0) return s.shift;
  // The world cell at grid (ix, iy) is now at (ix - Sx, iy - Sy): keeping its storage index
  // means the offset grows by the shift.
  offset_ = {positive_mod(static_cast<long long>(offset_.x()) + sx, n_),
             positive_mod(static_cast<long long>(offset_.y()) + sy, n_)};
  if (std::abs(sx) >= n_ || std::abs(sy) >= n_) {
    std::fill(log_odds_.begin(), log_odds_.end(), 0.0f);
    std::fill(updated_.begin(), updated_.end(), 0u);
    return s.shift;
  }
  if (sx > 0) reset_columns(n_ - sx, sx);
  if (sx < 0) reset_columns(0, -sx);
  if (sy > 0) reset_rows(n_ - sy, sy);
  if (sy < 0) reset_rows(0, -sy);
  return s.shift;
}

Eigen::Vector2i OccupancyGrid::move_robot(const Eigen::Vector2d& step_in_robot_frame,
                                          double dyaw) {
  if (!step_in_robot_frame.allFinite())
    throw std::invalid_argument("OccupancyGrid::move_robot: step_in_robot_frame must be finite");
  const Eigen::Vector2d d = Eigen::Rotation2Dd(orientation_) * step_in_robot_frame;
  return move(d.x(), d.y(), dyaw);
}

void OccupancyGrid::reset_columns(int first, int count) {
  const std::size_t n = static_cast<std::size_t>(n_);
  for (int c = first; c < first + count; ++c) {
    const std::size_t column = storage_index_unchecked(c, 0) % n;
    for (std::size_t row = 0; row < n; ++row) {
      log_odds_[column + row * n] = 0.0f;
      updated_[column + row * n] = 0u;
    }
  }
}

void OccupancyGrid::reset_rows(int first, int count) {
  const std::size_t n = static_cast<std::size_t>(n_);
  for (int r = first; r < first + count; ++r) {
    const std::size_t row_start = storage_index_unchecked(0, r) / n * n;
    std::fill_n(log_odds_.begin() + static_cast<std::ptrdiff_t>(row_start), n, 0.0f);
    std::fill_n(updated_.begin() + static_cast<std::ptrdiff_t>(row_start), n, 0u);
  }
}

void OccupancyGrid::update(std::span<const perception::FloorPoint> points,
                           const Eigen::Isometry2d& grid_from_floor, std::uint32_t frame_number) {
  if (frame_number == 0)
    throw std::invalid_argument(
        "OccupancyGrid::update: frame_number 0 is reserved for cells never seen");
  if (!grid_from_floor.matrix().allFinite())
    throw std::invalid_argument("OccupancyGrid::update: grid_from_floor must be finite");

  // Cell coordinates of a floor-frame point p: (R p + t + B) / cell + c, folded into one affine
  // map so that a point costs two multiply-adds per axis.
  const double inv_cell = 1.0 / settings_.cell;
  const Eigen::Matrix2d a = grid_from_floor.linear() * inv_cell;
  const Eigen::Vector2d b =
      (grid_from_floor.translation() + position_in_cell_) * inv_cell +
      Eigen::Vector2d::Constant(centre_cell());
  const double a00 = a(0, 0), a01 = a(0, 1), a10 = a(1, 0), a11 = a(1, 1);
  const double b0 = b.x(), b1 = b.y();
  const double n = n_;
  const float range2 = static_cast<float>(settings_.max_range * settings_.max_range);

  for (const perception::FloorPoint& p : points) {
    if (p.point_class == perception::PointClass::kOverhead) continue;
    const float x = p.position.x();
    const float y = p.position.y();
    if (!(x * x + y * y <= range2)) continue;  // also drops NaN
    const double gx = a00 * x + a01 * y + b0;
    const double gy = a10 * x + a11 * y + b1;
    if (!(gx >= 0.0 && gx < n && gy >= 0.0 && gy < n)) continue;
    const std::uint32_t cell = static_cast<std::uint32_t>(gx) +
                               static_cast<std::uint32_t>(gy) * static_cast<std::uint32_t>(n_);
    CellCounts& counts = counts_[cell];
    if (counts.obstacle == 0 && counts.floor == 0) touched_.push_back(cell);
    if (p.point_class == perception::PointClass::kFloor)
      ++counts.floor;
    else
      ++counts.obstacle;
  }

  const std::uint32_t min_points = static_cast<std::uint32_t>(settings_.min_points);
  const double fraction = settings_.min_obstacle_fraction;
  for (const std::uint32_t cell : touched_) {
    CellCounts& counts = counts_[cell];
    float delta = 0.0f;
    if (counts.obstacle >= min_points &&
        counts.obstacle >= fraction * (static_cast<double>(counts.obstacle) + counts.floor))
      delta = hit_log_odds_;
    else if (counts.floor >= min_points)
      delta = miss_log_odds_;
    counts = {};
    if (delta == 0.0f) continue;
    const int ix = static_cast<int>(cell % static_cast<std::uint32_t>(n_));
    const int iy = static_cast<int>(cell / static_cast<std::uint32_t>(n_));
    const std::size_t s = storage_index_unchecked(ix, iy);
    log_odds_[s] = std::clamp(log_odds_[s] + delta, min_log_odds_, max_log_odds_);
    updated_[s] = frame_number;
  }
  touched_.clear();
}

void OccupancyGrid::add_evidence(int ix, int iy, bool obstacle, std::uint32_t frame_number) {
  if (frame_number == 0)
    throw std::invalid_argument(
        "OccupancyGrid::add_evidence: frame_number 0 is reserved for cells never seen");
  if (!contains(ix, iy))
    throw std::invalid_argument("OccupancyGrid::add_evidence: cell outside the grid");
  const std::size_t s = storage_index_unchecked(ix, iy);
  log_odds_[s] = std::clamp(log_odds_[s] + (obstacle ? hit_log_odds_ : miss_log_odds_),
                            min_log_odds_, max_log_odds_);
  updated_[s] = frame_number;
}

Eigen::Isometry2d OccupancyGrid::grid_from_camera_floor(const Eigen::Vector2d& foot_in_robot_frame,
                                                        double camera_yaw) const {
  const Eigen::Rotation2Dd robot(orientation_);
  Eigen::Isometry2d t = Eigen::Isometry2d::Identity();
  t.linear() = Eigen::Rotation2Dd(orientation_ + camera_yaw).toRotationMatrix();
  t.translation() = robot * foot_in_robot_frame;
  return t;
}

void OccupancyGrid::check_cell(int ix, int iy) const {
  if (!contains(ix, iy))
    throw std::invalid_argument("OccupancyGrid: cell (" + std::to_string(ix) + ", " +
                                std::to_string(iy) + ") outside 0.." + std::to_string(n_ - 1));
}

std::size_t OccupancyGrid::storage_index(int ix, int iy) const {
  check_cell(ix, iy);
  return storage_index_unchecked(ix, iy);
}

float OccupancyGrid::probability(int ix, int iy) const {
  return probability_of(log_odds_[storage_index(ix, iy)]);
}

float OccupancyGrid::log_odds(int ix, int iy) const { return log_odds_[storage_index(ix, iy)]; }

std::uint32_t OccupancyGrid::last_update(int ix, int iy) const {
  return updated_[storage_index(ix, iy)];
}

Eigen::Vector2i OccupancyGrid::world_to_cell(const Eigen::Vector2d& relative_to_robot) const {
  const Eigen::Vector2d c = (relative_to_robot + position_in_cell_) / settings_.cell;
  return {static_cast<int>(std::floor(c.x())) + centre_cell(),
          static_cast<int>(std::floor(c.y())) + centre_cell()};
}

Eigen::Vector2d OccupancyGrid::cell_centre(int ix, int iy) const {
  return settings_.cell * Eigen::Vector2d(ix - centre_cell() + 0.5, iy - centre_cell() + 0.5) -
         position_in_cell_;
}

GridMap OccupancyGrid::snapshot() const {
  GridMap map(n_, n_, settings_.cell);
  map.origin = -settings_.cell * Eigen::Vector2d::Constant(centre_cell()) - position_in_cell_;
  for (int iy = 0; iy < n_; ++iy)
    for (int ix = 0; ix < n_; ++ix) {
      const std::size_t s = storage_index_unchecked(ix, iy);
      map.at(ix, iy) = updated_[s] == 0 ? kUnknown : probability_of(log_odds_[s]);
    }
  return map;
}

std::vector<std::uint32_t> OccupancyGrid::last_updates() const {
  std::vector<std::uint32_t> out(updated_.size());
  for (int iy = 0; iy < n_; ++iy)
    for (int ix = 0; ix < n_; ++ix)
      out[static_cast<std::size_t>(ix) + static_cast<std::size_t>(iy) * static_cast<std::size_t>(n_)] =
          updated_[storage_index_unchecked(ix, iy)];
  return out;
}

}  // namespace stereowalk::mapping
