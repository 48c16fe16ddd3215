// SPDX-License-Identifier: Apache-2.0
// planning::Planner against the MovingAI benchmark's optimal lengths and a brute-force Dijkstra
// on maps it has never seen; the potential field's margin and the shortcuts' rule; goals off
// the grid, unreachable and blocked goals; head motion.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/io/io_error.hpp"
#include "stereowalk/planning/head_motion.hpp"
#include "stereowalk/planning/movingai.hpp"
#include "stereowalk/planning/planner.hpp"

namespace {

namespace fs = std::filesystem;
namespace mapping = stereowalk::mapping;
namespace planning = stereowalk::planning;
using stereowalk::test::test_seed;

const fs::path kData = fs::path(STEREOWALK_TEST_DATA) / "movingai";

planning::PlannerSettings shortest_paths() {
  planning::PlannerSettings s;
  s.use_potential = false;
  s.alpha = 1.0;
  s.keep_margin = false;
  s.shortcuts = false;
  return s;
}

// Dijkstra, 8-connected, no corner cutting: the reference length from start to every cell.
std::vector<double> dijkstra(const mapping::GridMap& map, const std::vector<std::uint8_t>& blocked,
                             const Eigen::Vector2i& start) {
  std::vector<double> dist(map.occupancy.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[map.index(start.x(), start.y())] = 0;
  open.push({0.0, static_cast<int>(map.index(start.x(), start.y()))});
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(c)]) continue;
    const int x = c % map.width, y = c / map.width;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !map.contains(x + dx, y + dy)) continue;
        if (blocked[map.index(x + dx, y + dy)]) continue;
        if (dx != 0 && dy != 0 &&
            (blocked[map.index(x + dx, y)] || blocked[map.index(x, y + dy)]))
          continue;
        const double nd = d + ((dx != 0 && dy != 0) ? std::numbers::sqrt2 : 1.0);
        const std::size_t k = map.index(x + dx, y + dy);
        if (nd < dist[k]) {
          dist[k] = nd;
          open.push({nd, static_cast<int>(k)});
        }
      }
  }
  return dist;
}

// Every problem of each MovingAI scenario file is planned at its listed optimal length (within
// 1e-4, or the precision the file prints the length with when that is coarser).
// AcrosstheCape (768 x 768, 2940 problems) takes 50 s: ctest runs every 7th of its problems;
// `stereowalk plan --map tests/data/movingai/AcrosstheCape.map --scen ... --no-potential` runs
// them all and prints the figures.
class MovingAi : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(MovingAi, EveryProblemAtItsOptimalLength) {
  const auto [map_name, scen_name] = GetParam();
  const std::size_t stride = std::string(map_name) == "AcrosstheCape.map" ? 7 : 1;
  const mapping::GridMap map = planning::read_movingai_map(kData / map_name);
  const auto problems = planning::read_movingai_scen(kData / scen_name);
  ASSERT_FALSE(problems.empty());
  planning::Planner planner(shortest_paths());
  std::size_t expanded = 0;
  int wrong = 0;
  for (std::size_t i = 0; i < problems.size(); i += stride) {
    const auto& p = problems[i];
    ASSERT_EQ(p.map_width, map.width);
    ASSERT_EQ(p.map_height, map.height);
    const planning::PlanResult r = planner.plan(map, p.start, p.goal);
    expanded += r.expanded;
    const double tolerance = std::max(1e-4, p.printed_precision);
    const bool right = p.solvable() ? r.status == planning::PlanStatus::kFound &&
                                          std::abs(r.length - p.optimal_length) <= tolerance
                                    : r.status == planning::PlanStatus::kUnreachable;
    if (!right) {
      if (++wrong <= 5)
        ADD_FAILURE() << scen_name << ": (" << p.start.transpose() << ") -> ("
                      << p.goal.transpose() << "): " << planning::plan_status_name(r.status)
                      << " length " << r.length << ", optimal " << p.optimal_length;
    }
    // The path is connected, legal and as long as it says.
    double length = 0;
    for (std::size_t k = 1; k < r.cells.size(); ++k) {
      const Eigen::Vector2i d = r.cells[k] - r.cells[k - 1];
      ASSERT_LE(d.cwiseAbs().maxCoeff(), 1);
      ASSERT_EQ(map.at(r.cells[k].x(), r.cells[k].y()), 0.0f);
      if (d.x() != 0 && d.y() != 0) {
        ASSERT_EQ(map.at(r.cells[k - 1].x() + d.x(), r.cells[k - 1].y()), 0.0f);
        ASSERT_EQ(map.at(r.cells[k - 1].x(), r.cells[k - 1].y() + d.y()), 0.0f);
      }
      length += (d.x() != 0 && d.y() != 0) ? std::numbers::sqrt2 : 1.0;
    }
    EXPECT_NEAR(length, r.length, 1e-9);
  }
  const std::size_t planned = (problems.size() + stride - 1) / stride;
  EXPECT_EQ(wrong, 0) << "of " << planned << " problems";
  std::printf("%s: %zu of %zu problems, %zu nodes expanded\n", scen_name, planned,
              problems.size(), expanded);
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, MovingAi,
    ::testing::Values(std::pair{"arena.map", "arena.map.scen"},
                      std::pair{"den312d.map", "den312d.map.scen"},
                      std::pair{"rmtst01.map", "rmtst01.map.scen"},
                      std::pair{"random-32-32-10.map", "random-32-32-10-even-1.scen"},
                      std::pair{"random-32-32-10.map", "random-32-32-10-random-1.scen"},
                      std::pair{"maze-32-32-4.map", "maze-32-32-4-even-1.scen"},
                      std::pair{"AcrosstheCape.map", "AcrosstheCape.map.scen"}),
    [](const auto& param_info) {
      std::string name = param_info.param.second;
      name = name.substr(0, name.find(".scen"));
      std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
      return name;
    });

