// SPDX-License-Identifier: Apache-2.0
// Pooled metrics: two images pooled score as the one image made of both side by side.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../common/test_seed.hpp"
#include "stereowalk/eval/metrics.hpp"

namespace {

namespace eval = stereowalk::eval;
using stereowalk::Plane;

TEST(Metrics, PoolIsTheMetricsOfTheImagesTogether) {
  std::mt19937_64 rng(stereowalk::test::test_seed(11));
  std::uniform_real_distribution<float> d(0.0f, 70.0f), err(-3.0f, 3.0f);
  std::bernoulli_distribution missing(0.2), masked(0.1), unknown(0.05);
  const float inf = std::numeric_limits<float>::infinity();
  const int w[2] = {23, 41}, h = 17;
  Plane<float> est[2], truth[2];
  Plane<std::uint8_t> mask[2];
  Plane<float> est_all(w[0] + w[1], h), truth_all(w[0] + w[1], h);
  Plane<std::uint8_t> mask_all(w[0] + w[1], h);
  for (int i = 0; i < 2; ++i) {
    est[i] = Plane<float>(w[i], h);
    truth[i] = Plane<float>(w[i], h);
    mask[i] = Plane<std::uint8_t>(w[i], h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w[i]; ++x) {
        const float t = unknown(rng) ? inf : d(rng);
        const float e = missing(rng) ? inf : t + err(rng);
        const std::uint8_t m = masked(rng) ? 0 : 255;
        est[i].at(x, y) = e;
        truth[i].at(x, y) = t;
        mask[i].at(x, y) = m;
        const int xa = x + (i == 0 ? 0 : w[0]);
        est_all.at(xa, y) = e;
        truth_all.at(xa, y) = t;
        mask_all.at(xa, y) = m;
      }
  }
  const eval::DisparityMetrics pooled =
      eval::pool({eval::evaluate_disparity(est[0], truth[0], mask[0], 63.0f),
                  eval::evaluate_disparity(est[1], truth[1], mask[1], 63.0f)});
  const eval::DisparityMetrics whole =
      eval::evaluate_disparity(est_all, truth_all, mask_all, 63.0f);
  EXPECT_EQ(pooled.scored, whole.scored);
  EXPECT_EQ(pooled.estimated, whole.estimated);
  EXPECT_EQ(pooled.bad1_pixels, whole.bad1_pixels);
  EXPECT_DOUBLE_EQ(pooled.density, whole.density);
  EXPECT_DOUBLE_EQ(pooled.bad1, whole.bad1);
  EXPECT_DOUBLE_EQ(pooled.bad2, whole.bad2);
  EXPECT_DOUBLE_EQ(pooled.bad1_all, whole.bad1_all);
  EXPECT_NEAR(pooled.rms, whole.rms, 1e-12);
  EXPECT_NEAR(pooled.mean_abs, whole.mean_abs, 1e-12);
  EXPECT_GT(whole.scored, 0);
  EXPECT_GT(whole.bad1, 0.0);
}

}  // namespace
