// SPDX-License-Identifier: Apache-2.0
// The fast model against its direct (brute-force) twin, bit for bit, and the model's contracts.
#include <gtest/gtest.h>

#include "../common/test_seed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include "stereowalk/hls/stereo_model.hpp"

namespace stereowalk::hls {
namespace {

Plane<std::uint8_t> noise_image(int w, int h, std::mt19937_64& rng) {
  Plane<std::uint8_t> p(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) p.at(x, y) = static_cast<std::uint8_t>(rng() & 0xff);
  return p;
}

// A textured left image, the right image shifted by a per-region disparity, with noise, flat
// patches and saturated blocks: every branch of the per-pixel stage gets exercised.
std::pair<Plane<std::uint8_t>, Plane<std::uint8_t>> synthetic_pair(int w, int h,
                                                                   std::mt19937_64& rng) {
  Plane<std::uint8_t> texture = noise_image(w + 64, h, rng);
  Plane<std::uint8_t> left(w, h), right(w, h);
  std::uniform_int_distribution<int> noise(-3, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int d = (x < w / 3) ? 5 : (y < h / 2 ? 17 : 40);
      auto pix = [&](int tx) {
        int v = texture.at(tx + 20, y);
        if (x > w / 2 && x < w / 2 + 12) v = 200;             // flat patch
        if (x > 3 * w / 4 && (tx / 4) % 2 == 0) v = 255;       // stripes / saturation
        return v;
      };
      left.at(x, y) = static_cast<std::uint8_t>(std::clamp(pix(x) + noise(rng), 0, 255));
      right.at(x, y) = static_cast<std::uint8_t>(std::clamp(pix(x + d) + noise(rng), 0, 255));
    }
  return {left, right};
}

void expect_same(const DisparityFrame& a, const DisparityFrame& b) {
  ASSERT_EQ(a.flags.width(), b.flags.width());
  ASSERT_EQ(a.flags.height(), b.flags.height());
  EXPECT_EQ(a.disp_offset, b.disp_offset);
  int mismatches = 0;
  for (int y = 0; y < a.flags.height(); ++y)
    for (int x = 0; x < a.flags.width(); ++x) {
      const bool same = a.disparity16.at(x, y) == b.disparity16.at(x, y) &&
                        a.reliability.at(x, y) == b.reliability.at(x, y) &&
                        a.flags.at(x, y) == b.flags.at(x, y);
      if (!same && ++mismatches <= 5)
        ADD_FAILURE() << "pixel (" << x << "," << y << "): disparity16 "
                      << a.disparity16.at(x, y) << " vs " << b.disparity16.at(x, y)
                      << ", reliability " << int(a.reliability.at(x, y)) << " vs "
                      << int(b.reliability.at(x, y)) << ", flags " << int(a.flags.at(x, y))
                      << " vs " << int(b.flags.at(x, y));
    }
  EXPECT_EQ(mismatches, 0);
}

std::uint8_t u8(unsigned v) { return static_cast<std::uint8_t>(v); }

class FastEqualsDirect : public ::testing::TestWithParam<int> {};

TEST_P(FastEqualsDirect, OnSyntheticPairsWithRandomParameters) {
  const int window = GetParam();
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed) + ", window " + std::to_string(window));
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 5; ++trial) {
    const auto [left, right] = synthetic_pair(112, 20 + window, rng);
    EngineParams p = EngineParams::defaults();
    if (trial > 0) {
      // Offsets up to 24 and ranges from the narrowest (3 levels) to the widest that fits; the
      // checks' registers at both ends of their ranges as often as in between.
      p.disp_offset = u8(rng() % 3 == 0 ? 0 : rng() % 25);
      p.disp_min = u8(rng() % 16);
      const unsigned span = rng() % 3 == 0 ? 2 : 2 + rng() % (62 - p.disp_min);
      p.disp_max = u8(p.disp_min + span);
      const std::array<unsigned, 3> lr{0, 63, static_cast<unsigned>(rng() % 64)};
      const std::array<unsigned, 3> uniq{0, 255, static_cast<unsigned>(rng() % 256)};
      p.lr_max_diff = u8(lr[rng() % 3]);
      p.uniqueness = u8(uniq[rng() % 3]);
      p.reliability_min = u8(rng() % 4 == 0 ? 255 : rng() % 64);
    }
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + describe(p));
    const DisparityFrame fast = compute_disparity(left, right, p, window, 2);
    const DisparityFrame direct = compute_disparity_direct(left, right, p, window);
    expect_same(fast, direct);
  }
}