mapping::GridMap random_map(std::mt19937_64& rng, int w, int h, double density) {
  mapping::GridMap map(w, h, 1.0, 0.0f);
  std::bernoulli_distribution wall(density);
  for (float& c : map.occupancy) c = wall(rng) ? 1.0f : 0.0f;
  return map;
}

// Maps the planner has never seen: random obstacles, every reachable goal at Dijkstra's length.
TEST(Planner, OptimalOnRandomMapsAgainstDijkstra) {
  std::mt19937_64 rng(test_seed(42));
  planning::Planner planner(shortest_paths());
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 10 + static_cast<int>(rng() % 60), h = 10 + static_cast<int>(rng() % 60);
    mapping::GridMap map = random_map(rng, w, h, 0.1 + 0.3 * (trial % 4) / 3.0);
    const Eigen::Vector2i start(static_cast<int>(rng() % w), static_cast<int>(rng() % h));
    map.at(start.x(), start.y()) = 0.0f;
    const auto blocked = planning::blocked_cells(map, shortest_paths());
    const auto dist = dijkstra(map, blocked, start);
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector2i goal(static_cast<int>(rng() % w), static_cast<int>(rng() % h));
      const auto r = planner.plan(map, start, goal);
      const double truth = dist[map.index(goal.x(), goal.y())];
      if (std::isfinite(truth)) {
        ASSERT_EQ(r.status, planning::PlanStatus::kFound) << trial << "/" << k;
        ASSERT_NEAR(r.length, truth, 1e-4) << trial << "/" << k;
      } else {
        ASSERT_NE(r.status, planning::PlanStatus::kFound) << trial << "/" << k;
      }
    }
  }
}

// An enclosed goal: a clear status and the partial path to the reachable cell nearest to it.
TEST(Planner, UnreachableGoalGivesTheBestPartialPath) {
  mapping::GridMap map(30, 20, 1.0, 0.0f);
  for (int y = 5; y <= 15; ++y)
    for (int x = 18; x <= 26; ++x)
      if (y == 5 || y == 15 || x == 18 || x == 26) map.at(x, y) = 1.0f;
  planning::Planner planner(shortest_paths());
  const auto r = planner.plan(map, {2, 10}, {22, 10});
  EXPECT_EQ(r.status, planning::PlanStatus::kUnreachable);
  ASSERT_FALSE(r.cells.empty());
  EXPECT_EQ(r.cells.front(), Eigen::Vector2i(2, 10));
  EXPECT_EQ(r.end, Eigen::Vector2i(17, 10));  // just outside the wall, facing the goal

  map.at(22, 10) = 1.0f;
  EXPECT_EQ(planner.plan(map, {2, 10}, {22, 10}).status, planning::PlanStatus::kGoalBlocked);
  EXPECT_EQ(planner.plan(map, {22, 10}, {2, 10}).status, planning::PlanStatus::kStartBlocked);
  EXPECT_EQ(planner.plan(map, {-1, 10}, {2, 10}).status, planning::PlanStatus::kStartBlocked);
}

