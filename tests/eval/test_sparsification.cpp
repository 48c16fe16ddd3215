// SPDX-License-Identifier: Apache-2.0
// Sparsification (sim/eval/sparsification.hpp) against a brute-force twin: each pixel's share of
// a selection computed on its own from how many pixels rank above it and how many tie with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../common/test_seed.hpp"
#include "stereowalk/eval/sparsification.hpp"

namespace {

using stereowalk::eval::ConfidenceRanking;
using stereowalk::eval::ScoredEstimate;
namespace eval = stereowalk::eval;

// Bad pixels among the top `count` by confidence, each pixel weighed by the share of its tie
// group the selection takes: O(n^2), no sorting, no groups.
double brute_bad_among_top(const std::vector<double>& confidence, const std::vector<bool>& bad,
                           double count) {
  double sum = 0.0;
  for (std::size_t i = 0; i < confidence.size(); ++i) {
    long above = 0, ties = 0;
    for (double c : confidence) {
      above += c > confidence[i];
      ties += c == confidence[i];
    }
    const double share = std::clamp((count - static_cast<double>(above)) / ties, 0.0, 1.0);
    sum += bad[i] ? share : 0.0;
  }
  return sum;
}

std::vector<double> brute_curve(const std::vector<double>& confidence, const std::vector<bool>& bad,
                                int steps) {
  std::vector<double> out;
  const double n = static_cast<double>(confidence.size());
  for (int i = 1; i <= steps; ++i) {
    const double count = n * i / steps;
    out.push_back(brute_bad_among_top(confidence, bad, count) / count);
  }
  return out;
}

// Random pixels: confidences from a few levels (many ties), errors partly on a grid (ties in
// the oracle's ranking too, some exactly at the 1 px threshold) and partly continuous.
std::vector<ScoredEstimate> random_pixels(std::mt19937_64& rng, int n, int levels) {
  std::uniform_int_distribution<int> level(0, levels - 1);
  std::uniform_int_distribution<int> grid(0, 8);
  std::uniform_real_distribution<double> real(0.0, 4.0);
  std::bernoulli_distribution on_grid(0.5);
  // Confidence and error loosely related, as in a real matcher.
  std::vector<ScoredEstimate> p(static_cast<std::size_t>(n));
  for (auto& s : p) {
    s.confidence = level(rng);
    const double e = on_grid(rng) ? 0.25 * grid(rng) : real(rng);
    s.abs_error = e * (1.5 - s.confidence / levels);
  }
  return p;
}

TEST(Sparsification, MatchesItsBruteForceTwin) {
  std::mt19937_64 rng(stereowalk::test::test_seed(20240601));
  std::uniform_int_distribution<int> size(1, 300), levels(1, 12), steps(1, 25);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = trial < 5 ? trial + 1 : size(rng);
    const std::vector<ScoredEstimate> pixels = random_pixels(rng, n, levels(rng));
    std::vector<double> confidence, neg_error;
    std::vector<bool> bad;
    for (const auto& p : pixels) {
      confidence.push_back(p.confidence);
      neg_error.push_back(-p.abs_error);
      bad.push_back(p.abs_error > 1.0);
    }
    const int k = trial % 3 == 0 ? eval::kSparsificationSteps : steps(rng);
    const eval::Sparsification s = eval::sparsify(pixels, k);
    const std::vector<double> want = brute_curve(confidence, bad, k);
    const std::vector<double> want_oracle = brute_curve(neg_error, bad, k);
    ASSERT_EQ(s.curve.size(), static_cast<std::size_t>(k));
    EXPECT_EQ(s.pixels, n);
    double area = 0.0, oracle_area = 0.0;
    for (int i = 0; i < k; ++i) {
      EXPECT_NEAR(s.fraction[i], (i + 1.0) / k, 1e-15);
      EXPECT_NEAR(s.curve[i], want[i], 1e-12) << "trial " << trial << " q " << s.fraction[i];
      EXPECT_NEAR(s.oracle[i], want_oracle[i], 1e-12)
          << "trial " << trial << " q " << s.fraction[i];
      area += want[i] / k;
      oracle_area += want_oracle[i] / k;
    }
    EXPECT_NEAR(s.area, area, 1e-12);
    EXPECT_NEAR(s.oracle_area, oracle_area, 1e-12);
    // Any count, fractional ones included.
    const ConfidenceRanking ranking(confidence, bad);
    std::uniform_real_distribution<double> count(0.0, n);
    for (int j = 0; j < 10; ++j) {
      const double c = j == 0 ? static_cast<double>(n) : count(rng);
      EXPECT_NEAR(ranking.bad_among_top(c), brute_bad_among_top(confidence, bad, c), 1e-9)
          << "trial " << trial << " count " << c;
    }
    if (testing::Test::HasFailure()) return;
  }
}

