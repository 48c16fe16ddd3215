// SPDX-License-Identifier: Apache-2.0
// The stage functions of fixed_point.hpp against brute-force twins written from the definitions
// of hls_cpp/README.md, exhaustively where the input space allows.
#include <gtest/gtest.h>

#include "../common/test_seed.hpp"

#include <array>
#include <cstdint>
#include <random>

#include "stereowalk/hls/fixed_point.hpp"

namespace stereowalk::hls {
namespace {

using Patch = std::array<std::array<int, 7>, 7>;  // [dy + 3][dx + 3]

// Stage 1 as the README states it: bit 7 (dy + 3) + (dx + 3), minus 1 past the centre.
CensusCode plain_census(const Patch& p) {
  CensusCode code = 0;
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) {
      if (dx == 0 && dy == 0) continue;
      int k = 7 * (dy + 3) + (dx + 3);
      if (k > 24) --k;
      if (p[dy + 3][dx + 3] > p[3][3]) code |= CensusCode{1} << k;
    }
  return code;
}

CensusCode model_census(const Patch& p) {
  return census_code([&](int dx, int dy) { return p[dy + 3][dx + 3]; });
}

TEST(Census, MatchesPlainDefinitionOnRandomPatches) {
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 200000; ++i) {
    // Few levels half of the time, so that neighbours equal to the centre (bit 0) are common.
    const int levels = i % 2 == 0 ? 4 : 256;
    Patch p;
    for (auto& row : p)
      for (int& v : row) v = static_cast<int>(rng() % static_cast<unsigned>(levels));
    ASSERT_EQ(model_census(p), plain_census(p)) << "patch " << i;
  }
}

TEST(Census, BitOrderIsRasterWithCentreSkipped) {
  Patch p{};
  for (auto& row : p) row.fill(100);
  EXPECT_EQ(model_census(p), 0u);  // equal is not brighter
  const auto one_brighter = [&](int dx, int dy) {
    Patch q = p;
    q[dy + 3][dx + 3] = 101;
    return model_census(q);
  };
  EXPECT_EQ(one_brighter(-3, -3), CensusCode{1} << 0);
  EXPECT_EQ(one_brighter(3, -3), CensusCode{1} << 6);
  EXPECT_EQ(one_brighter(-1, 0), CensusCode{1} << 23);  // last before the centre
  EXPECT_EQ(one_brighter(1, 0), CensusCode{1} << 24);   // first after it
  EXPECT_EQ(one_brighter(3, 3), CensusCode{1} << 47);
  Patch dark = p;
  dark[3][3] = 0;
  EXPECT_EQ(model_census(dark), (CensusCode{1} << kCensusBits) - 1);  // all 48 bits, no more
}

TEST(Hamming, CountsDifferingBits) {
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  const CensusCode mask = (CensusCode{1} << kCensusBits) - 1;
  for (int i = 0; i < 100000; ++i) {
    const CensusCode a = rng() & mask, b = rng() & mask;
    std::uint32_t count = 0;
    for (int k = 0; k < kCensusBits; ++k) count += ((a >> k) & 1) != ((b >> k) & 1);
    ASSERT_EQ(hamming(a, b), count) << a << " " << b;
  }
  EXPECT_EQ(hamming(0, mask), 48u);
  EXPECT_EQ(hamming(mask, mask), 0u);
}

// |offset| = m rounds 16 |num| / (2 den) half away from zero exactly when
// (2m - 1) den <= 16 |num| < (2m + 1) den.
void expect_rounded_v_fit(int cm, int cb, int cp) {
  const std::int32_t got = cost_subpixel_offset16(static_cast<std::uint32_t>(cm),
                                                  static_cast<std::uint32_t>(cb),
                                                  static_cast<std::uint32_t>(cp));
  const std::int64_t num = cm - cp;
  const std::int64_t den = std::max(cm, cp) - cb;
  if (den == 0) {
    ASSERT_EQ(got, 0) << cm << " " << cb << " " << cp;
    return;
  }
  const std::int64_t mag = got < 0 ? -got : got;
  const std::int64_t abs_num = num < 0 ? -num : num;
  ASSERT_LE((2 * mag - 1) * den, 16 * abs_num) << cm << " " << cb << " " << cp << " -> " << got;
  ASSERT_LT(16 * abs_num, (2 * mag + 1) * den) << cm << " " << cb << " " << cp << " -> " << got;
  if (got != 0) {
    ASSERT_EQ(got > 0, num > 0) << cm << " " << cb << " " << cp << " -> " << got;
  }
  ASSERT_LE(mag, 8);
}

TEST(SubpixelOffset, IsRoundedVFitOverAllSmallMinima) {
  // Every triple with cb <= cm, cp (a minimum) in 0..96.
  for (int cb = 0; cb <= 96; ++cb)
    for (int cm = cb; cm <= 96; ++cm)
      for (int cp = cb; cp <= 96; ++cp) ASSERT_NO_FATAL_FAILURE(expect_rounded_v_fit(cm, cb, cp));
}

