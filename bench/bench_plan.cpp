// SPDX-License-Identifier: Apache-2.0
// One A* plan on the paper's 100 x 100 grid (4 cm cells) with the potential field, the field
// itself, and one plan without it; on a cluttered random map, corner to corner.
// Run: build/release/bench/bench_plan
#include <benchmark/benchmark.h>

#include <random>

#include "stereowalk/mapping/grid_map.hpp"
#include "stereowalk/planning/planner.hpp"

namespace {

namespace mapping = stereowalk::mapping;
namespace planning = stereowalk::planning;

mapping::GridMap room() {
  mapping::GridMap map(100, 100, 0.04, 0.15f);
  std::mt19937_64 rng(3);
  for (int b = 0; b < 14; ++b) {  // boxes of 8-32 cm
    const int x0 = 10 + static_cast<int>(rng() % 80), y0 = 10 + static_cast<int>(rng() % 80);
    const int w = 2 + static_cast<int>(rng() % 7), h = 2 + static_cast<int>(rng() % 7);
    for (int y = y0; y < std::min(100, y0 + h); ++y)
      for (int x = x0; x < std::min(100, x0 + w); ++x) map.at(x, y) = 0.95f;
  }
  for (int i = 0; i < 100; ++i) map.at(i, 70) = i < 60 ? mapping::kUnknown : map.at(i, 70);
  map.at(2, 2) = map.at(97, 97) = 0.1f;
  return map;
}

void BM_PotentialField(benchmark::State& state) {
  const mapping::GridMap map = room();
  const planning::PlannerSettings s;
  for (auto _ : state) benchmark::DoNotOptimize(planning::potential_field(map, s));
}
BENCHMARK(BM_PotentialField)->Unit(benchmark::kMicrosecond);

void BM_PlanWithPotential(benchmark::State& state) {
  const mapping::GridMap map = room();
  planning::Planner planner;
  const auto potential = planning::potential_field(map, planner.settings());
  std::size_t expanded = 0;
  for (auto _ : state) {
    const auto r = planner.plan(map, potential, {2, 2}, {97, 97});
    expanded = r.expanded;
    state.counters["status"] = static_cast<double>(r.status);
    benchmark::DoNotOptimize(r.cells.data());
  }
  state.counters["expanded"] = static_cast<double>(expanded);
}
BENCHMARK(BM_PlanWithPotential)->Unit(benchmark::kMicrosecond);

void BM_PlanShortestPath(benchmark::State& state) {
  const mapping::GridMap map = room();
  planning::PlannerSettings s;
  s.use_potential = false;
  s.keep_margin = false;
  planning::Planner planner(s);
  const std::vector<float> zero(map.occupancy.size(), 0.0f);
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(map, zero, {2, 2}, {97, 97}));
}
BENCHMARK(BM_PlanShortestPath)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
