// The fast model against its direct (brute-force) twin, bit for bit, and the model's contracts.
#include <gtest/gtest.h>

#include "../common/test_seed.hpp"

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

class FastEqualsDirect : public ::testing::TestWithParam<int> {};

TEST_P(FastEqualsDirect, OnSyntheticPairsWithRandomParameters) {
  const int window = GetParam();
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  SCOPED_TRACE("seed " + std::to_string(seed) + ", window " + std::to_string(window));
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 3; ++trial) {
    const auto [left, right] = synthetic_pair(120, 24 + window, rng);
    EngineParams p = EngineParams::defaults();
    if (trial > 0) {
      p.disp_min = static_cast<std::uint8_t>(rng() % 20);
      p.disp_max = static_cast<std::uint8_t>(p.disp_min + 2 + rng() % (62 - p.disp_min));
      p.texture_min = static_cast<std::uint8_t>(rng() % 12);
      p.score_min = static_cast<std::uint8_t>(rng() % 256);
      p.ambiguity_min = static_cast<std::uint8_t>(rng() % 64);
      p.reliability_min = static_cast<std::uint8_t>(rng() % 64);
    }
    const DisparityFrame fast = compute_disparity(left, right, p, window, 2);
    const DisparityFrame direct = compute_disparity_direct(left, right, p, window);
    expect_same(fast, direct);
  }
}

INSTANTIATE_TEST_SUITE_P(Windows, FastEqualsDirect, ::testing::Values(5, 7, 9, 11));

TEST(StereoModel, ResultDoesNotDependOnThreadCount) {
  std::mt19937_64 rng(42);
  const auto [left, right] = synthetic_pair(352, 288, rng);
  const EngineParams p = EngineParams::defaults();
  const DisparityFrame one = compute_disparity(left, right, p, kDefaultWindow, 1);
  for (int threads : {2, 3, 7}) expect_same(one, compute_disparity(left, right, p, kDefaultWindow, threads));
}

TEST(StereoModel, ExtremeFrames) {
  // All-black, all-white, saturated and pure-noise frames must not overflow any stage.
  std::mt19937_64 rng(1);
  const EngineParams p = EngineParams::defaults();
  const Plane<std::uint8_t> black(64 + 20, 20, 0), white(64 + 20, 20, 255);
  for (const auto* img : {&black, &white}) {
    const DisparityFrame f = compute_disparity(*img, *img, p, 7, 1);
    expect_same(f, compute_disparity_direct(*img, *img, p, 7));
    for (int y = 3; y < 17; ++y)
      for (int x = 3 + 2; x < 84 - 3; ++x) {
        EXPECT_TRUE(f.flags.at(x, y) & kFlagLowTexture);
        EXPECT_EQ(f.reliability.at(x, y), 0);
      }
  }
  const Plane<std::uint8_t> a = noise_image(100, 20, rng), b = noise_image(100, 20, rng);
  expect_same(compute_disparity(a, b, p, 11, 1), compute_disparity_direct(a, b, p, 11));
  const Plane<std::uint8_t> white100(100, 20, 255);
  expect_same(compute_disparity(a, white100, p, 11, 1), compute_disparity_direct(a, white100, p, 11));
}

TEST(StereoModel, FindsKnownIntegerShift) {
  std::mt19937_64 rng(3);
  const Plane<std::uint8_t> texture = noise_image(240, 40, rng);
  Plane<std::uint8_t> left(160, 40), right(160, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 160; ++x) {
      left.at(x, y) = texture.at(x + 30, y);
      right.at(x, y) = texture.at(x + 30 + 23, y);  // left x matches right x - 23
    }
  const DisparityFrame f = compute_disparity(left, right, EngineParams::defaults(), 7, 1);
  // White noise correlates as a spike: the integer peak is exact everywhere, and the neighbours'
  // random scores (about +-0.15) move the sub-pixel value by a few 1/16 px at most.
  int valid = 0;
  double abs_error = 0;
  for (int y = 3; y < 37; ++y)
    for (int x = 3 + 63; x < 157; ++x) {
      if (!(f.flags.at(x, y) & kFlagValid)) continue;
      ++valid;
      const int d16 = f.disparity16.at(x, y);
      EXPECT_EQ((d16 + 8) / 16, 23) << x << "," << y;
      EXPECT_NEAR(d16, 23 * 16, 4) << x << "," << y;
      abs_error += std::abs(d16 - 23 * 16) / 16.0;
    }
  EXPECT_GT(valid, 34 * 91 * 9 / 10);
  EXPECT_LT(abs_error / valid, 0.06);
}

TEST(StereoModel, BorderFlags) {
  std::mt19937_64 rng(5);
  const auto [left, right] = synthetic_pair(120, 30, rng);
  EngineParams p = EngineParams::defaults();
  p.disp_min = 4;
  const DisparityFrame f = compute_disparity(left, right, p, 9, 1);
  const int r = 4;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 120; ++x) {
      const bool border = y < r || y >= 30 - r || x >= 120 - r || x - r - p.disp_min < 2;
      EXPECT_EQ((f.flags.at(x, y) & kFlagBorder) != 0, border) << x << "," << y;
      if (border) {
        EXPECT_EQ(f.flags.at(x, y), kFlagBorder);
      }
    }
}

TEST(StereoModel, GainOfTwoAndOffsetLeaveEveryBitUnchanged) {
  // R' = 2R + c multiplies the right variance by exactly 4 and the covariance by 2: the table
  // index is unchanged and the exponent moves by one, so the model must be exactly invariant.
  std::mt19937_64 rng(11);
  auto [left, right] = synthetic_pair(160, 40, rng);
  Plane<std::uint8_t> right2(right.width(), right.height());
  for (int y = 0; y < right.height(); ++y)
    for (int x = 0; x < right.width(); ++x) {
      right.at(x, y) = static_cast<std::uint8_t>(right.at(x, y) / 2);  // keep 2R+c in range
      right2.at(x, y) = static_cast<std::uint8_t>(2 * right.at(x, y) + 1);
    }
  const EngineParams p = EngineParams::defaults();
  expect_same(compute_disparity(left, right, p, 7, 1), compute_disparity(left, right2, p, 7, 1));
}

TEST(StereoModel, RejectsBadInputWithReason) {
  const Plane<std::uint8_t> a(100, 50), b(100, 51), tiny(6, 6);
  const EngineParams p = EngineParams::defaults();
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { compute_disparity(a, b, p); }).find("differ in size"), std::string::npos);
  EXPECT_NE(message([&] { compute_disparity(tiny, tiny, p); }).find("smaller than"), std::string::npos);
  EXPECT_NE(message([&] { compute_disparity(a, a, p, 6); }).find("not supported"), std::string::npos);
  EngineParams q = p;
  q.disp_min = 40;
  q.disp_max = 41;
  EXPECT_NE(message([&] { compute_disparity(a, a, q); }).find("DISP_MIN + 2"), std::string::npos);
  q.disp_max = 64;
  EXPECT_NE(message([&] { compute_disparity(a, a, q); }).find("outside its range"), std::string::npos);
  q = p;
  q.disp_min = 61;
  EXPECT_NE(message([&] { compute_disparity(Plane<std::uint8_t>(68, 20), Plane<std::uint8_t>(68, 20), q); })
                .find("does not fit"),
            std::string::npos);
}

}  // namespace
}  // namespace stereowalk::hls
