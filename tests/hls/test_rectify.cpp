// SPDX-License-Identifier: Apache-2.0
// The rectifier's stage functions against exact arithmetic, and hls::rectify against its
// definition: identity, whole-pixel shifts, the band's clamp, garbage grids.
#include <gtest/gtest.h>

#include "../common/test_seed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "stereowalk/hls/rectify.hpp"

namespace stereowalk::hls {
namespace {

Plane<std::uint8_t> random_image(int width, int height, std::mt19937_64& rng) {
  Plane<std::uint8_t> image(width, height);
  std::uniform_int_distribution<int> grey(0, 255);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.at(x, y) = static_cast<std::uint8_t>(grey(rng));
  return image;
}

// A grid whose nodes sample (x + dx, y + dy) in whole pixels.
RectifyGrid shifted_grid(int width, int height, int dx, int dy) {
  RectifyGrid grid = RectifyGrid::identity(width, height);
  for (auto& v : grid.source_x) v = static_cast<std::int16_t>(v + dx * kRectCoordOne);
  for (auto& v : grid.source_y) v = static_cast<std::int16_t>(v + dy * kRectCoordOne);
  return grid;
}

TEST(RectifyStages, SourceIsTheExactInterpolationRoundedHalfUp) {
  std::mt19937_64 rng(test::test_seed(81));
  std::uniform_int_distribution<int> node(-32768, 32767), offset(0, kRectGridStep - 1);
  for (int i = 0; i < 200000; ++i) {
    const auto n00 = static_cast<std::int16_t>(node(rng)), n10 = static_cast<std::int16_t>(node(rng));
    const auto n01 = static_cast<std::int16_t>(node(rng)), n11 = static_cast<std::int16_t>(node(rng));
    const int fx = offset(rng), fy = offset(rng);
    const double u = fx / 16.0, v = fy / 16.0;
    const double exact = (1 - v) * ((1 - u) * n00 + u * n10) + v * ((1 - u) * n01 + u * n11);
    ASSERT_EQ(rect_source(n00, n10, n01, n11, fx, fy), std::floor(exact + 0.5))
        << n00 << " " << n10 << " " << n01 << " " << n11 << " at " << fx << "," << fy;
  }
}

TEST(RectifyStages, SampleIsTheExactBilinearValueRoundedHalfUp) {
  std::mt19937_64 rng(test::test_seed(82));
  std::uniform_int_distribution<int> grey(0, 255), fraction(0, kRectCoordOne - 1);
  for (int i = 0; i < 200000; ++i) {
    const auto p00 = static_cast<std::uint8_t>(grey(rng)), p10 = static_cast<std::uint8_t>(grey(rng));
    const auto p01 = static_cast<std::uint8_t>(grey(rng)), p11 = static_cast<std::uint8_t>(grey(rng));
    const int wx = fraction(rng), wy = fraction(rng);
    const double u = wx / 64.0, v = wy / 64.0;
    const double exact = (1 - v) * ((1 - u) * p00 + u * p10) + v * ((1 - u) * p01 + u * p11);
    ASSERT_EQ(rect_sample(p00, p10, p01, p11, wx, wy), std::floor(exact + 0.5));
  }
  // The extremes: full weight on each corner, all 255.
  EXPECT_EQ(rect_sample(255, 255, 255, 255, 63, 63), 255);
  EXPECT_EQ(rect_sample(7, 0, 0, 0, 0, 0), 7);
}

TEST(Rectify, IdentityGridPassesImagesThroughUnchanged) {
  std::mt19937_64 rng(test::test_seed(83));
  for (const auto& [w, h] : {std::pair{352, 288}, std::pair{37, 21}, std::pair{16, 16}}) {
    const Plane<std::uint8_t> raw = random_image(w, h, rng);
    for (const int band : {4, 16}) EXPECT_EQ(rectify(raw, RectifyGrid::identity(w, h), band), raw);
    EXPECT_EQ(rect_vertical_reach(RectifyGrid::identity(w, h), w, h), 0);
  }
}

TEST(Rectify, WholePixelShiftsMoveTheImageAndClampAtItsEdges) {
  std::mt19937_64 rng(test::test_seed(84));
  const int w = 64, h = 48;
  const Plane<std::uint8_t> raw = random_image(w, h, rng);
  for (const auto& [dx, dy] : {std::pair{3, -2}, std::pair{-5, 6}, std::pair{0, 7}}) {
    const RectifyGrid grid = shifted_grid(w, h, dx, dy);
    EXPECT_EQ(rect_vertical_reach(grid, w, h), std::abs(dy));
    const Plane<std::uint8_t> out = rectify(raw, grid, 16);  // reach 7: no row clamped by the band
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(out.at(x, y), raw.at(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1)))
            << "shift " << dx << "," << dy << " at " << x << "," << y;
  }
}

TEST(Rectify, TheBandClampsRowsBeyondItsReach) {
  std::mt19937_64 rng(test::test_seed(85));
  const int w = 40, h = 40;
  const Plane<std::uint8_t> raw = random_image(w, h, rng);
  const RectifyGrid grid = shifted_grid(w, h, 0, 10);
  EXPECT_EQ(rect_vertical_reach(grid, w, h), 10);
  for (const int band : {4, 8, 16}) {
    const int reach = rect_band_reach(band);
    const Plane<std::uint8_t> out = rectify(raw, grid, band);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(out.at(x, y), raw.at(x, std::min({y + 10, y + reach, h - 1})))
            << "band " << band << " at " << x << "," << y;
  }
}

TEST(Rectify, SubpixelShiftIsTheBilinearMeanOfNeighbours) {
  std::mt19937_64 rng(test::test_seed(86));
  const int w = 48, h = 32;
  const Plane<std::uint8_t> raw = random_image(w, h, rng);
  RectifyGrid grid = RectifyGrid::identity(w, h);
  for (auto& v : grid.source_x) v = static_cast<std::int16_t>(v + kRectCoordOne / 2);  // +0.5 px
  const Plane<std::uint8_t> out = rectify(raw, grid);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x + 1 < w; ++x)
      ASSERT_EQ(out.at(x, y), (raw.at(x, y) + raw.at(x + 1, y) + 1) / 2) << x << "," << y;
}

