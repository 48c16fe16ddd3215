// SPDX-License-Identifier: Apache-2.0
// Where the head looks while the robot follows a path (paper, section III.B: "we adaptively
// change the head motion of the robot according to the situation present in the occupancy grid
// and the current best path"): at the cells on or near the path ahead that are unknown or have
// not been seen for the longest time, within the camera's useful range and the neck's reach.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/mapping/grid_map.hpp"

namespace stereowalk::planning {

struct HeadMotionSettings {
  double min_range = 0.3;         // metres from the robot: nearer cells are under its feet
  double max_range = 1.8;         // metres: beyond, the floor is too uncertain to map
  double corridor = 0.12;         // metres: cells this close to the path count as on it
  double max_pan = 1.0;           // radians, either side of the robot's heading
  double camera_height = 0.45;    // metres: for the tilt toward a cell on the floor
  double min_tilt = 0.25, max_tilt = 1.1;  // radians, positive looking down
  double stale_frames = 150;      // a cell seen this many frames ago counts as half unknown
};

struct Gaze {
  double pan = 0.0;   // radians, relative to the robot's heading, positive to the left
  double tilt = 0.0;  // radians, positive looking down
  Eigen::Vector2i target = Eigen::Vector2i::Zero();  // the cell looked at
  double score = 0.0;  // how much there was to see (0: everything near the path is fresh)
};

// robot: position (metres, the map's frame) and heading (radians, about the map's z); path:
// cells of the current plan (empty: look ahead along the heading); last_update: per cell, the
// frame number of its last update (0 = never), same layout as the map; now: the current frame.
Gaze choose_gaze(const mapping::GridMap& map, std::span<const std::uint32_t> last_update,
                 std::uint32_t now, const Eigen::Vector2d& robot, double heading,
                 std::span<const Eigen::Vector2i> path, const HeadMotionSettings& settings = {});

}  // namespace stereowalk::planning