// A goal off the grid is approached through the border cell from which the straight rest is
// shortest.
TEST(Planner, GoalOutsideTheGridThroughItsBorder) {
  mapping::GridMap map(50, 50, 0.04, 0.0f);
  planning::Planner planner(shortest_paths());
  const auto r = planner.plan(map, {25, 25}, {120, 30});
  EXPECT_EQ(r.status, planning::PlanStatus::kFound);
  EXPECT_TRUE(r.goal_outside);
  EXPECT_EQ(r.end.x(), 49);
  EXPECT_NEAR(r.end.y(), 26, 1);  // on the line toward the goal
  // A wall along most of the right border: the path goes around its end.
  for (int y = 0; y < 45; ++y) map.at(47, y) = 1.0f;
  const auto around = planner.plan(map, {25, 25}, {120, 30});
  EXPECT_EQ(around.status, planning::PlanStatus::kFound);
  EXPECT_GE(around.end.y(), 45);
  // All of the border blocked: unreachable, with a partial path.
  for (int i = 0; i < 50; ++i) map.at(49, i) = map.at(0, i) = map.at(i, 0) = map.at(i, 49) = 1.0f;
  EXPECT_EQ(planner.plan(map, {25, 25}, {120, 30}).status, planning::PlanStatus::kUnreachable);
}

// The straight rest toward a goal off the grid never runs back across the grid: a wall between
// the robot and the goal's side makes it unreachable, not "found" through another border.
TEST(Planner, AnOutsideGoalIsLeftTowardOnItsOwnSide) {
  mapping::GridMap map(20, 20, 1.0, 0.0f);
  for (int y = 0; y < 20; ++y) map.at(1, y) = 1.0f;
  planning::Planner planner(shortest_paths());
  EXPECT_EQ(planner.plan(map, {10, 10}, {-10, 10}).status, planning::PlanStatus::kUnreachable);
  const auto r = planner.plan(map, {10, 10}, {30, -5});  // off two sides: either one will do
  EXPECT_EQ(r.status, planning::PlanStatus::kFound);
  EXPECT_TRUE(r.end.x() == 19 || r.end.y() == 0) << r.end.transpose();
}

// Garbage in the map or the settings never makes a NaN cost or a path through it.
TEST(Planner, NanCellsAreUnknownAndHugeSettingsRefused) {
  mapping::GridMap map(10, 1, 1.0, 0.0f);
  map.at(5, 0) = std::numeric_limits<float>::quiet_NaN();
  planning::PlannerSettings s = shortest_paths();
  s.unknown = planning::UnknownCells::kBlocked;
  EXPECT_NE(planning::Planner(s).plan(map, {0, 0}, {9, 0}).status, planning::PlanStatus::kFound);
  s.unknown = planning::UnknownCells::kCost;
  s.use_potential = true;
  const auto r = planning::Planner(s).plan(map, {0, 0}, {9, 0});
  EXPECT_EQ(r.status, planning::PlanStatus::kFound);
  EXPECT_TRUE(std::isfinite(r.cost));
  s.potential_gain = 1e39;
  EXPECT_THROW(planning::Planner{s}, std::invalid_argument);
  planning::Planner ok;
  std::vector<float> negative(map.occupancy.size(), -1.0f);
  EXPECT_THROW(ok.plan(map, negative, {0, 0}, {9, 0}), std::invalid_argument);
}

double clearance(const mapping::GridMap& map, const Eigen::Vector2i& c) {
  double best = std::numeric_limits<double>::infinity();
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x)
      if (map.at(x, y) >= 0.65f) best = std::min(best, std::hypot(x - c.x(), y - c.y()));
  return best * map.resolution;
}

