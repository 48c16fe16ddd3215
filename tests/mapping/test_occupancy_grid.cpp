// SPDX-License-Identifier: Apache-2.0
// The egocentric occupancy grid: initial state, the Bayesian update and its clamp, the rules of
// an observation (minimum points, range, classes), eqs. (1)/(2), the torus storage, and a
// randomized walk against a brute-force world-frame grid.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "../common/test_seed.hpp"
#include "stereowalk/mapping/occupancy_grid.hpp"

namespace {

namespace mapping = stereowalk::mapping;
namespace perception = stereowalk::perception;
using perception::FloorPoint;
using perception::PointClass;

float log_odds(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

// `count` points of a class around the centre of grid cell (ix, iy), as a camera standing on
// the robot and looking along the world's x axis sees them (grid_from_floor = identity).
void add_points(const mapping::OccupancyGrid& grid, int ix, int iy, int count, PointClass c,
                std::vector<FloorPoint>& points) {
  const Eigen::Vector2d centre = grid.cell_centre(ix, iy);
  for (int k = 0; k < count; ++k) {
    const double jitter = 0.2 * grid.cell_size() * (k % 3 - 1);
    points.push_back({Eigen::Vector3f(static_cast<float>(centre.x() + jitter),
                                      static_cast<float>(centre.y() - jitter), 0.1f),
                      c});
  }
}

std::vector<FloorPoint> cell_points(const mapping::OccupancyGrid& grid, int ix, int iy, int count,
                                    PointClass c) {
  std::vector<FloorPoint> points;
  add_points(grid, ix, iy, count, c, points);
  return points;
}

const Eigen::Isometry2d kIdentity = Eigen::Isometry2d::Identity();

TEST(OccupancyGrid, InitialState) {
  const mapping::OccupancyGrid grid;
  ASSERT_EQ(grid.cells_per_side(), 100);
  EXPECT_EQ(grid.centre_cell(), 50);
  EXPECT_DOUBLE_EQ(grid.cell_size(), 0.04);
  EXPECT_EQ(grid.position_in_cell(), Eigen::Vector2d(0.02, 0.02));
  EXPECT_EQ(grid.orientation(), 0.0);
  EXPECT_EQ(grid.offset(), Eigen::Vector2i::Zero());
  for (int iy = 0; iy < 100; ++iy)
    for (int ix = 0; ix < 100; ++ix) {
      ASSERT_EQ(grid.probability(ix, iy), 0.5f);
      ASSERT_EQ(grid.last_update(ix, iy), 0u);
    }
  const mapping::GridMap map = grid.snapshot();
  EXPECT_EQ(map.width, 100);
  EXPECT_EQ(map.height, 100);
  EXPECT_DOUBLE_EQ(map.resolution, 0.04);
  EXPECT_NEAR(map.origin.x(), -2.02, 1e-12);
  EXPECT_NEAR(map.origin.y(), -2.02, 1e-12);
  for (const float v : map.occupancy) ASSERT_EQ(v, mapping::kUnknown);
  for (const std::uint32_t t : grid.last_updates()) ASSERT_EQ(t, 0u);
  // The robot is in the centre cell; the snapshot's cells agree with the grid's.
  EXPECT_EQ(grid.world_to_cell(Eigen::Vector2d::Zero()), Eigen::Vector2i(50, 50));
  EXPECT_TRUE(map.centre_of(17, 83).isApprox(grid.cell_centre(17, 83)));
  EXPECT_EQ(grid.world_to_cell(grid.cell_centre(17, 83)), Eigen::Vector2i(17, 83));
  EXPECT_EQ(map.cell_of(Eigen::Vector2d::Zero()), Eigen::Vector2i(50, 50));
}

TEST(OccupancyGrid, OddSizeHasATrueCentre) {
  const mapping::OccupancyGrid grid({.size = 0.2, .cell = 0.04});
  EXPECT_EQ(grid.cells_per_side(), 5);
  EXPECT_EQ(grid.centre_cell(), 2);
  EXPECT_TRUE(grid.snapshot().origin.isApprox(Eigen::Vector2d(-0.1, -0.1)));
}

TEST(OccupancyGrid, RefusesBadSettingsNamingThem) {
  const auto message = [](mapping::OccupancyGridSettings s) -> std::string {
    try {
      mapping::OccupancyGrid grid(s);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({.cell = 0.0}).find("cell"), std::string::npos);
  EXPECT_NE(message({.size = -1.0}).find("size"), std::string::npos);
  EXPECT_NE(message({.hit_probability = 0.4}).find("hit_probability"), std::string::npos);
  EXPECT_NE(message({.miss_probability = 0.6}).find("miss_probability"), std::string::npos);
  EXPECT_NE(message({.max_probability = 1.0}).find("max_probability"), std::string::npos);
  EXPECT_NE(message({.max_range = 0.0}).find("max_range"), std::string::npos);
  EXPECT_NE(message({.min_points = 0}).find("min_points"), std::string::npos);
  EXPECT_NE(message({.min_obstacle_fraction = 1.5}).find("min_obstacle_fraction"), std::string::npos);
  mapping::OccupancyGrid grid;
  EXPECT_THROW(grid.update({}, kIdentity, 0), std::invalid_argument);
  EXPECT_THROW(grid.move(std::nan(""), 0, 0), std::invalid_argument);
  EXPECT_THROW((void)grid.probability(100, 0), std::invalid_argument);
  EXPECT_THROW((void)grid.last_update(0, -1), std::invalid_argument);
}

TEST(OccupancyGrid, BayesUpdateClampsAndChangesItsMind) {
  mapping::OccupancyGrid grid;
  const auto obstacle = cell_points(grid, 60, 45, 3, PointClass::kObstacle);
  const auto floor = cell_points(grid, 60, 45, 3, PointClass::kFloor);
  std::uint32_t frame = 1;
  grid.update(obstacle, kIdentity, frame);
  EXPECT_NEAR(grid.probability(60, 45), 0.7, 1e-6);
  EXPECT_EQ(grid.last_update(60, 45), 1u);
  EXPECT_EQ(grid.last_update(61, 45), 0u);  // neighbours untouched
  grid.update(obstacle, kIdentity, ++frame);
  EXPECT_NEAR(grid.probability(60, 45), 0.7 * 0.7 / (0.7 * 0.7 + 0.3 * 0.3), 1e-6);
  for (int k = 0; k < 20; ++k) grid.update(obstacle, kIdentity, ++frame);
  EXPECT_NEAR(grid.probability(60, 45), 0.97, 1e-6);  // clamped
  EXPECT_FLOAT_EQ(grid.log_odds(60, 45), log_odds(0.97));
  // From the clamp, 8 misses of log-odds -0.405 leave it above 0.5, the 9th turns it.
  for (int k = 0; k < 8; ++k) grid.update(floor, kIdentity, ++frame);
  EXPECT_GT(grid.probability(60, 45), 0.5f);
  grid.update(floor, kIdentity, ++frame);
  EXPECT_LT(grid.probability(60, 45), 0.5f);
  EXPECT_EQ(grid.last_update(60, 45), frame);
  for (int k = 0; k < 30; ++k) grid.update(floor, kIdentity, ++frame);
  EXPECT_NEAR(grid.probability(60, 45), 0.12, 1e-6);  // clamped below
  grid.update(obstacle, kIdentity, ++frame);
  EXPECT_NEAR(grid.log_odds(60, 45), log_odds(0.12) + log_odds(0.7), 1e-6);
  // The snapshot reports the probability of seen cells only.
  const mapping::GridMap map = grid.snapshot();
  EXPECT_NEAR(map.at(60, 45), grid.probability(60, 45), 1e-7);
  EXPECT_TRUE(map.unknown(61, 45));
  EXPECT_EQ(grid.last_updates()[60 + 45 * 100], frame);
}

TEST(OccupancyGrid, CountsPointsPerCellPerFrame) {
  mapping::OccupancyGrid grid;
  std::vector<FloorPoint> points;
  add_points(grid, 55, 50, 1, PointClass::kObstacle, points);  // one stray point: nothing
  add_points(grid, 56, 50, 2, PointClass::kObstacle, points);  // two: a hit
  add_points(grid, 57, 50, 1, PointClass::kObstacle, points);  // obstacle evidence too weak,
  add_points(grid, 57, 50, 2, PointClass::kFloor, points);     // floor evidence enough: a miss
  add_points(grid, 58, 50, 2, PointClass::kHole, points);      // holes count as obstacles
  add_points(grid, 58, 50, 7, PointClass::kFloor, points);     // ... over floor points (2 of 9
                                                                // are more than a fifth)
  add_points(grid, 59, 50, 9, PointClass::kOverhead, points);  // overhead: ignored
  add_points(grid, 60, 50, 1, PointClass::kFloor, points);     // one floor point: nothing
  add_points(grid, 61, 50, 1, PointClass::kObstacle, points);  // one of each: nothing
  add_points(grid, 61, 50, 1, PointClass::kHole, points);      // ... but obstacle + hole: hit
  grid.update(points, kIdentity, 7);
  EXPECT_EQ(grid.last_update(55, 50), 0u);
  EXPECT_NEAR(grid.probability(56, 50), 0.7, 1e-6);
  EXPECT_NEAR(grid.probability(57, 50), 0.4, 1e-6);
  EXPECT_NEAR(grid.probability(58, 50), 0.7, 1e-6);
  EXPECT_EQ(grid.last_update(59, 50), 0u);
  EXPECT_EQ(grid.last_update(60, 50), 0u);
  EXPECT_NEAR(grid.probability(61, 50), 0.7, 1e-6);
  EXPECT_EQ(grid.last_update(56, 50), 7u);
  // The counts start over each frame: a single point per frame never adds up.
  for (std::uint32_t f = 8; f < 12; ++f)
    grid.update(cell_points(grid, 55, 50, 1, PointClass::kObstacle), kIdentity, f);
  EXPECT_EQ(grid.last_update(55, 50), 0u);

  mapping::OccupancyGrid strict({.min_points = 5});
  strict.update(cell_points(strict, 56, 50, 4, PointClass::kObstacle), kIdentity, 1);
  EXPECT_EQ(strict.last_update(56, 50), 0u);
  strict.update(cell_points(strict, 56, 50, 5, PointClass::kObstacle), kIdentity, 2);
  EXPECT_EQ(strict.last_update(56, 50), 2u);
}

TEST(OccupancyGrid, RangeIsFromTheCameraFootPoint) {
  mapping::OccupancyGrid grid({.max_range = 1.0});
  const auto floor_point = [](double x, double y) {
    return std::vector<FloorPoint>(3, FloorPoint{Eigen::Vector3f(static_cast<float>(x),
                                                                 static_cast<float>(y), 0.2f),
                                                 PointClass::kObstacle});
  };
  // (Positions off the cells' borders, so that float points fall in the cells expected.)
  grid.update(floor_point(0.91, 0.11), kIdentity, 1);
  grid.update(floor_point(1.11, 0.11), kIdentity, 2);
  const Eigen::Vector2i in = grid.world_to_cell({0.91, 0.11});
  const Eigen::Vector2i out = grid.world_to_cell({1.11, 0.11});
  EXPECT_EQ(grid.last_update(in.x(), in.y()), 1u);
  EXPECT_EQ(grid.last_update(out.x(), out.y()), 0u);
  // A camera 0.5 m ahead of the robot, turned left by 90 degrees: floor (0.89, 0.01) is grid
  // (0.49, 0.89) and within range; floor (1.11, 0.01) is not.
  Eigen::Isometry2d grid_from_floor = Eigen::Isometry2d::Identity();
  grid_from_floor.linear() = Eigen::Rotation2Dd(std::numbers::pi / 2).toRotationMatrix();
  grid_from_floor.translation() = Eigen::Vector2d(0.5, 0.0);
  grid.update(floor_point(0.89, 0.01), grid_from_floor, 3);
  grid.update(floor_point(1.11, 0.01), grid_from_floor, 4);
  const Eigen::Vector2i near = grid.world_to_cell({0.49, 0.89});
  const Eigen::Vector2i far = grid.world_to_cell({0.49, 1.11});
  EXPECT_EQ(grid.last_update(near.x(), near.y()), 3u);
  EXPECT_EQ(grid.last_update(far.x(), far.y()), 0u);
  // Points off the grid (and non-finite ones) are dropped quietly.
  mapping::OccupancyGrid small({.size = 0.4, .cell = 0.04});
  std::vector<FloorPoint> off = floor_point(0.5, 0.0);
  off.push_back({Eigen::Vector3f(std::nanf(""), 0.0f, 0.0f), PointClass::kObstacle});
  small.update(off, kIdentity, 1);
  for (const std::uint32_t t : small.last_updates()) EXPECT_EQ(t, 0u);
}

TEST(OccupancyGrid, GridFromCameraFloor) {
  mapping::OccupancyGrid grid;
  grid.move(0.0, 0.0, 0.5);
  const Eigen::Isometry2d t = grid.grid_from_camera_floor({0.1, 0.0}, 0.2);
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector2d(0.1 * std::cos(0.5), 0.1 * std::sin(0.5))));
  EXPECT_NEAR(Eigen::Rotation2Dd(t.linear()).angle(), 0.7, 1e-12);
}

// Eqs. (1) and (2), by hand.
TEST(OccupancyGrid, CellShiftHandExamples) {
  const double cs = 0.04;
  const auto check = [&](Eigen::Vector2d b, Eigen::Vector2d d, Eigen::Vector2i s,
                         Eigen::Vector2d new_b) {
    const mapping::CellShift r = mapping::cell_shift(b, d, cs);
    EXPECT_EQ(r.shift, s) << "B " << b.transpose() << " d " << d.transpose();
    EXPECT_NEAR(r.position_in_cell.x(), new_b.x(), 1e-12);
    EXPECT_NEAR(r.position_in_cell.y(), new_b.y(), 1e-12);
  };
  check({0.01, 0.03}, {0.005, 0.005}, {0, 0}, {0.015, 0.035});  // stays in the cell
  // The printed eq. (2) would give B = d - CS*S = (0.005, 0.005) here: B is kept.
  check({0.03, 0.03}, {0.005, 0.005}, {0, 0}, {0.035, 0.035});
  check({0.01, 0.03}, {0.05, -0.10}, {1, -2}, {0.02, 0.01});  // (0.06, -0.07)
  check({0.02, 0.02}, {-0.145, 0.015}, {-4, 0}, {0.035, 0.035});  // (-0.125, 0.035)
  check({0.02, 0.02}, {-0.03, 0.99}, {-1, 25}, {0.03, 0.01});  // (-0.01, 1.01)
  check({0.0, 0.0}, {-0.001, 0.0}, {-1, 0}, {0.039, 0.0});
  // Rounding at a boundary still leaves the position in [0, CS).
  for (const double tiny : {-1e-18, -1e-17, 1e-18}) {
    const mapping::CellShift r = mapping::cell_shift({0.0, 0.0}, {tiny, tiny}, cs);
    EXPECT_GE(r.position_in_cell.minCoeff(), 0.0);
    EXPECT_LT(r.position_in_cell.maxCoeff(), cs);
    EXPECT_NEAR(r.shift.x() * cs + r.position_in_cell.x(), tiny, 1e-15);
  }
  EXPECT_THROW(mapping::cell_shift({0, 0}, {0, 0}, 0.0), std::invalid_argument);
}

TEST(OccupancyGrid, MoveKeepsOrientationAndPositionApart) {
  mapping::OccupancyGrid grid;
  EXPECT_EQ(grid.move(0.01, -0.005, 0.0), Eigen::Vector2i(0, 0));
  EXPECT_TRUE(grid.position_in_cell().isApprox(Eigen::Vector2d(0.03, 0.015)));
  EXPECT_EQ(grid.offset(), Eigen::Vector2i(0, 0));
  EXPECT_EQ(grid.move(0.0, 0.0, 3.0), Eigen::Vector2i(0, 0));
  grid.move(0.0, 0.0, 3.0);
  EXPECT_NEAR(grid.orientation(), 6.0 - 2 * std::numbers::pi, 1e-12);
  // Heading +y: a forward step of 0.11 m from By = 0.02 crosses 3 cells up (0.13 m).
  mapping::OccupancyGrid turned;
  turned.move(0.0, 0.0, std::numbers::pi / 2);
  EXPECT_EQ(turned.move_robot({0.11, 0.0}, 0.0), Eigen::Vector2i(0, 3));
  EXPECT_TRUE(turned.position_in_cell().isApprox(Eigen::Vector2d(0.02, 0.01)));
  EXPECT_EQ(turned.offset(), Eigen::Vector2i(0, 3));
  // Backwards, across the array's end: the offset wraps.
  EXPECT_EQ(turned.move_robot({-0.2, 0.0}, 0.0), Eigen::Vector2i(0, -5));
  EXPECT_EQ(turned.offset(), Eigen::Vector2i(0, 98));
}

// Fills every cell with obstacle evidence at frame 5.
void fill(mapping::OccupancyGrid& grid) {
  std::vector<FloorPoint> points;
  const int n = grid.cells_per_side();
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) add_points(grid, ix, iy, 2, PointClass::kObstacle, points);
  grid.update(points, kIdentity, 5);
}