INSTANTIATE_TEST_SUITE_P(Windows, FastEqualsDirect, ::testing::Values(5, 7, 9, 11));

TEST(StereoModel, ResultDoesNotDependOnThreadCount) {
  std::mt19937_64 rng(42);
  const auto [left, right] = synthetic_pair(352, 288, rng);
  EngineParams p = EngineParams::defaults();
  const DisparityFrame one = compute_disparity(left, right, p, kDefaultWindow, 1);
  for (int threads : {2, 3, 7})
    expect_same(one, compute_disparity(left, right, p, kDefaultWindow, threads));
  p.disp_offset = 9;
  p.disp_max = 40;
  const DisparityFrame offset_one = compute_disparity(left, right, p, 7, 1);
  expect_same(offset_one, compute_disparity(left, right, p, 7, 5));
}

// Every pixel that is computed: BORDER clear.
template <typename F>
void for_computed(const DisparityFrame& f, F&& fn) {
  for (int y = 0; y < f.flags.height(); ++y)
    for (int x = 0; x < f.flags.width(); ++x)
      if (!(f.flags.at(x, y) & kFlagBorder)) fn(x, y);
}

TEST(StereoModel, ExtremeFrames) {
  // Flat frames have all-zero census codes: every cost is 0, so the best is the first level
  // (RANGE_EDGE). One-pixel stripes repeat every 2 px: the best is at the range's start or has
  // an equal second 2 levels away. None of them may overflow a stage or give a VALID pixel, the
  // column with exactly three candidates (x = q + lo + 2) included: no level there is 2 from
  // the middle one, so c2 = kCostNone and the pixel is AMBIGUOUS with reliability 0.
  std::mt19937_64 rng(1);
  const int w = 90, h = 24;
  Plane<std::uint8_t> columns(w, h), rows(w, h), checker(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      columns.at(x, y) = x % 2 ? 255 : 0;
      rows.at(x, y) = y % 2 ? 255 : 0;
      checker.at(x, y) = (x + y) % 2 ? 255 : 0;
    }
  const Plane<std::uint8_t> black(w, h, 0), grey(w, h, 128), white(w, h, 255);
  for (int window : {5, 11}) {
    for (int offset : {0, 3}) {
      EngineParams p = EngineParams::defaults();
      p.disp_offset = u8(offset);
      p.disp_max = 40;
      for (const Plane<std::uint8_t>* img : std::array<const Plane<std::uint8_t>*, 6>{
               &black, &grey, &white, &columns, &rows, &checker}) {
        const DisparityFrame f = compute_disparity(*img, *img, p, window, 1);
        expect_same(f, compute_disparity_direct(*img, *img, p, window));
        long computed = 0;
        const int q = window_reach(window);
        for_computed(f, [&](int x, int y) {
          ++computed;
          EXPECT_FALSE(f.flags.at(x, y) & kFlagValid) << x << "," << y << " window " << window;
          if (x == q + p.first_disparity() + 2 && !(f.flags.at(x, y) & kFlagRangeEdge)) {
            EXPECT_TRUE(f.flags.at(x, y) & kFlagAmbiguous) << x << "," << y;
            EXPECT_EQ(f.reliability.at(x, y), 0) << x << "," << y;
          }
        });
        EXPECT_GT(computed, 0);
      }
      const DisparityFrame flat = compute_disparity(grey, grey, p, window, 1);
      for_computed(flat, [&](int x, int y) {
        EXPECT_TRUE(flat.flags.at(x, y) & kFlagRangeEdge) << x << "," << y;
        EXPECT_EQ(flat.disparity16.at(x, y), 16 * p.disp_min);
        EXPECT_EQ(flat.reliability.at(x, y), 0);
      });
    }
  }
  const Plane<std::uint8_t> a = noise_image(100, 24, rng), b = noise_image(100, 24, rng);
  const EngineParams p = EngineParams::defaults();
  expect_same(compute_disparity(a, b, p, 11, 1), compute_disparity_direct(a, b, p, 11));
  const Plane<std::uint8_t> white100(100, 24, 255);
  expect_same(compute_disparity(a, white100, p, 11, 1),
              compute_disparity_direct(a, white100, p, 11));
  expect_same(compute_disparity(white100, a, p, 5, 1), compute_disparity_direct(white100, a, p, 5));
}