// Whether a path may use cell c when it keeps `keep` from obstacles: far enough, or within
// `keep` of the start (goal) and no closer to an obstacle than the start (goal) is (the way out
// of the spot the robot stands in).
bool allowed(const mapping::GridMap& map, const Eigen::Vector2i& c, double keep,
             const Eigen::Vector2i& start, const Eigen::Vector2i& goal) {
  const double own = clearance(map, c);
  if (own >= keep - 1e-9) return true;
  for (const Eigen::Vector2i& end : {start, goal})
    if (map.resolution * (c - end).cast<double>().norm() <= keep + 1e-9 &&
        own >= clearance(map, end) - 1e-6)
      return true;
  return false;
}

// With the potential on, paths keep d0 from obstacle cells wherever the free space allows it;
// where it does not (a narrow door), the path still comes, and says so. With a robot radius, no
// path comes closer than that (but a start inside it may leave).
void check_margins(double robot_radius, int boxes, std::uint64_t seed) {
  std::mt19937_64 rng(test_seed(seed));
  planning::PlannerSettings s;  // defaults: potential on, d0 = 0.2 m, keep_margin
  s.robot_radius = robot_radius;
  planning::Planner planner(s);
  int with_margin = 0, inside_margin = 0;
  for (int trial = 0; trial < 30; ++trial) {
    mapping::GridMap map(60, 60, 0.04, 0.1f);
    // Random boxes of obstacles.
    for (int b = 0; b < boxes; ++b) {
      const int x0 = static_cast<int>(rng() % 55), y0 = static_cast<int>(rng() % 55);
      const int bw = 1 + static_cast<int>(rng() % 8), bh = 1 + static_cast<int>(rng() % 8);
      for (int y = y0; y < std::min(60, y0 + bh); ++y)
        for (int x = x0; x < std::min(60, x0 + bw); ++x) map.at(x, y) = 0.95f;
    }
    const Eigen::Vector2i start(2, static_cast<int>(rng() % 60)),
        goal(57, static_cast<int>(rng() % 60));
    map.at(start.x(), start.y()) = map.at(goal.x(), goal.y()) = 0.1f;
    const auto r = planner.plan(map, start, goal);
    // The cells of a map that keep `keep`, as obstacles for a plain search.
    const auto strict = [&](double keep) {
      mapping::GridMap m = map;
      for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 60; ++x)
          if (!allowed(map, {x, y}, keep, start, goal)) m.at(x, y) = 1.0f;
      return m;
    };
    planning::Planner plain(shortest_paths());
    if (r.status == planning::PlanStatus::kFound) {
      ++with_margin;
      for (std::size_t i = 1; i + 1 < r.cells.size(); ++i)
        ASSERT_TRUE(allowed(map, r.cells[i], s.d0, start, goal))
            << "trial " << trial << " cell " << r.cells[i].transpose() << " clearance "
            << clearance(map, r.cells[i]);
    } else if (r.status == planning::PlanStatus::kFoundInsideMargin) {
      ++inside_margin;
      for (std::size_t i = 1; i + 1 < r.cells.size(); ++i)
        ASSERT_TRUE(allowed(map, r.cells[i], robot_radius, start, goal))
            << "trial " << trial << " cell " << r.cells[i].transpose();
      // Then no path keeps the margin: the margin-free cells do not connect start and goal.
      EXPECT_NE(plain.plan(strict(s.d0), start, goal).status, planning::PlanStatus::kFound)
          << "trial " << trial;
    } else {
      // No path keeps even the robot's radius.
      EXPECT_NE(plain.plan(strict(robot_radius), start, goal).status,
                planning::PlanStatus::kFound)
          << "trial " << trial << " " << planning::plan_status_name(r.status);
    }
  }
  EXPECT_GT(with_margin, 5);
  std::cout << "robot radius " << robot_radius << ": " << with_margin << " keep the margin, "
            << inside_margin << " inside it\n";
}

TEST(Planner, PotentialKeepsTheMarginWhereThereIsRoom) { check_margins(0.0, 6, 7); }
TEST(Planner, NeverWithinTheRobotRadius) { check_margins(0.12, 16, 8); }