TEST(OccupancyGrid, ShiftMovesNoDataAndResetsEnteringBorders) {
  mapping::OccupancyGrid grid({.max_range = 10.0});
  fill(grid);
  // Give a few cells distinct values to follow.
  grid.update(cell_points(grid, 40, 60, 2, PointClass::kObstacle), kIdentity, 6);
  grid.update(cell_points(grid, 70, 20, 2, PointClass::kFloor), kIdentity, 6);
  const int n = grid.cells_per_side();
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) ASSERT_TRUE(grid.known(ix, iy));

  const float* const storage = grid.storage();
  const std::size_t followed = grid.storage_index(40, 60);
  const float followed_value = storage[followed];
  const mapping::GridMap before = grid.snapshot();

  // +3 cells in x, -2 in y (B = 0.02: 0.02 + 0.1 = 0.12 -> 3, 0.02 - 0.07 = -0.05 -> -2).
  ASSERT_EQ(grid.move(0.1, -0.07, 0.3), Eigen::Vector2i(3, -2));
  EXPECT_EQ(grid.storage(), storage);  // the same array
  EXPECT_EQ(grid.storage()[followed], followed_value);  // the value did not move ...
  EXPECT_EQ(grid.storage_index(37, 62), followed);     // ... its grid coordinates did
  EXPECT_FLOAT_EQ(grid.probability(37, 62), before.at(40, 60));
  EXPECT_FLOAT_EQ(grid.probability(67, 22), before.at(70, 20));

  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const bool entered = ix >= n - 3 || iy < 2;
      if (entered) {
        ASSERT_FALSE(grid.known(ix, iy)) << ix << ", " << iy;
        ASSERT_EQ(grid.probability(ix, iy), 0.5f);
      } else {
        ASSERT_EQ(grid.last_update(ix, iy), 5u + (ix == 37 && iy == 62) + (ix == 67 && iy == 22));
        ASSERT_EQ(grid.probability(ix, iy), before.at(ix + 3, iy - 2)) << ix << ", " << iy;
      }
    }
  // A jump beyond the grid forgets everything.
  fill(grid);
  EXPECT_LE(grid.move(-5.0, 0.0, 0.0).x(), -125);
  for (const std::uint32_t t : grid.last_updates()) ASSERT_EQ(t, 0u);
  for (int i = 0; i < n * n; ++i) ASSERT_EQ(grid.storage()[i], 0.0f);
}