// Left pixel x shows texture column x + 30, the right pixel x texture column x + 30 + shift.
std::pair<Plane<std::uint8_t>, Plane<std::uint8_t>> shifted_noise(int shift, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Plane<std::uint8_t> texture = noise_image(260, 40, rng);
  Plane<std::uint8_t> left(160, 40), right(160, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 160; ++x) {
      left.at(x, y) = texture.at(x + 30, y);
      right.at(x, y) = texture.at(x + 30 + shift, y);
    }
  return {left, right};
}

// White noise at an exact integer shift: cost 0 at the shift and about 24 N (N = window area)
// at every other level, so the integer peak is exact, the neighbours' random costs move the
// V fit by a fraction of a 1/16 px step, and almost every computed pixel is VALID.
void expect_finds_shift(const DisparityFrame& f, const EngineParams& p, int window, int shift) {
  const int q = window_reach(window);
  long computed = 0, valid = 0;
  double abs_error = 0;
  const Plane<float> d = disparity_to_float(f);
  for (int y = q; y < 40 - q; ++y)
    for (int x = q + p.last_disparity(); x < 160 - q; ++x) {  // a full search: no TRUNCATED
      ++computed;
      if (!(f.flags.at(x, y) & kFlagValid)) continue;
      ++valid;
      const int d16 = f.disparity16.at(x, y);
      EXPECT_EQ((d16 + 8) / 16, shift - p.disp_offset) << x << "," << y;
      EXPECT_NEAR(d16, 16 * (shift - p.disp_offset), 2) << x << "," << y;
      EXPECT_FLOAT_EQ(d.at(x, y), static_cast<float>(p.disp_offset) + static_cast<float>(d16) / 16);
      abs_error += std::abs(d.at(x, y) - shift);
    }
  ASSERT_GT(computed, 1000);
  std::printf("shift %d, offset %d, window %d: %ld of %ld VALID, mean |error| %.4f px\n", shift,
              p.disp_offset, window, valid, computed, abs_error / std::max(1L, valid));
  EXPECT_GT(valid, computed * 95 / 100);
  EXPECT_LT(abs_error / valid, 0.03);
}

TEST(StereoModel, FindsKnownIntegerShift) {
  const auto [left, right] = shifted_noise(23, 3);
  for (int window : {5, 9}) {
    const EngineParams p = EngineParams::defaults();
    expect_finds_shift(compute_disparity(left, right, p, window, 1), p, window, 23);
  }
}

TEST(StereoModel, FindsKnownIntegerShiftWithOffset) {
  // 41 px searched as 30 + 0..40: disparity16 counts from the offset, disparity_to_float adds it.
  const auto [left, right] = shifted_noise(41, 4);
  EngineParams p = EngineParams::defaults();
  p.disp_offset = 30;
  p.disp_min = 0;
  p.disp_max = 20;
  const DisparityFrame f = compute_disparity(left, right, p, 7, 1);
  EXPECT_EQ(f.disp_offset, 30);
  expect_finds_shift(f, p, 7, 41);
}

TEST(StereoModel, BorderFlags) {
  // BORDER: no window (q = 3 + window/2 from an edge) or fewer than three candidates;
  // TRUNCATED: computed with last_d = x - q < hi.
  std::mt19937_64 rng(5);
  const auto [left, right] = synthetic_pair(120, 30, rng);
  for (int window : {5, 7, 9, 11})
    for (int offset : {0, 5}) {
      EngineParams p = EngineParams::defaults();
      p.disp_offset = u8(offset);
      p.disp_min = 4;
      p.disp_max = 50;
      const DisparityFrame f = compute_disparity(left, right, p, window, 1);
      const int q = window_reach(window);
      for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 120; ++x) {
          const int last_d = std::min(p.last_disparity(), x - q);
          const bool border = y < q || y >= 30 - q || x < q || x >= 120 - q ||
                              last_d - p.first_disparity() < 2;
          const std::uint8_t fl = f.flags.at(x, y);
          ASSERT_EQ((fl & kFlagBorder) != 0, border) << x << "," << y << " window " << window;
          if (border) {
            ASSERT_EQ(fl, kFlagBorder) << x << "," << y;
            ASSERT_EQ(f.disparity16.at(x, y), 0);
            ASSERT_EQ(f.reliability.at(x, y), 0);
          } else {
            ASSERT_EQ((fl & kFlagTruncated) != 0, last_d < p.last_disparity()) << x << "," << y;
          }
        }
    }
}