// A robot standing closer to a wall than its radius walks away from it, never closer.
TEST(Planner, StartInsideTheRadiusLeavesWithoutComingCloser) {
  mapping::GridMap map(40, 40, 0.04, 0.1f);
  for (int y = 0; y < 40; ++y) map.at(10, y) = 0.95f;  // a wall along x = 10
  planning::PlannerSettings s;
  s.robot_radius = 0.12;  // 3 cells
  planning::Planner planner(s);
  const Eigen::Vector2i start(12, 5), goal(30, 35);  // 2 cells from the wall
  const auto r = planner.plan(map, start, goal);
  ASSERT_EQ(r.status, planning::PlanStatus::kFound) << planning::plan_status_name(r.status);
  for (const auto& c : r.cells) EXPECT_GE(c.x(), 12) << c.transpose();
  // Its first move takes it away from the wall, not along it.
  ASSERT_GE(r.cells.size(), 2u);
  EXPECT_EQ(r.cells[1].x(), 13);
  // A start on the obstacle itself cannot leave.
  EXPECT_EQ(planner.plan(map, {10, 5}, goal).status, planning::PlanStatus::kStartBlocked);
}

// Shortcuts never cross a blocked cell or a cell of higher potential than the stretch of path
// they replace, and never lengthen the path.
TEST(Planner, ShortcutsNeverCutThroughHigherPotential) {
  std::mt19937_64 rng(test_seed(9));
  planning::PlannerSettings s;
  planning::Planner planner(s);
  for (int trial = 0; trial < 30; ++trial) {
    mapping::GridMap map(50, 50, 0.04, 0.0f);
    std::uniform_real_distribution<float> p(0.0f, 1.0f);
    for (float& c : map.occupancy) c = p(rng) < 0.08f ? 0.9f : 0.15f * p(rng);
    map.at(1, 1) = map.at(48, 48) = 0.0f;
    const auto potential = planning::potential_field(map, s);
    const auto blocked = planning::blocked_cells(map, s);
    const auto r = planner.plan(map, potential, {1, 1}, {48, 48});
    if (r.cells.size() < 2) continue;
    EXPECT_LE(r.waypoint_length, r.length + 1e-9);
    std::size_t at = 0;  // index in r.cells of the current waypoint
    for (std::size_t w = 1; w < r.waypoints.size(); ++w) {
      std::size_t next = at;
      while (r.cells[next] != r.waypoints[w]) ++next;
      float replaced = 0;
      for (std::size_t k = at; k <= next; ++k)
        replaced = std::max(replaced, potential[map.index(r.cells[k].x(), r.cells[k].y())]);
      for (const auto& c : planning::cells_on_segment(r.waypoints[w - 1], r.waypoints[w])) {
        ASSERT_FALSE(blocked[map.index(c.x(), c.y())]) << "trial " << trial;
        ASSERT_LE(potential[map.index(c.x(), c.y())], replaced) << "trial " << trial;
      }
      at = next;
    }
  }
}

