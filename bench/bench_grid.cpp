// SPDX-License-Identifier: Apache-2.0
// The egocentric occupancy grid per frame: one update from ~60k classified points (a 352x288
// frame's worth over a 60-degree view, within the 2 m range), one move that shifts the grid by a
// cell in x and y (the torus offset plus the border rows and columns that enter), and a
// snapshot for the planner.
// Run: build/release/bench/bench_grid
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "stereowalk/mapping/occupancy_grid.hpp"

namespace {

namespace mapping = stereowalk::mapping;
namespace perception = stereowalk::perception;

// Points spread over the camera's view on the floor: 60 degrees wide, 0.3 .. 2.2 m (some beyond
// the range), mostly floor, some obstacles and holes, a few overhead.
std::vector<perception::FloorPoint> synthetic_points(std::size_t count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> bearing(-static_cast<float>(std::numbers::pi / 6),
                                                static_cast<float>(std::numbers::pi / 6));
  std::uniform_real_distribution<float> distance(0.3f, 2.2f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<perception::FloorPoint> points(count);
  for (auto& p : points) {
    const float b = bearing(rng), d = distance(rng), u = unit(rng);
    p.position = {d * std::cos(b), d * std::sin(b), 0.0f};
    p.point_class = u < 0.8f   ? perception::PointClass::kFloor
                    : u < 0.95f ? perception::PointClass::kObstacle
                    : u < 0.98f ? perception::PointClass::kHole
                                : perception::PointClass::kOverhead;
  }
  return points;
}

void BM_GridUpdate(benchmark::State& state) {
  const auto points = synthetic_points(static_cast<std::size_t>(state.range(0)));
  mapping::OccupancyGrid grid;
  grid.move(0.0, 0.0, 0.4);
  const Eigen::Isometry2d grid_from_floor = grid.grid_from_camera_floor({0.05, 0.0}, 0.2);
  std::uint32_t frame = 1;
  for (auto _ : state) {
    grid.update(points, grid_from_floor, frame++);
    benchmark::DoNotOptimize(grid.storage());
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_GridUpdate)->Arg(60000)->Unit(benchmark::kMicrosecond);

// One cell forward and sideways, then back: every iteration shifts (and resets a row and a
// column).
void BM_GridMoveWithShift(benchmark::State& state) {
  mapping::OccupancyGrid grid;
  double sign = 1.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(grid.move(sign * 0.04, sign * 0.04, 0.01));
    sign = -sign;
  }
}
BENCHMARK(BM_GridMoveWithShift)->Unit(benchmark::kNanosecond);

void BM_GridSnapshot(benchmark::State& state) {
  mapping::OccupancyGrid grid;
  grid.update(synthetic_points(60000), Eigen::Isometry2d::Identity(), 1);
  grid.move(0.1, -0.07, 0.0);
  for (auto _ : state) {
    const mapping::GridMap map = grid.snapshot();
    benchmark::DoNotOptimize(map.occupancy.data());
  }
}
BENCHMARK(BM_GridSnapshot)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