// A strictly increasing map of grey levels, applied to one image.
Plane<std::uint8_t> remap(const Plane<std::uint8_t>& img, const std::array<int, 256>& map) {
  Plane<std::uint8_t> out(img.width(), img.height());
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      out.at(x, y) = static_cast<std::uint8_t>(map[img.at(x, y)]);
  return out;
}

TEST(StereoModel, MonotonicRemapOfOneCameraLeavesEveryBitUnchanged) {
  // A census code keeps only the order of the grey levels around its centre. The pair's levels
  // are first scaled to 0..125 so that both maps below stay strictly increasing inside 0..255:
  // a gain and offset (2v + 5) and a gamma curve (slope >= 1.2 everywhere, so rounding merges
  // no two levels).
  std::mt19937_64 rng(11);
  auto [left, right] = synthetic_pair(160, 40, rng);
  std::array<int, 256> shrink{}, affine{}, gamma{};
  for (int v = 0; v < 256; ++v) {
    shrink[v] = v * 125 / 255;
    affine[v] = std::min(255, 2 * v + 5);
    gamma[v] = static_cast<int>(std::lround(255.0 * std::pow(std::min(v, 125) / 125.0, 0.6)));
  }
  for (int v = 1; v <= 125; ++v) {
    ASSERT_GT(affine[v], affine[v - 1]);
    ASSERT_GT(gamma[v], gamma[v - 1]);
  }
  left = remap(left, shrink);
  right = remap(right, shrink);
  for (int window : {5, 9})
    for (const auto* map : {&affine, &gamma}) {
      EngineParams p = EngineParams::defaults();
      p.disp_offset = 2;
      p.disp_max = 45;
      const DisparityFrame base = compute_disparity(left, right, p, window, 1);
      long valid = 0;
      for_computed(base, [&](int x, int y) { valid += (base.flags.at(x, y) & kFlagValid) != 0; });
      EXPECT_GT(valid, 1000);  // something to compare
      expect_same(base, compute_disparity(left, remap(right, *map), p, window, 1));
      expect_same(base, compute_disparity(remap(left, *map), right, p, window, 1));
    }
}

TEST(StereoModel, LeftRightCheckFlagsOcclusion) {
  // Background noise at disparity 8, a foreground block of other noise at disparity 40 over
  // left columns [100, 150). The background just left of the block, left columns [68, 100),
  // is hidden behind the block in the right image: it has no true match.
  constexpr int w = 200, h = 40, d_back = 8, d_front = 40, f0 = 100, f1 = 150;
  std::mt19937_64 rng(21);
  const Plane<std::uint8_t> back = noise_image(w, h, rng), front = noise_image(w, h, rng);
  Plane<std::uint8_t> left(w, h), right(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      left.at(x, y) = x >= f0 && x < f1 ? front.at(x, y) : back.at(x, y);
      const int xb = x + d_back, xf = x + d_front;  // the left columns right pixel x shows
      right.at(x, y) = xf >= f0 && xf < f1 ? front.at(xf, y) : back.at(std::min(xb, w - 1), y);
    }
  const int window = 7, q = window_reach(window);
  EngineParams p = EngineParams::defaults();
  const DisparityFrame f = compute_disparity(left, right, p, window, 1);
  expect_same(f, compute_disparity_direct(left, right, p, window));
  // Strip: left pixels whose whole window (q each side) is occluded background.
  long strip = 0, strip_lr = 0, strip_valid = 0, seen = 0, seen_lr = 0, seen_valid = 0;
  for (int y = q; y < h - q; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t fl = f.flags.at(x, y);
      if (x >= f0 - (d_front - d_back) + q && x < f0 - q) {
        ++strip;
        strip_lr += (fl & kFlagLrMismatch) != 0;
        strip_valid += (fl & kFlagValid) != 0;
      } else if ((x >= 2 * q + 16 && x < f0 - (d_front - d_back) - q) ||
                 (x >= f0 + q && x < f1 - q) || (x >= f1 + q && x < w - q)) {
        // visible background either side, and the block
        ++seen;
        seen_lr += (fl & kFlagLrMismatch) != 0;
        seen_valid += (fl & kFlagValid) != 0;
      }
    }
  std::printf("occluded strip: %ld px, %.1f%% LR_MISMATCH, %.1f%% VALID; visible: %ld px, "
              "%.1f%% LR_MISMATCH, %.1f%% VALID\n",
              strip, 100.0 * strip_lr / strip, 100.0 * strip_valid / strip, seen,
              100.0 * seen_lr / seen, 100.0 * seen_valid / seen);
  ASSERT_GT(strip, 300);
  EXPECT_GE(strip_lr, strip * 95 / 100);
  EXPECT_EQ(strip_valid, 0);
  EXPECT_EQ(seen_lr, 0);
  EXPECT_GE(seen_valid, seen * 95 / 100);

  p.lr_max_diff = 63;  // the check off
  const DisparityFrame off = compute_disparity(left, right, p, window, 1);
  long lr = 0;
  for_computed(off, [&](int x, int y) { lr += (off.flags.at(x, y) & kFlagLrMismatch) != 0; });
  EXPECT_EQ(lr, 0);
}