// A wall piece across the straight way from start to goal, one cell longer below the line than
// above: the way above is a little shorter. Committed to a way below (planned while the top was
// closed), the planner keeps it; once that way is blocked it takes the other.
TEST(Planner, CommitmentKeepsTheLastWayUntilItIsBlocked) {
  const planning::PlannerSettings s;
  planning::Planner planner(s);
  mapping::GridMap map(50, 31, 0.04, 0.0f);
  const Eigen::Vector2i start(5, 15), goal(44, 15);
  for (int y = 10; y <= 19; ++y) map.at(24, y) = map.at(25, y) = 1.0f;
  const auto lowest = [](const planning::PlanResult& r) {
    int y = 1000;
    for (const auto& c : r.cells) y = std::min(y, c.y());
    return y;
  };
  const auto plan_with = [&](const mapping::GridMap& m, const std::vector<Eigen::Vector2i>& path,
                             double cost) {
    auto potential = planning::potential_field(m, s);
    planning::commit_to_path(m, path, 0.08, cost, potential);
    return planner.plan(m, potential, start, goal);
  };
  const planning::PlanResult free_choice = plan_with(map, {}, 0.3);
  ASSERT_EQ(free_choice.status, planning::PlanStatus::kFound);
  EXPECT_GE(lowest(free_choice), 15) << "the way above is the shorter";

  mapping::GridMap top_closed = map;
  for (int y = 19; y < 31; ++y) top_closed.at(24, y) = top_closed.at(25, y) = 1.0f;
  const planning::PlanResult below = plan_with(top_closed, {}, 0.0);
  ASSERT_EQ(below.status, planning::PlanStatus::kFound);
  ASSERT_LT(lowest(below), 10);

  const planning::PlanResult kept = plan_with(map, below.cells, 0.3);
  ASSERT_EQ(kept.status, planning::PlanStatus::kFound);
  EXPECT_LT(lowest(kept), 10) << "committed to the way below";
  EXPECT_GE(lowest(plan_with(map, below.cells, 0.0)), 15) << "no commitment at cost 0";

  mapping::GridMap bottom_closed = map;
  for (int y = 0; y <= 10; ++y) bottom_closed.at(24, y) = bottom_closed.at(25, y) = 1.0f;
  const planning::PlanResult changed = plan_with(bottom_closed, below.cells, 0.3);
  ASSERT_EQ(changed.status, planning::PlanStatus::kFound);
  EXPECT_GE(lowest(changed), 15) << "the committed way is blocked: the other";

  // Cells of the path off the map mark their neighbours inside it; bad arguments are refused.
  std::vector<float> potential(map.occupancy.size(), 0.0f);
  planning::commit_to_path(map, {{-1, 3}}, 0.08, 1.0, potential);
  EXPECT_EQ(potential[map.index(0, 3)], 0.0f);
  EXPECT_EQ(potential[map.index(3, 3)], 1.0f);
  EXPECT_THROW(planning::commit_to_path(map, {}, -0.1, 1.0, potential), std::invalid_argument);
  EXPECT_THROW(planning::commit_to_path(map, {}, 0.1, std::nan(""), potential),
               std::invalid_argument);
  std::vector<float> short_field(3, 0.0f);
  EXPECT_THROW(planning::commit_to_path(map, {}, 0.1, 1.0, short_field), std::invalid_argument);
}

TEST(Planner, PotentialFieldFollowsEquationsThreeAndFour) {
  mapping::GridMap map(21, 21, 0.04, 0.0f);
  map.at(10, 10) = 0.6f;  // below the obstacle threshold: its own probability counts
  planning::PlannerSettings s;
  s.d0 = 0.12;  // 3 cells
  s.potential_radius = 0.4;
  const auto u = planning::potential_field(map, s);
  EXPECT_FLOAT_EQ(u[map.index(10, 10)], 0.6f);
  EXPECT_FLOAT_EQ(u[map.index(13, 10)], 0.6f);                    // d = d0
  EXPECT_NEAR(u[map.index(16, 10)], 0.6 * 0.12 / 0.24, 1e-6);     // d = 2 d0
  EXPECT_NEAR(u[map.index(16, 16)], 0.6 * 0.12 / (0.04 * std::hypot(6, 6)), 1e-6);
  EXPECT_FLOAT_EQ(u[map.index(20, 20)], 0.0f);                    // beyond the radius
  map.at(10, 10) = 0.9f;  // a blocked cell counts as certain
  EXPECT_FLOAT_EQ(planning::potential_field(map, s)[map.index(13, 10)], 1.0f);
}

TEST(Planner, CellsOnSegmentCoverTheSegment) {
  std::mt19937_64 rng(test_seed(3));
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2i a(static_cast<int>(rng() % 40) - 20, static_cast<int>(rng() % 40) - 20);
    const Eigen::Vector2i b(static_cast<int>(rng() % 40) - 20, static_cast<int>(rng() % 40) - 20);
    const auto cells = planning::cells_on_segment(a, b);
    EXPECT_EQ(cells.front(), a);
    EXPECT_EQ(cells.back(), b);
    // Every point sampled densely along the segment lies in a listed cell.
    for (int k = 0; k <= 1000; ++k) {
      const Eigen::Vector2d p = a.cast<double>() + (b - a).cast<double>() * (k / 1000.0);
      const Eigen::Vector2i c(static_cast<int>(std::floor(p.x() + 0.5)),
                              static_cast<int>(std::floor(p.y() + 0.5)));
      EXPECT_NE(std::find(cells.begin(), cells.end(), c), cells.end())
          << a.transpose() << " -> " << b.transpose() << " at " << p.transpose();
    }
  }
}

