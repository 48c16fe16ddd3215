// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_lr_check.sv against stage 5 of the model: for an entry pushed at step t with best
// unit b, the right view's best unit at t - b is the smallest u of the smallest cost that step
// t - b + u gave its unit u (u = 0..63). Random costs (NONE, ties, small spans), random entries,
// steps with random gaps, the 64-step delay, a flush.
#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "Vstereo_lr_check.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/fixed_point.hpp"

namespace {

namespace hls = stereowalk::hls;
using stereowalk::rtl_test::Sim;

constexpr int kUnits = hls::kMaxDisparities;
using Costs = std::array<std::uint32_t, kUnits>;

TEST(RtlLrCheck, RightBestOfEveryEntryMatchesTheDiagonal) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(54);
  std::mt19937_64 rng(seed);
  Sim<Vstereo_lr_check> sim(seed);
  auto& io = sim.io();
  std::vector<Costs> steps;  // costs given at each step
  struct Entry { std::size_t step; int best_u; std::uint16_t tag; };
  std::deque<Entry> pending;
  int mismatches = 0, checked = 0;
  std::uint64_t flush_at = 40000;
  for (std::uint64_t cycle = 0; cycle < 80000; ++cycle) {
    const bool flush = cycle == flush_at;
    const bool step = rng() % 4 != 0;
    Costs c;
    const std::uint32_t span = rng() % 2 ? 3 : 5808;
    for (auto& v : c)
      v = rng() % 5 == 0 ? hls::kCostNone : static_cast<std::uint32_t>(rng() % (span + 1));
    const bool entry = step && rng() % 3 != 0;
    const int best_u = static_cast<int>(rng() % kUnits);
    for (int i = 0; i < (kUnits * hls::kCostBits + 31) / 32; ++i) io.costs_i[i] = 0;
    for (int u = 0; u < kUnits; ++u)
      for (int b = 0; b < hls::kCostBits; ++b) {
        const int bit = u * hls::kCostBits + b;
        io.costs_i[bit / 32] |= ((c[u] >> b) & 1u) << (bit % 32);
      }
    io.step_i = step;
    io.flush_i = flush;
    io.in_valid_i = entry;
    io.in_best_u_i = static_cast<std::uint8_t>(best_u);
    const auto tag = static_cast<std::uint16_t>(rng());
    io.in_data_i = tag;
    if (flush) pending.clear();  // the chain keeps stepping, the delay is emptied
    if (step) {
      steps.push_back(c);
      if (entry && !flush) pending.push_back({steps.size() - 1, best_u, tag});
    }
    sim.clock();
    if (!io.out_valid_o) continue;
    ASSERT_FALSE(pending.empty()) << "an output without an entry, cycle " << cycle;
    const Entry e = pending.front();
    pending.pop_front();
    ASSERT_EQ(steps.size() - 1, e.step + 64) << "the delay is 64 steps";
    ASSERT_EQ(io.out_data_o, e.tag);
    // The diagonal of right pixel e.step - best_u (steps before the first are never asked:
    // pixels that early have no unit there, which the RTL does not know; skip them).
    if (e.step < static_cast<std::size_t>(e.best_u)) continue;
    const std::size_t j = e.step - static_cast<std::size_t>(e.best_u);
    std::uint32_t best = hls::kCostNone + 1;
    int want = 0;
    for (int u = 0; u < kUnits; ++u)
      if (steps[j + u][u] < best) { best = steps[j + u][u]; want = u; }
    ++checked;
    if (static_cast<int>(io.out_right_u_o) != want && ++mismatches <= 5)
      ADD_FAILURE() << "entry at step " << e.step << " best_u " << e.best_u << ": rtl "
                    << int{io.out_right_u_o} << " model " << want;
  }
  EXPECT_GT(checked, 10000);
  EXPECT_EQ(mismatches, 0) << "seed " << seed;
}

}  // namespace
