// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_pixel_finish.sv against hls::finish_pixel, every output bit: random inputs of the
// shapes the minimum search delivers (range edges, short and truncated ranges, ties, no second
// candidate, flat costs, every register value), streamed with random bubbles.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "Vstereo_pixel_finish.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/stereo_model.hpp"

namespace {

namespace hls = stereowalk::hls;
using stereowalk::rtl_test::Sim;

constexpr int kLatency = 4;  // stereo_pixel_finish: four edges

struct Case {
  hls::CostSearch s;
  int last_d = 0;
  int right_d = 0;
  hls::EngineParams p{};
};

std::string describe(const Case& c) {
  std::ostringstream o;
  o << "best " << c.s.best << " minus " << c.s.minus << " plus " << c.s.plus << " second "
    << c.s.second << " best_d " << c.s.best_d << " last_d " << c.last_d << " right_d "
    << c.right_d << " offset " << int{c.p.disp_offset} << " range " << int{c.p.disp_min} << ".."
    << int{c.p.disp_max} << " uniq " << int{c.p.uniqueness} << " lr " << int{c.p.lr_max_diff}
    << " rel_min " << int{c.p.reliability_min};
  return o.str();
}

Case random_case(std::mt19937_64& rng) {
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  Case c;
  c.p.disp_offset = static_cast<std::uint8_t>(uni(0, 3) == 0 ? 0 : uni(0, 63));
  c.p.disp_min = static_cast<std::uint8_t>(uni(0, 61));
  c.p.disp_max = static_cast<std::uint8_t>(uni(c.p.disp_min + 2, 63));
  c.p.uniqueness = static_cast<std::uint8_t>(uni(0, 255));
  c.p.lr_max_diff = static_cast<std::uint8_t>(uni(0, 3) == 0 ? 63 : uni(0, 4));
  c.p.reliability_min = static_cast<std::uint8_t>(uni(0, 1) ? uni(0, 16) : uni(0, 255));
  const int lo = c.p.first_disparity(), hi = c.p.last_disparity();
  c.last_d = uni(0, 2) ? hi : uni(std::max(0, lo - 3), hi);
  const int top = std::max(lo, c.last_d);
  const int r = uni(0, 9);
  c.s.best_d = r == 0 ? lo : r == 1 ? top : uni(lo, top);
  const int scale = uni(0, 1) ? 60 : 5808;
  c.s.best = static_cast<std::uint32_t>(uni(0, scale));
  auto above = [&](std::uint32_t b) {
    const int k = uni(0, 5);
    const auto step = static_cast<std::uint32_t>(uni(0, k == 1 ? 3 : scale));
    return k == 0 ? b : std::min<std::uint32_t>(5808, b + step);
  };
  c.s.minus = c.s.best_d > lo ? above(c.s.best) : hls::kCostNone;
  c.s.plus = c.s.best_d < c.last_d ? above(c.s.best) : hls::kCostNone;
  c.s.second = uni(0, 9) == 0 ? hls::kCostNone : above(c.s.best);
  c.right_d = std::clamp(c.s.best_d + uni(-6, 6), lo, hi);
  return c;
}

TEST(RtlPixelFinish, MatchesModelOnRandomInputs) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(41);
  std::mt19937_64 rng(seed);
  Sim<Vstereo_pixel_finish> sim(seed);
  auto& io = sim.io();
  constexpr int kCases = 300000;
  std::vector<Case> cases;
  cases.reserve(kCases);
  for (int i = 0; i < kCases; ++i) cases.push_back(random_case(rng));
  std::deque<std::pair<std::uint64_t, std::size_t>> issued;
  std::size_t next = 0, checked = 0;
  std::uint64_t cycle = 0;
  int mismatches = 0;
  while (next < cases.size() || !issued.empty()) {
    const bool send = next < cases.size() && rng() % 8 != 0;
    const Case& c = cases[send ? next : rng() % cases.size()];  // garbage: another case
    io.flush_i = 0;
    io.valid_i = send;
    io.user_i = static_cast<std::uint16_t>(send ? next : 0xffff);
    io.best_i = c.s.best;
    io.minus_i = c.s.minus;
    io.plus_i = c.s.plus;
    io.second_i = c.s.second;
    io.best_d_i = static_cast<std::uint8_t>(c.s.best_d);
    io.last_d_i = static_cast<std::uint8_t>(c.last_d);
    io.right_best_d_i = static_cast<std::uint8_t>(c.right_d);
    io.disp_offset_i = c.p.disp_offset;
    io.disp_min_i = c.p.disp_min;
    io.disp_max_i = c.p.disp_max;
    io.uniqueness_i = c.p.uniqueness;
    io.lr_max_diff_i = c.p.lr_max_diff;
    io.reliability_min_i = c.p.reliability_min;
    if (send) issued.emplace_back(cycle, next++);
    sim.clock();
    ++cycle;
    if (!io.valid_o) continue;
    ASSERT_FALSE(issued.empty()) << "valid_o without an input, cycle " << cycle;
    ASSERT_EQ(cycle - issued.front().first, static_cast<std::uint64_t>(kLatency));
    const std::size_t i = issued.front().second;
    issued.pop_front();
    ASSERT_EQ(io.user_o, i & 0xffff);
    const Case& k = cases[i];
    const hls::PixelOut want = hls::finish_pixel(k.s, k.last_d, k.right_d, k.p);
    const hls::PixelOut got{static_cast<std::uint16_t>(io.disparity16_o),
                            static_cast<std::uint8_t>(io.reliability_o),
                            static_cast<std::uint8_t>(io.flags_o)};
    ++checked;
    if (got == want) continue;
    if (++mismatches <= 10)
      ADD_FAILURE() << describe(k) << "\n  rtl " << got.disparity16 << "/" << int{got.reliability}
                    << "/" << int{got.flags} << " model " << want.disparity16 << "/"
                    << int{want.reliability} << "/" << int{want.flags};
  }
  EXPECT_EQ(checked, cases.size());
  EXPECT_EQ(mismatches, 0) << "seed " << seed;
}

}  // namespace