TEST(Planner, RefusesBadSettingsAndMaps) {
  planning::PlannerSettings s;
  s.d0 = 0;
  EXPECT_THROW(planning::Planner{s}, std::invalid_argument);
  s = {};
  s.obstacle_threshold = 1.5;
  EXPECT_THROW(planning::Planner{s}, std::invalid_argument);
  planning::Planner planner;
  EXPECT_THROW(planner.plan(mapping::GridMap{}, {0, 0}, {1, 1}), std::invalid_argument);
}

TEST(MovingAiFiles, RefusesBrokenFiles) {
  const fs::path dir = fs::temp_directory_path() / "stereowalk_movingai";
  fs::create_directories(dir);
  const auto refused = [&](const std::string& name, const std::string& text, bool scen,
                           const std::string& expect) {
    std::ofstream(dir / name) << text;
    try {
      if (scen)
        planning::read_movingai_scen(dir / name);
      else
        planning::read_movingai_map(dir / name);
      ADD_FAILURE() << name << " accepted";
    } catch (const stereowalk::io::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  refused("a.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n", false, "row 1");
  refused("b.map", "type octile\nheight 2\nwidth 2\nmap\n..\n.x\n", false, "terrain");
  refused("c.map", "type square\nheight 1\nwidth 1\nmap\n.\n", false, "octile");
  refused("d.map", "type octile\nheight 3\nwidth 1\nmap\n.\n", false, "fewer than 3 rows");
  refused("a.scen", "1 x 1 1 0 0 0 0 0\n", true, "version");
  refused("b.scen", "version 1\n0\tm\t4\t4\t0\t0\t1\n", true, "line 2");
  refused("c.scen", "version 1\n0\tm\t4\t4\t0\t0\t1\t1\tabc\n", true, "bad length");
  fs::remove_all(dir);
}

// ---- Head motion ------------------------------------------------------------------------------

TEST(HeadMotion, LooksAtTheUnknownStretchOfThePath) {
  mapping::GridMap map(100, 100, 0.04, 0.2f);  // all seen
  std::vector<std::uint32_t> seen(map.occupancy.size(), 90);
  // The robot at the centre heading +x; the path goes ahead then bends left.
  std::vector<Eigen::Vector2i> path;
  for (int x = 50; x <= 80; ++x) path.emplace_back(x, 50);
  for (int y = 51; y <= 80; ++y) path.emplace_back(80, y);
  // Unknown cells around (80, 70): 1.2 m ahead, 0.8 m left.
  for (int y = 66; y <= 74; ++y)
    for (int x = 76; x <= 84; ++x) {
      map.at(x, y) = mapping::kUnknown;
      seen[map.index(x, y)] = 0;
    }
  const Eigen::Vector2d robot = map.centre_of(50, 50);
  const auto gaze = planning::choose_gaze(map, seen, 100, robot, 0.0, path);
  EXPECT_EQ(gaze.target.x(), 80);
  EXPECT_NEAR(gaze.target.y(), 70, 3);
  EXPECT_NEAR(gaze.pan, std::atan2(0.8, 1.2), 0.1);
  EXPECT_GT(gaze.tilt, 0.25);
  // Everything freshly seen: little to see, and the gaze stays within the neck's reach.
  std::vector<std::uint32_t> fresh(map.occupancy.size(), 100);
  mapping::GridMap known = map;
  for (float& c : known.occupancy) c = 0.2f;
  const auto calm = planning::choose_gaze(known, fresh, 100, robot, 0.0, path);
  EXPECT_NEAR(calm.score, 0.0, 1e-9);
  // Old cells interest the head as unknown ones do, if less.
  std::vector<std::uint32_t> old = fresh;
  for (int x = 60; x <= 64; ++x) old[map.index(x, 50)] = 1;
  const auto look_old = planning::choose_gaze(known, old, 1000, robot, 0.0, path);
  EXPECT_NEAR(look_old.target.x(), 62, 2);
  EXPECT_NEAR(look_old.pan, 0.0, 0.1);
}

}  // namespace