TEST(Rectify, GarbageGridsGiveDefinedImages) {
  std::mt19937_64 rng(test::test_seed(87));
  const int w = 50, h = 30;
  const Plane<std::uint8_t> raw = random_image(w, h, rng);
  std::uniform_int_distribution<int> node(-32768, 32767);
  for (int trial = 0; trial < 20; ++trial) {
    RectifyGrid grid = RectifyGrid::identity(w, h);
    for (auto& v : grid.source_x) v = static_cast<std::int16_t>(node(rng));
    for (auto& v : grid.source_y) v = static_cast<std::int16_t>(node(rng));
    const Plane<std::uint8_t> out = rectify(raw, grid, 8);
    EXPECT_EQ(out, rectify(raw, grid, 8));  // deterministic
    // Every output lies between the smallest and largest pixel of its band's rows.
    for (int y = 0; y < h; ++y) {
      int lo = 255, hi = 0;
      for (int r = std::max(0, y - 3); r <= std::min(h - 1, y + 3); ++r)
        for (int x = 0; x < w; ++x) lo = std::min<int>(lo, raw.at(x, r)), hi = std::max<int>(hi, raw.at(x, r));
      for (int x = 0; x < w; ++x) {
        ASSERT_GE(out.at(x, y), lo);
        ASSERT_LE(out.at(x, y), hi);
      }
    }
  }
}

TEST(Rectify, RefusesGridsThatDoNotFitTheImage) {
  const Plane<std::uint8_t> raw(352, 288);
  RectifyGrid grid = RectifyGrid::identity(352, 288);
  EXPECT_EQ(grid.columns, 23);
  EXPECT_EQ(grid.rows, 19);
  EXPECT_THROW((void)rectify(raw, RectifyGrid::identity(336, 288)), std::invalid_argument);
  EXPECT_THROW((void)rectify(raw, grid, 5), std::invalid_argument);
  EXPECT_THROW((void)rectify(raw, grid, 2), std::invalid_argument);
  grid.source_y.pop_back();
  EXPECT_THROW((void)rectify(raw, grid), std::invalid_argument);
  try {
    (void)rectify(raw, RectifyGrid::identity(100, 288));
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("23x19"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stereowalk::hls
