// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_min_search.sv against the model's stage 3 (the scan of compute_disparity_direct):
// random costs with masked units (STEREO_COST_NONE), ties, broad valleys and a single unit,
// streamed with random bubbles; best unit, its cost and neighbours, second candidate, and the
// costs passed on.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "Vstereo_min_search.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/fixed_point.hpp"

namespace {

namespace hls = stereowalk::hls;
using stereowalk::rtl_test::Sim;

constexpr int kUnits = hls::kMaxDisparities;
constexpr int kLatency = 6;  // stereo_min_search Latency
using Costs = std::array<std::uint32_t, kUnits>;

struct Want {
  std::uint32_t best, minus, plus, second;
  int best_u;
};

// Stage 3 over the units whose cost is not NONE (the searched ones form one interval).
Want reference(const Costs& c) {
  Want w{hls::kCostNone, hls::kCostNone, hls::kCostNone, hls::kCostNone, 0};
  for (int u = 0; u < kUnits; ++u)
    if (c[u] < w.best) { w.best = c[u]; w.best_u = u; }
  for (int u = 0; u < kUnits; ++u)
    if (std::abs(u - w.best_u) >= 2) w.second = std::min(w.second, c[u]);
  w.minus = w.best_u > 0 ? c[w.best_u - 1] : hls::kCostNone;
  w.plus = w.best_u + 1 < kUnits ? c[w.best_u + 1] : hls::kCostNone;
  return w;
}

Costs random_costs(std::mt19937_64& rng) {
  Costs c;
  const int lo = static_cast<int>(rng() % kUnits);
  const int hi = std::min(kUnits - 1, lo + static_cast<int>(rng() % kUnits));
  const std::uint32_t span = rng() % 2 ? 4 : 5808;  // small spans: many ties
  for (int u = 0; u < kUnits; ++u)
    c[u] = (u < lo || u > hi) ? hls::kCostNone : static_cast<std::uint32_t>(rng() % (span + 1));
  return c;
}

TEST(RtlMinSearch, MatchesModelOnRandomCosts) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(52);
  std::mt19937_64 rng(seed);
  Sim<Vstereo_min_search> sim(seed);
  auto& io = sim.io();
  constexpr int kCases = 100000;
  std::vector<Costs> cases;
  for (int i = 0; i < kCases; ++i) cases.push_back(random_costs(rng));
  std::deque<std::pair<std::uint64_t, std::size_t>> issued;
  std::size_t next = 0, checked = 0;
  std::uint64_t cycle = 0;
  int mismatches = 0;
  auto word = [](const auto& wide, int u) {  // 13-bit field u of a wide port
    std::uint32_t v = 0;
    for (int b = 0; b < hls::kCostBits; ++b) {
      const int bit = u * hls::kCostBits + b;
      v |= ((wide[bit / 32] >> (bit % 32)) & 1u) << b;
    }
    return v;
  };
  while (next < cases.size() || !issued.empty()) {
    const bool send = next < cases.size() && rng() % 8 != 0;
    const Costs& c = cases[send ? next : rng() % cases.size()];
    for (int i = 0; i < (kUnits * hls::kCostBits + 31) / 32; ++i) io.costs_i[i] = 0;
    for (int u = 0; u < kUnits; ++u)
      for (int b = 0; b < hls::kCostBits; ++b) {
        const int bit = u * hls::kCostBits + b;
        io.costs_i[bit / 32] |= ((c[u] >> b) & 1u) << (bit % 32);
      }
    io.valid_i = send;
    io.flush_i = 0;
    io.user_i = static_cast<std::uint16_t>(send ? next : 0xffff);
    if (send) issued.emplace_back(cycle, next++);
    sim.clock();
    ++cycle;
    if (!io.valid_o) continue;
    ASSERT_FALSE(issued.empty());
    ASSERT_EQ(cycle - issued.front().first, static_cast<std::uint64_t>(kLatency));
    const std::size_t i = issued.front().second;
    issued.pop_front();
    ASSERT_EQ(io.user_o, i & 0xffff);
    const Want w = reference(cases[i]);
    bool ok = io.best_o == w.best && static_cast<int>(io.best_u_o) == w.best_u &&
              io.minus_o == w.minus && io.plus_o == w.plus && io.second_o == w.second;
    for (int u = 0; u < kUnits; ++u) ok = ok && word(io.costs_o, u) == cases[i][u];
    ++checked;
    if (!ok && ++mismatches <= 5)
      ADD_FAILURE() << "case " << i << ": rtl best " << io.best_o << "@" << int{io.best_u_o}
                    << " -/+ " << io.minus_o << "/" << io.plus_o << " second " << io.second_o
                    << "; model " << w.best << "@" << w.best_u << " -/+ " << w.minus << "/"
                    << w.plus << " second " << w.second;
  }
  EXPECT_EQ(checked, cases.size());
  EXPECT_EQ(mismatches, 0) << "seed " << seed;
}

}  // namespace