// A random walk through a world of fixed points, observed after every step, against a grid
// kept in world cells by brute force (same cell size, cells forgotten once outside the window).
TEST(OccupancyGrid, RandomWalkMatchesBruteForceWorldGrid) {
  const std::uint64_t seed = stereowalk::test::test_seed(20240611);
  std::mt19937_64 rng(seed);
  const mapping::OccupancyGridSettings settings;
  mapping::OccupancyGrid grid(settings);
  const double cs = settings.cell;
  const int n = grid.cells_per_side();
  const int c = grid.centre_cell();

  // The world: points clustered around random cell centres, jittered well inside their cell.
  struct WorldPoint {
    Eigen::Vector2d position;
    PointClass point_class;
  };
  std::vector<WorldPoint> world;
  std::uniform_int_distribution<int> cell_index(-120, 120);
  std::uniform_int_distribution<int> how_many(0, 3);
  std::uniform_real_distribution<double> jitter(-0.3 * cs, 0.3 * cs);
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Vector2d centre = cs * Eigen::Vector2d(cell_index(rng) + 0.5, cell_index(rng) + 0.5);
    const int obstacles = how_many(rng);
    const int floors = how_many(rng);
    for (int i = 0; i < obstacles + floors + 1; ++i) {
      const PointClass pc = i < obstacles ? (i % 3 == 2 ? PointClass::kHole : PointClass::kObstacle)
                            : i < obstacles + floors ? PointClass::kFloor
                                                     : PointClass::kOverhead;
      world.push_back({centre + Eigen::Vector2d(jitter(rng), jitter(rng)), pc});
    }
  }

  // The robot starts at B = (cs/2, cs/2) in world cell (0, 0): world cell boundaries are the
  // multiples of cs.
  Eigen::Vector2d robot(0.5 * cs, 0.5 * cs);
  double alpha = 0.0;
  struct BruteCell {
    float log_odds = 0.0f;
    std::uint32_t time = 0;
  };
  std::map<std::pair<long, long>, BruteCell> brute;
  const float hit = log_odds(settings.hit_probability), miss = log_odds(settings.miss_probability);
  const float lo = log_odds(settings.min_probability), hi = log_odds(settings.max_probability);
  const float range2 = static_cast<float>(settings.max_range * settings.max_range);

  std::uniform_real_distribution<double> forward(-0.04, 0.16), sideways(-0.08, 0.08),
      turn(-0.6, 0.6);
  std::vector<FloorPoint> observed;
  int obstacle_cells_checked = 0;
  int cells_shifted = 0;
  for (std::uint32_t frame = 1; frame <= 300; ++frame) {
    if (frame > 1) {
      const Eigen::Vector2d step(forward(rng), sideways(rng));
      const double dyaw = turn(rng);
      cells_shifted += grid.move_robot(step, dyaw).cwiseAbs().sum();
      robot += Eigen::Rotation2Dd(alpha) * step;
      alpha += dyaw;
    }
    const long kx = static_cast<long>(std::floor(robot.x() / cs));
    const long ky = static_cast<long>(std::floor(robot.y() / cs));
    ASSERT_NEAR(grid.position_in_cell().x(), robot.x() - cs * static_cast<double>(kx), 1e-9);
    ASSERT_NEAR(grid.position_in_cell().y(), robot.y() - cs * static_cast<double>(ky), 1e-9);
    const auto in_window = [&](long wx, long wy) {
      return wx - kx + c >= 0 && wx - kx + c < n && wy - ky + c >= 0 && wy - ky + c < n;
    };
    std::erase_if(brute, [&](const auto& e) { return !in_window(e.first.first, e.first.second); });

    // Observe: the world in the robot's frame (camera at the robot, looking along its heading).
    observed.clear();
    std::map<std::pair<long, long>, std::pair<int, int>> counts;  // obstacle, floor
    const Eigen::Rotation2Dd robot_from_world(-alpha);
    for (const WorldPoint& w : world) {
      const Eigen::Vector2d r = robot_from_world * (w.position - robot);
      const FloorPoint p{Eigen::Vector3f(static_cast<float>(r.x()), static_cast<float>(r.y()), 0.1f),
                         w.point_class};
      observed.push_back(p);
      const float x = p.position.x(), y = p.position.y();
      if (p.point_class == PointClass::kOverhead || !(x * x + y * y <= range2)) continue;
      const std::pair<long, long> cell{static_cast<long>(std::floor(w.position.x() / cs)),
                                       static_cast<long>(std::floor(w.position.y() / cs))};
      if (!in_window(cell.first, cell.second)) continue;
      auto& count = counts[cell];
      (p.point_class == PointClass::kFloor ? count.second : count.first) += 1;
    }
    for (const auto& [cell, count] : counts) {
      float delta = 0.0f;
      if (count.first >= settings.min_points &&
          count.first >= settings.min_obstacle_fraction * (count.first + count.second))
        delta = hit;
      else if (count.second >= settings.min_points)
        delta = miss;
      if (delta == 0.0f) continue;
      BruteCell& b = brute[cell];
      b.log_odds = std::clamp(b.log_odds + delta, lo, hi);
      b.time = frame;
    }
    grid.update(observed, Eigen::Isometry2d(Eigen::Rotation2Dd(alpha)), frame);

    // Every cell against the brute force.
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix) {
        const auto it = brute.find({kx + ix - c, ky + iy - c});
        const BruteCell expected = it == brute.end() ? BruteCell{} : it->second;
        ASSERT_EQ(grid.last_update(ix, iy), expected.time)
            << "frame " << frame << " cell " << ix << ", " << iy << " (seed " << seed << ")";
        ASSERT_EQ(grid.log_odds(ix, iy), expected.log_odds)
            << "frame " << frame << " cell " << ix << ", " << iy << " (seed " << seed << ")";
        if (expected.log_odds > 0.0f) ++obstacle_cells_checked;
      }
  }
  std::cout << obstacle_cells_checked << " obstacle cells checked, " << cells_shifted
            << " cells shifted, robot ends at " << robot.transpose() << "\n";
  EXPECT_GT(obstacle_cells_checked, 10000);
  EXPECT_GT(cells_shifted, 300);  // the window moved through the world
}

}  // namespace

