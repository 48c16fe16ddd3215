// SPDX-License-Identifier: Apache-2.0
// Path planning on the occupancy grid (paper, section VII): A* over the cells, 8-connected
// without corner cutting, on the potential field of equations (3) and (4) computed from the
// obstacle probabilities, with f = g + alpha * h (equations (5) to (7)); then shortcuts along the
// path for a smooth walking trajectory.
//
//   u(n, n') = d0 P(n') / max(d(n, n'), d0)      U(n) = max over n' within potential_radius
//   g(n) = sum of potential_gain * U over the path's cells + its length L
//   h(n) = straight-line (octile when the goal is a cell of the grid) distance to the goal
//
// Lengths are in cells inside the search and in metres (times the map's resolution) outside.
// With the potential off, alpha = 1 and keep_margin off the search is optimal (the heuristic is
// admissible and consistent). Beyond the paper: cells closer than d0 to a blocked cell are kept out of the
// path when a path exists without them (keep_margin), so the margin is a guarantee, not just a
// cost; cells closer than robot_radius are never on a path (the robot's footprint: the search
// plans for its centre). A start (or goal) already inside such a zone may leave it (reach it)
// through cells no closer to an obstacle than itself: the way out of a corner the robot stands
// in, not a way through the zone.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/mapping/grid_map.hpp"

namespace stereowalk::planning {

// How cells nothing is known about are treated.
enum class UnknownCells : std::uint8_t {
  kFree,     // as free floor (optimistic exploration)
  kCost,     // as occupancy `unknown_occupancy` for the potential, passable
  kBlocked,  // as obstacles
};

struct PlannerSettings {
  double alpha = 1.0;              // weight of the heuristic, equation (5)
  bool use_potential = true;       // equations (3), (4); off: plain shortest paths
  double d0 = 0.2;                 // metres: the safety margin of equation (3)
  double potential_radius = 0.4;   // metres: N(n) of equation (4)
  double potential_gain = 1.0;     // path length (cells) one unit of U costs per cell
  double obstacle_threshold = 0.65;  // occupancy at or above: a blocked cell
  UnknownCells unknown = UnknownCells::kCost;
  double unknown_occupancy = 0.5;  // the occupancy an unknown cell counts as (kCost)
  bool keep_margin = true;         // keep d0 from blocked cells wherever the free space allows
  double robot_radius = 0.0;       // metres: cells closer to a blocked cell are never passed
  bool shortcuts = true;           // smooth the path (see PlanResult::waypoints)

  // A problem with the values, or nullopt.
  std::optional<std::string> check() const;
};

enum class PlanStatus : std::uint8_t {
  kFound,              // a path to the goal keeping the margin (or keep_margin off)
  kFoundInsideMargin,  // a path, but only through cells closer than d0 to an obstacle
  kStartBlocked,       // the start is outside the map or on a blocked cell (not merely within
                       // robot_radius of one: that start may leave)
  kGoalBlocked,        // the goal cell is blocked: the best partial path is given
  kUnreachable,        // no path: the best partial path (ending nearest the goal) is given
};
const char* plan_status_name(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::kUnreachable;
  std::vector<Eigen::Vector2i> cells;      // start .. end, each a neighbour of the last
  std::vector<Eigen::Vector2i> waypoints;  // after shortcuts: straight segments between them
  Eigen::Vector2i end = Eigen::Vector2i::Zero();  // where the path ends (a border cell for a
                                                  // goal outside the grid)
  double length = 0.0;            // metres, of `cells`
  double waypoint_length = 0.0;   // metres, of `waypoints`
  double cost = 0.0;              // g at the end (cells + potential)
  std::size_t expanded = 0;       // nodes taken off the open list
  bool goal_outside = false;      // the goal lay outside the grid: approached through its border
};

// The potential field U of equations (3) and (4), per cell (same layout as the map); blocked
// cells count with P = 1, unknown cells as the settings say.
std::vector<float> potential_field(const mapping::GridMap& map, const PlannerSettings& settings);

// Commitment to a path planned before (beyond the paper): every cell farther than `corridor`
// metres from each of `path` (cells of `map`; those outside it count for their in-map
// neighbours) gets `cost` more potential, so that a new way must be cheaper by that much per
// cell before the plan changes to it. As the robot sees new cells, two ways round an obstacle
// of nearly the same cost would otherwise take turns, and the robot turn back and forth. Costs
// only grow, so a heuristic admissible before stays admissible, and blocked cells stay blocked.
// Throws std::invalid_argument for a potential of another size, a corridor or cost negative or
// not finite.
void commit_to_path(const mapping::GridMap& map, const std::vector<Eigen::Vector2i>& path,
                    double corridor, double cost, std::vector<float>& potential);

// Whether each cell is blocked for the planner (occupancy >= threshold, or unknown with
// UnknownCells::kBlocked).
std::vector<std::uint8_t> blocked_cells(const mapping::GridMap& map,
                                        const PlannerSettings& settings);

// Per cell, metres from its centre to the nearest blocked cell's centre (0 on a blocked cell),
// exact up to `cap`; cells farther than cap hold cap. Cost: the blocked cells next to a free one,
// times (2 cap / resolution + 1)^2.
std::vector<float> clearance_field(const mapping::GridMap& map,
                                   const std::vector<std::uint8_t>& blocked, double cap);

// Holds the search's arrays between plans (one per thread): a plan allocates nothing once the
// map size is known.
class Planner {
 public:
  // Throws std::invalid_argument for settings PlannerSettings::check refuses.
  explicit Planner(PlannerSettings settings = {});

  // From cell to cell. The goal may lie outside the map: the path then ends on the border cell
  // from which the straight remainder to the goal is cheapest. Throws std::invalid_argument for
  // a map without cells or whose occupancy does not match its size.
  PlanResult plan(const mapping::GridMap& map, const Eigen::Vector2i& start,
                  const Eigen::Vector2i& goal);
  // The same with a potential field computed beforehand (potential_field of the same map and
  // settings): the navigation loop computes it once per map update. Throws
  // std::invalid_argument for a field of another size or with values not finite and >= 0.
  PlanResult plan(const mapping::GridMap& map, const std::vector<float>& potential,
                  const Eigen::Vector2i& start, const Eigen::Vector2i& goal);

  const PlannerSettings& settings() const { return settings_; }

 private:
  PlanResult search(const mapping::GridMap& map, const std::vector<float>& potential,
                    const std::vector<std::uint8_t>& blocked, const Eigen::Vector2i& start,
                    const Eigen::Vector2i& goal);
  std::vector<Eigen::Vector2i> shortcut(const mapping::GridMap& map,
                                        const std::vector<float>& potential,
                                        const std::vector<std::uint8_t>& blocked,
                                        const std::vector<Eigen::Vector2i>& cells) const;

  PlannerSettings settings_;
  std::vector<float> g_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint32_t> visit_;  // == epoch_: g_/parent_ valid this plan
  std::vector<std::uint32_t> closed_;
  std::uint32_t epoch_ = 0;
  struct Open {
    std::uint64_t key;  // f, then larger g first
    float g;
    std::int32_t cell;
  };
  std::vector<Open> heap_;
};

// The cells a straight segment between two cell centres passes through (every cell the
// segment's interior touches; corner touches count both cells), start and end included.
std::vector<Eigen::Vector2i> cells_on_segment(const Eigen::Vector2i& a, const Eigen::Vector2i& b);

}  // namespace stereowalk::planning
