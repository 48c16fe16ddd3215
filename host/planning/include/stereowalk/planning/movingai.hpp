// SPDX-License-Identifier: Apache-2.0
// The MovingAI grid benchmark's files (movingai.com/benchmarks; N. Sturtevant, IEEE TCIAIG 2012):
// `.map` (type octile; '.', 'G', 'S' passable, '@', 'O', 'T', 'W' blocked) and `.scen` (one
// start/goal query a line with its optimal 8-connected length, no corner cutting).
// Coordinates are (x = column, y = row), (0, 0) the map's first character.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/mapping/grid_map.hpp"

namespace stereowalk::planning {

// As a GridMap of resolution 1 (lengths in cells): occupancy 0 passable, 1 blocked; map row r
// is grid row y = r. Throws io::IoError naming the file and the problem.
mapping::GridMap read_movingai_map(const std::filesystem::path& path);

struct ScenarioProblem {
  int bucket = 0;
  std::string map;  // as written (a label: resolve by its file name)
  int map_width = 0, map_height = 0;
  Eigen::Vector2i start = Eigen::Vector2i::Zero();
  Eigen::Vector2i goal = Eigen::Vector2i::Zero();
  double optimal_length = 0.0;
  // One unit in the last digit the file prints (e.g. 0.01 for "1022.93"): some sets give about
  // 6 significant digits, not always correctly rounded (234.7645 is printed 234.764).
  double printed_precision = 0.0;
  // The benchmark lists 0 for a start and goal that are not connected.
  bool solvable() const { return optimal_length > 0 || start == goal; }
};

// Throws io::IoError naming the file and the line for a malformed scenario.
std::vector<ScenarioProblem> read_movingai_scen(const std::filesystem::path& path);

}  // namespace stereowalk::planning