// A stray obstacle point or two among a cell's many floor points is no hit (but a miss); a
// third of them is.
TEST(OccupancyGrid, AFewStrayObstaclePointsAmongFloorAreNoHit) {
  mapping::OccupancyGrid grid;  // min_points 2, min_obstacle_fraction 0.2
  std::vector<FloorPoint> points = cell_points(grid, 56, 50, 2, PointClass::kObstacle);
  add_points(grid, 56, 50, 28, PointClass::kFloor, points);
  add_points(grid, 57, 50, 4, PointClass::kObstacle, points);
  add_points(grid, 57, 50, 8, PointClass::kFloor, points);
  grid.update(points, kIdentity, 3);
  EXPECT_NEAR(grid.probability(56, 50), 0.4, 1e-6);
  EXPECT_NEAR(grid.probability(57, 50), 0.7, 1e-6);
  mapping::OccupancyGrid any({.min_obstacle_fraction = 0.0});
  any.update(points, kIdentity, 3);
  EXPECT_NEAR(any.probability(56, 50), 0.7, 1e-6);
}

TEST(OccupancyGrid, EvidenceWithoutPointsIsOneUpdate) {
  mapping::OccupancyGrid grid;
  grid.add_evidence(10, 20, true, 4);
  EXPECT_NEAR(grid.probability(10, 20), 0.7, 1e-6);
  EXPECT_EQ(grid.last_update(10, 20), 4u);
  grid.add_evidence(10, 20, false, 5);
  EXPECT_NEAR(grid.probability(10, 20), 0.7 * 0.4 / (0.7 * 0.4 + 0.3 * 0.6), 1e-6);
  EXPECT_THROW(grid.add_evidence(100, 20, true, 6), std::invalid_argument);
  EXPECT_THROW(grid.add_evidence(10, 20, true, 0), std::invalid_argument);
}
