// SPDX-License-Identifier: Apache-2.0
// A dense 2D grid of obstacle probabilities: what the planner plans on, what the map files hold
// (ROS map_server PGM + YAML, MovingAI .map) and what the egocentric occupancy grid hands out as
// a snapshot. Cell (x, y) is at index x + y * width; x grows along the map's x axis, y along its
// y axis (metres: origin + (x + 0.5, y + 0.5) * resolution is the cell's centre).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace stereowalk::mapping {

// A cell nothing is known about (never observed).
inline constexpr float kUnknown = -1.0f;

struct GridMap {
  int width = 0;
  int height = 0;
  double resolution = 0.04;                          // metres per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // metres: the corner of cell (0, 0)
  std::vector<float> occupancy;                      // per cell: 0 (free) .. 1, or kUnknown

  GridMap() = default;
  GridMap(int w, int h, double res, float fill = kUnknown)
      : width(w), height(h), resolution(res),
        occupancy(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  }
  float at(int x, int y) const { return occupancy[index(x, y)]; }
  float& at(int x, int y) { return occupancy[index(x, y)]; }
  bool unknown(int x, int y) const { return at(x, y) < 0.0f; }

  Eigen::Vector2d centre_of(int x, int y) const {
    return origin + resolution * Eigen::Vector2d(x + 0.5, y + 0.5);
  }
  // The cell holding a point in metres (may lie outside the grid).
  Eigen::Vector2i cell_of(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d c = (p - origin) / resolution;
    return {static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y()))};
  }
};

}  // namespace stereowalk::mapping