TEST(SubpixelOffset, IsRoundedVFitAtFullCostRange) {
  // Costs up to 121 * 48 (W = 11): no intermediate overflows.
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 200000; ++i) {
    const int cb = static_cast<int>(rng() % 5809);
    const int cm = cb + static_cast<int>(rng() % static_cast<unsigned>(5809 - cb));
    const int cp = cb + static_cast<int>(rng() % static_cast<unsigned>(5809 - cb));
    ASSERT_NO_FATAL_FAILURE(expect_rounded_v_fit(cm, cb, cp));
  }
  EXPECT_EQ(cost_subpixel_offset16(16, 0, 0), 8);    // exactly half a pixel: +8
  EXPECT_EQ(cost_subpixel_offset16(0, 0, 16), -8);
  EXPECT_EQ(cost_subpixel_offset16(5808, 0, 5808), 0);
  EXPECT_EQ(cost_subpixel_offset16(32, 0, 30), 1);   // 16 * 2 / 64 = 0.5: away from zero
  EXPECT_EQ(cost_subpixel_offset16(30, 0, 32), -1);
}

bool ambiguous_by_definition(std::uint32_t cb, std::uint32_t c2, int uniqueness) {
  return c2 == kCostNone || 256 * (std::int64_t{c2} - cb) <= std::int64_t{uniqueness} * c2;
}

std::uint8_t reliability_by_definition(std::uint32_t cb, std::uint32_t c2) {
  if (c2 == kCostNone) return 0;
  return static_cast<std::uint8_t>(std::min<std::int64_t>(255, (std::int64_t{c2} - cb) / 4));
}

TEST(Uniqueness, MatchesDefinitionOverSmallCostsAndEveryRatio) {
  for (int u = 0; u <= 255; ++u)
    for (std::uint32_t c2 = 0; c2 <= 200; ++c2)
      for (std::uint32_t cb = 0; cb <= c2; ++cb)
        ASSERT_EQ(is_ambiguous(cb, c2, static_cast<std::uint8_t>(u)),
                  ambiguous_by_definition(cb, c2, u))
            << cb << " " << c2 << " " << u;
}

TEST(Uniqueness, BoundaryValues) {
  for (int u = 0; u <= 255; ++u) {
    const auto uu = static_cast<std::uint8_t>(u);
    for (std::uint32_t cb = 0; cb <= 5808; ++cb) {
      // No second candidate: always ambiguous.
      ASSERT_TRUE(is_ambiguous(cb, kCostNone, uu)) << cb;
      ASSERT_TRUE(is_ambiguous(cb, cb, uu)) << cb << " " << u;  // a tie is always ambiguous
    }
    // A perfect best with any second candidate > 0 passes every ratio below 1.
    for (std::uint32_t c2 = 1; c2 <= 5808; ++c2) ASSERT_FALSE(is_ambiguous(0, c2, uu)) << c2;
  }
  EXPECT_TRUE(is_ambiguous(0, 0, 0));
  // The threshold itself is ambiguous: at c2 = 256, UNIQUENESS 26 rejects cb >= 230.
  EXPECT_TRUE(is_ambiguous(230, 256, 26));
  EXPECT_FALSE(is_ambiguous(229, 256, 26));
}

TEST(Uniqueness, MatchesDefinitionOnRandomCosts) {
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 1000000; ++i) {
    const auto c2 = static_cast<std::uint32_t>(rng() % 5809);
    const auto cb = static_cast<std::uint32_t>(rng() % (c2 + 1));
    const int u = static_cast<int>(rng() % 256);
    ASSERT_EQ(is_ambiguous(cb, c2, static_cast<std::uint8_t>(u)),
              ambiguous_by_definition(cb, c2, u))
        << cb << " " << c2 << " " << u;
  }
}

TEST(MarginReliability, IsQuarterMarginSaturatedAt255) {
  for (std::uint32_t cb = 0; cb <= 5808; cb += 7)
    for (std::uint32_t c2 = cb; c2 <= 5808; ++c2)
      ASSERT_EQ(margin_reliability(cb, c2), reliability_by_definition(cb, c2)) << cb << " " << c2;
  for (std::uint32_t cb = 0; cb <= 5808; ++cb) {
    ASSERT_EQ(margin_reliability(cb, kCostNone), reliability_by_definition(cb, kCostNone)) << cb;
    ASSERT_EQ(margin_reliability(cb, cb), 0) << cb;
  }
  EXPECT_EQ(margin_reliability(0, 1019), 254);
  EXPECT_EQ(margin_reliability(0, 1020), 255);  // the first saturated margin
  EXPECT_EQ(margin_reliability(0, 5808), 255);
  EXPECT_EQ(margin_reliability(0, kCostNone), 0);  // no second candidate: no reliability
  EXPECT_EQ(margin_reliability(100, 103), 0);
  EXPECT_EQ(margin_reliability(100, 104), 1);
}

}  // namespace
}  // namespace stereowalk::hls