std::string message_of(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

TEST(StereoModel, RejectsBadInputWithReason) {
  const Plane<std::uint8_t> a(100, 50), b(100, 51);
  const EngineParams p = EngineParams::defaults();
  const auto fails_with = [&](const EngineParams& q, const Plane<std::uint8_t>& l,
                              const Plane<std::uint8_t>& r, int window, const std::string& what) {
    const std::string fast = message_of([&] { compute_disparity(l, r, q, window, 1); });
    EXPECT_NE(fast.find(what), std::string::npos) << "got: " << fast;
    EXPECT_EQ(message_of([&] { compute_disparity_direct(l, r, q, window); }), fast);
  };
  fails_with(p, a, b, 9, "differ in size");
  fails_with(p, a, a, 6, "window 6 is not supported");
  fails_with(p, a, a, 13, "window 13 is not supported");
  // Every register field outside its range, named. UNIQUENESS and RELIABILITY_MIN use all 256
  // values of their byte, so they cannot be.
  EngineParams q = p;
  q.disp_offset = 64;
  fails_with(q, a, a, 9, "DISP_OFFSET = 64 is outside its range 0..63");
  q = p;
  q.disp_min = 64;
  q.disp_max = 63;
  fails_with(q, a, a, 9, "DISP_MIN = 64 is outside its range");
  q = p;
  q.disp_max = 64;
  fails_with(q, a, a, 9, "DISP_MAX = 64 is outside its range");
  q.disp_max = 1;
  fails_with(q, a, a, 9, "DISP_MAX = 1 is outside its range 2..63");
  q = p;
  q.lr_max_diff = 64;
  fails_with(q, a, a, 9, "LR_MAX_DIFF = 64 is outside its range 0..63");
  q = p;
  q.disp_min = 40;
  q.disp_max = 41;
  fails_with(q, a, a, 9, "DISP_MIN + 2");
  // Images too small for the reach: 2q + 1 pixels each way (q = 8 at W = 11).
  const EngineParams narrow = [&] {
    EngineParams n = p;
    n.disp_max = 2;
    return n;
  }();
  fails_with(narrow, Plane<std::uint8_t>(40, 16), Plane<std::uint8_t>(40, 16), 11, "smaller than");
  fails_with(narrow, Plane<std::uint8_t>(16, 40), Plane<std::uint8_t>(16, 40), 11, "smaller than");
  EXPECT_NO_THROW(
      compute_disparity(Plane<std::uint8_t>(19, 17), Plane<std::uint8_t>(19, 17), narrow, 11, 1));
  // DISP_OFFSET + DISP_MIN too large for the width: a pixel needs three candidates inside the
  // image, width >= 2q + 3 + lo.
  q = p;
  q.disp_offset = 30;
  q.disp_min = 31;
  const int fits = 2 * window_reach(9) + 3 + 61;
  fails_with(q, Plane<std::uint8_t>(fits - 1, 20), Plane<std::uint8_t>(fits - 1, 20), 9,
             "DISP_OFFSET + DISP_MIN = 61 does not fit");
  const DisparityFrame f =
      compute_disparity(Plane<std::uint8_t>(fits, 20), Plane<std::uint8_t>(fits, 20), q, 9, 1);
  long computed = 0;
  for_computed(f, [&](int, int) { ++computed; });
  EXPECT_EQ(computed, 20 - 2 * window_reach(9));  // one column: x = q + lo + 2
}

}  // namespace
}  // namespace stereowalk::hls
