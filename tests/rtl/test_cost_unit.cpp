// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_cost_unit.sv (Width 40, the build's Window) against the definition of stage 2: the
// window sum of popcount(left code xor right code) over Window x Window, computed directly,
// for every position whose window lies in the frame. The testbench plays the core: random
// codes, the leaving row's codes from Window rows up, the reset and full flags, random bubbles,
// and several frames back to back (the column RAM is never cleared).
#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "Vstereo_cost_unit.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/fixed_point.hpp"

namespace {

namespace hls = stereowalk::hls;
using stereowalk::rtl_test::Sim;

constexpr int kWidth = 40;
constexpr int kWindow = STEREOWALK_TB_WINDOW;
constexpr int kLatency = 2;
constexpr std::uint64_t kMask = (std::uint64_t{1} << hls::kCensusBits) - 1;

void set_code(QData& port, std::uint64_t v) { port = v; }

TEST(RtlCostUnit, MatchesWindowSumsOfHammingDistances) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(53);
  std::mt19937_64 rng(seed);
  Sim<Vstereo_cost_unit> sim(seed);
  auto& io = sim.io();
  int mismatches = 0, checked = 0;
  for (int frame = 0; frame < 4; ++frame) {
    const int height = kWindow + 2 + static_cast<int>(rng() % 8);
    std::vector<std::uint64_t> l(kWidth * height), r(kWidth * height);
    for (std::size_t i = 0; i < l.size(); ++i) {
      l[i] = rng() & kMask;
      // Correlated codes now and then, so that small and large costs both occur.
      r[i] = frame % 2 ? (l[i] ^ (rng() & rng() & rng() & kMask)) : (rng() & kMask);
    }
    auto h = [&](int x, int y) {
      return static_cast<std::uint32_t>(std::popcount(l[y * kWidth + x] ^ r[y * kWidth + x]));
    };
    std::vector<std::pair<std::uint64_t, int>> issued;
    std::size_t done = 0;
    std::uint64_t cycle = 0;
    int next = 0;
    while (done < l.size()) {
      const bool send = next < kWidth * height && rng() % 6 != 0;
      const int p = send ? next : static_cast<int>(rng() % l.size());
      const int x = p % kWidth, y = p / kWidth;
      io.valid_i = send;
      io.x_i = static_cast<std::uint8_t>(x);
      io.col_reset_i = y == 0;
      io.leave_i = y >= kWindow;
      io.box_reset_i = x == 0;
      io.box_full_i = x >= kWindow;
      set_code(io.l_in_i, l[p]);
      set_code(io.r_in_i, r[p]);
      const int q = y >= kWindow ? p - kWindow * kWidth : static_cast<int>(rng() % l.size());
      set_code(io.l_out_i, y >= kWindow ? l[q] : rng() & kMask);
      set_code(io.r_out_i, y >= kWindow ? r[q] : rng() & kMask);
      if (send) issued.emplace_back(cycle, next++);
      sim.clock();
      ++cycle;
      while (done < issued.size() && cycle - issued[done].first >= kLatency) {
        if (cycle - issued[done].first == kLatency) {
          const int pp = issued[done].second, xx = pp % kWidth, yy = pp / kWidth;
          if (xx >= kWindow - 1 && yy >= kWindow - 1) {
            std::uint32_t want = 0;
            for (int j = yy - kWindow + 1; j <= yy; ++j)
              for (int i = xx - kWindow + 1; i <= xx; ++i) want += h(i, j);
            ++checked;
            if (io.cost_o != want && ++mismatches <= 5)
              ADD_FAILURE() << "frame " << frame << " (" << xx << ", " << yy << ") rtl "
                            << io.cost_o << " want " << want;
          }
        }
        ++done;
      }
    }
  }
  EXPECT_GT(checked, 500);
  EXPECT_EQ(mismatches, 0) << "seed " << seed;
}

}  // namespace