TEST(Sparsification, OracleIsNeverAboveTheCurve) {
  std::mt19937_64 rng(stereowalk::test::test_seed(77));
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<ScoredEstimate> pixels = random_pixels(rng, 1 + trial * 7, 1 + trial % 9);
    const eval::Sparsification s = eval::sparsify(pixels);
    for (std::size_t i = 0; i < s.curve.size(); ++i)
      ASSERT_LE(s.oracle[i], s.curve[i] + 1e-12) << "trial " << trial << " q " << s.fraction[i];
    ASSERT_LE(s.oracle_area, s.area + 1e-12) << "trial " << trial;
    // Every pixel is taken at q = 1: both curves end at the overall bad rate.
    long bad = 0;
    for (const auto& p : pixels) bad += p.abs_error > 1.0;
    EXPECT_NEAR(s.curve.back(), double(bad) / pixels.size(), 1e-12);
    EXPECT_NEAR(s.oracle.back(), s.curve.back(), 1e-12);
  }
}

TEST(Sparsification, DoesNotDependOnPixelOrder) {
  std::mt19937_64 rng(stereowalk::test::test_seed(5));
  std::vector<ScoredEstimate> pixels = random_pixels(rng, 1000, 4);
  const eval::Sparsification a = eval::sparsify(pixels);
  std::shuffle(pixels.begin(), pixels.end(), rng);
  const eval::Sparsification b = eval::sparsify(pixels);
  EXPECT_EQ(a.curve, b.curve);
  EXPECT_EQ(a.oracle, b.oracle);
}

TEST(Sparsification, ATieGroupCutInTwoTakesItsMeanRate) {
  // Confidences 9, 5, 5, 5, 5, 1: the first pixel good, the 5s one bad in four, the last bad.
  const std::vector<double> c = {5, 9, 5, 1, 5, 5};
  const std::vector<bool> bad = {true, false, false, true, false, false};
  const ConfidenceRanking r(c, bad);
  EXPECT_EQ(r.size(), 6);
  EXPECT_DOUBLE_EQ(r.bad_among_top(1), 0.0);
  EXPECT_DOUBLE_EQ(r.bad_among_top(3), 0.5);   // two of the four 5s: half a bad pixel
  EXPECT_DOUBLE_EQ(r.bad_among_top(5), 1.0);
  EXPECT_DOUBLE_EQ(r.bad_among_top(5.5), 1.5);
  EXPECT_DOUBLE_EQ(r.bad_among_top(6), 2.0);
  EXPECT_DOUBLE_EQ(r.bad_among_top(60), 2.0);  // clamped
  EXPECT_DOUBLE_EQ(r.bad_rate_of_top(3), 0.5 / 3);
  EXPECT_TRUE(std::isnan(r.bad_rate_of_top(0)));
}

TEST(Sparsification, EmptyGivesNaN) {
  const eval::Sparsification s = eval::sparsify({});
  EXPECT_EQ(s.pixels, 0);
  ASSERT_EQ(s.curve.size(), 20u);
  EXPECT_TRUE(std::isnan(s.curve[0]));
  EXPECT_TRUE(std::isnan(s.area));
  EXPECT_THROW(ConfidenceRanking({1.0, std::nan("")}, {false, false}), std::invalid_argument);
  EXPECT_THROW(ConfidenceRanking({1.0}, {false, true}), std::invalid_argument);
}

TEST(Sparsification, EngineConfidenceRanksValidFirstThenReliability) {
  using stereowalk::hls::kFlagAmbiguous;
  using stereowalk::hls::kFlagValid;
  EXPECT_GT(eval::engine_confidence(kFlagValid, 0), eval::engine_confidence(kFlagAmbiguous, 255));
  EXPECT_GT(eval::engine_confidence(kFlagValid, 31), eval::engine_confidence(kFlagValid, 30));
  EXPECT_GT(eval::engine_confidence(0, 31), eval::engine_confidence(kFlagAmbiguous, 30));
}

TEST(Sparsification, EngineEstimatesAreTheScoredComputedPixels) {
  namespace hls = stereowalk::hls;
  hls::DisparityFrame f{stereowalk::Plane<std::uint16_t>(4, 2, 16 * 5),
                        stereowalk::Plane<std::uint8_t>(4, 2, 100),
                        stereowalk::Plane<std::uint8_t>(4, 2, hls::kFlagValid)};
  f.flags.at(0, 0) = hls::kFlagBorder;                         // no disparity
  f.flags.at(1, 0) = hls::kFlagRangeEdge;                      // no disparity
  f.flags.at(2, 0) = hls::kFlagAmbiguous;                      // a disparity, not valid
  f.reliability.at(2, 0) = 200;
  stereowalk::Plane<float> truth(4, 2, 5.5f);
  truth.at(3, 0) = std::numeric_limits<float>::infinity();     // unknown
  truth.at(0, 1) = 70.0f;                                      // beyond the range
  stereowalk::Plane<std::uint8_t> mask(4, 2, 255);
  mask.at(1, 1) = 0;                                           // not scored
  const auto e = eval::engine_estimates(f, truth, mask, 63.0f);
  ASSERT_EQ(e.size(), 3u);  // (2,0), (2,1), (3,1)
  EXPECT_DOUBLE_EQ(e[0].confidence, 200.0);
  EXPECT_DOUBLE_EQ(e[0].abs_error, 0.5);
  EXPECT_DOUBLE_EQ(e[1].confidence, 356.0);
  EXPECT_DOUBLE_EQ(e[2].confidence, 356.0);
}

}  // namespace
