// SPDX-License-Identifier: Apache-2.0
// Worlds for the closed navigation loop: the scene, where the robot starts and where it goes.
// Files are OpenCV FileStorage YAML (configs/worlds/*.yaml: see robodex.yaml for every key);
// "random" worlds are generated from a seed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/mapping/grid_map.hpp"
#include "stereowalk/scene/world.hpp"

namespace stereowalk::nav {

struct NavWorld {
  std::string name;
  scene::World world;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  // metres, world x, y
  double start_yaw = 0.0;                           // radians
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  double goal_radius = 0.12;  // metres: the goal is reached within this
};

// A world file. Throws io::IoError naming the file and the key for a missing or bad value.
NavWorld read_nav_world(const std::filesystem::path& path);

// Cluttered boxes between a start and a goal 2.5-3.5 m apart, from the seed; the goal may be
// walled in (check with a planner on the true world when that matters).
NavWorld random_nav_world(std::uint64_t seed);

// "random" (with the seed), a built-in name (a file configs/worlds/NAME.yaml under `config_dir`)
// or a path to a file.
NavWorld load_nav_world(const std::string& name_or_path, std::uint64_t seed,
                        const std::filesystem::path& config_dir);

// The true world from above on a grid of `cell` metres around start, goal and `around` (occupancy
// 1 inside a box's footprint, 0 elsewhere): for pictures and the true shortest path.
mapping::GridMap true_world_map(const NavWorld& world, double cell,
                                const std::vector<Eigen::Vector2d>& around = {},
                                double inflate = 0.0);

// The distance on the floor from p to the nearest box's footprint (0 inside one), metres: the
// true world's clearance, for collisions and the metrics.
double clearance(const scene::World& world, const Eigen::Vector2d& p);

}  // namespace stereowalk::nav
