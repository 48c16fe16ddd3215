// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_census.sv (Width 40) against hls::census_code: random images (noise, and few grey
// levels, so that ties between neighbour and centre are common) streamed with random bubbles;
// every code whose 7x7 window lies inside the image is compared.
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "Vstereo_census.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/stereo_model.hpp"

namespace {

namespace hls = stereowalk::hls;
using stereowalk::rtl_test::Sim;

constexpr int kWidth = 40;
constexpr int kLatency = 3;

TEST(RtlCensus, MatchesModelOnRandomImages) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(51);
  std::mt19937_64 rng(seed);
  Sim<Vstereo_census> sim(seed);
  auto& io = sim.io();
  int mismatches = 0, checked = 0;
  for (int frame = 0; frame < 6; ++frame) {
    const int height = 8 + static_cast<int>(rng() % 12);
    const unsigned levels = frame % 2 == 0 ? 256u : 3u;
    stereowalk::Plane<std::uint8_t> img(kWidth, height);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < kWidth; ++x) img.at(x, y) = static_cast<std::uint8_t>(rng() % levels);
    const stereowalk::Plane<hls::CensusCode> want = hls::census_transform(img);
    std::vector<std::pair<std::uint64_t, int>> issued;  // (cycle, pixel)
    std::uint64_t cycle = 0;
    std::size_t done = 0;
    int next = 0;
    while (done < static_cast<std::size_t>(kWidth * height)) {
      const bool send = next < kWidth * height && rng() % 5 != 0;
      io.valid_i = send;
      io.x_i = static_cast<std::uint8_t>(send ? next % kWidth : rng() % kWidth);
      io.pix_i = static_cast<std::uint8_t>(send ? img.at(next % kWidth, next / kWidth) : rng());
      if (send) issued.emplace_back(cycle, next++);
      sim.clock();
      ++cycle;
      // The code of pixel p's window centre (x - 3, y - 3) is on code_o kLatency edges after p.
      while (done < issued.size() && cycle - issued[done].first >= kLatency) {
        if (cycle - issued[done].first == kLatency) {
          const int p = issued[done].second, x = p % kWidth - 3, y = p / kWidth - 3;
          if (x >= 3 && y >= 3 && x < kWidth - 3) {
            ++checked;
            if (io.code_o != want.at(x, y) && ++mismatches <= 5)
              ADD_FAILURE() << "frame " << frame << " centre (" << x << ", " << y << ") rtl "
                            << std::hex << io.code_o << " model " << want.at(x, y) << std::dec;
          }
        }
        ++done;
      }
      if (next == kWidth * height && done < issued.size()) continue;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_EQ(mismatches, 0) << "seed " << seed;
}

}  // namespace
