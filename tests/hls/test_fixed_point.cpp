// The fixed-point stage functions against exact arithmetic, exhaustively where the input space
// allows.
#include <gtest/gtest.h>

#include "../common/test_seed.hpp"

#include <cmath>
#include <cstdint>
#include <random>

#include "stereowalk/hls/fixed_point.hpp"

namespace stereowalk::hls {
namespace {

TEST(FixedPoint, RsqrtLutIsFloorOfExactValue) {
  for (std::uint32_t vn = kRsqrtIndexMin; vn < kRsqrtIndexEnd; ++vn) {
    const std::uint64_t q = kRsqrtLut[vn];
    if (vn == kRsqrtIndexMin) {
      EXPECT_EQ(q, kRsqrtLutMax);  // the saturated entry
      continue;
    }
    // q = floor(2^21 / sqrt(vn)) exactly: q^2 vn <= 2^42 < (q+1)^2 vn
    EXPECT_LE(q * q * vn, std::uint64_t{1} << 42) << vn;
    EXPECT_GT((q + 1) * (q + 1) * vn, std::uint64_t{1} << 42) << vn;
  }
}

TEST(FixedPoint, RsqrtRelativeErrorBelowTableResolution) {
  // Exhaustive over 1..2^22, then every 97th value up to 2^30.
  double worst = 0.0;
  auto check = [&](std::uint32_t v) {
    const Rsqrt r = rsqrt(v);
    ASSERT_GE(r.exponent, -5);
    ASSERT_LE(r.exponent, 9);
    const double approx = r.mantissa * std::ldexp(1.0, -(kRsqrtLutFracBits + r.exponent));
    const double exact = 1.0 / std::sqrt(double(v));
    worst = std::max(worst, std::abs(approx / exact - 1.0));
  };
  for (std::uint32_t v = 1; v <= (1u << 22); ++v) check(v);
  for (std::uint32_t v = (1u << 22); v < (1u << 30); v += 97) check(v);
  check((1u << 30) - 1);
  // Truncating v to 12 significant bits costs at most 2^-11 relative (half of it in 1/sqrt),
  // the table's floor 2^-15.
  EXPECT_LT(worst, std::ldexp(1.0, -11) + std::ldexp(1.0, -15));
  EXPECT_EQ(rsqrt(0).mantissa, 0);
}

TEST(FixedPoint, ScoreOfPerfectMatchIsOne) {
  // Identical windows: cov = var, so NCC = 1 up to the table's rounding.
  for (std::uint32_t var : {48u, 1000u, 123456u, 9999999u, (1u << 30) - 1}) {
    const Rsqrt r = rsqrt(var);
    const std::int32_t s = unit_score(static_cast<std::int32_t>(var), right_scale(r));
    const std::int32_t c = normalized_score(s, r);
    EXPECT_NEAR(c, kScoreOne, 16) << var;
    EXPECT_LE(c, kScoreOne);
  }
}

TEST(FixedPoint, NormalizedScoreMatchesNccWithinStatedBound) {
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  std::mt19937_64 rng(seed);
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::uniform_int_distribution<std::uint32_t> var_dist(1, (1u << 30) - 1);
  std::uniform_real_distribution<double> rho_dist(-1.0, 1.0);
  for (int i = 0; i < 200000; ++i) {
    const std::uint32_t vl = var_dist(rng) >> (rng() % 20);
    const std::uint32_t vr = var_dist(rng) >> (rng() % 20);
    if (vl == 0 || vr == 0) continue;
    const double rho = rho_dist(rng);
    const auto cov = static_cast<std::int32_t>(rho * std::sqrt(double(vl) * double(vr)));
    const double exact = cov / std::sqrt(double(vl) * double(vr));
    const std::int32_t s = unit_score(cov, right_scale(rsqrt(vr)));
    const std::int32_t c = normalized_score(s, rsqrt(vl));
    // Two look-ups (2^-11 each), two floors (1 LSB of Q1.14 + 2^-15 relative).
    EXPECT_NEAR(c / double(kScoreOne), exact, 2.2 * std::ldexp(1.0, -11) + 2.0 / kScoreOne)
        << "vl " << vl << " vr " << vr << " cov " << cov;
  }
}

TEST(FixedPoint, UnitScoreIsFloorOfExactProduct) {
  // The per-disparity shift is folded into right_scale: floor(cov*m/2^15) must equal
  // floor(cov*mantissa / 2^(exponent+6)) for every exponent.
  std::mt19937 rng(7);
  for (int e = -5; e <= 9; ++e)
    for (int i = 0; i < 20000; ++i) {
      const std::uint16_t mant = static_cast<std::uint16_t>(32768 + rng() % 32768);
      const auto cov = static_cast<std::int32_t>(rng() % (1u << 31)) - (1 << 30);
      const Rsqrt r{mant, static_cast<std::int8_t>(e)};
      const std::int64_t p = std::int64_t{cov} * mant;
      const std::int64_t expect = e + 6 >= 0 ? (p >> (e + 6)) : (p << -(e + 6));
      const std::int64_t got = unit_score(cov, right_scale(r));
      if (std::abs(expect) < (std::int64_t{1} << 31)) {
        ASSERT_EQ(got, expect) << e << " " << cov;
      }
    }
}

TEST(FixedPoint, SubpixelOffsetIsRoundedEquiangularFit) {
  // Exhaustive over all peak triples with scores in a small range.
  for (int cm = -64; cm <= 64; ++cm)
    for (int c0 = -64; c0 <= 64; ++c0)
      for (int cp = -64; cp <= 64; ++cp) {
        if (c0 < cm || c0 < cp) continue;  // only peaks reach this stage
        const int den = c0 - std::min(cm, cp);
        const std::int32_t got = subpixel_offset16(cm, c0, cp);
        if (den == 0) {
          ASSERT_EQ(got, 0);
          continue;
        }
        const double exact = 16.0 * (cp - cm) / (2.0 * den);
        const double rounded = std::copysign(std::floor(std::abs(exact) + 0.5), exact);
        ASSERT_EQ(got, static_cast<std::int32_t>(rounded)) << cm << " " << c0 << " " << cp;
        ASSERT_LE(std::abs(got), 8);
      }
}

TEST(FixedPoint, ReliabilityScales) {
  EXPECT_EQ(texture_reliability(0, kScoreOne), 0);
  EXPECT_EQ(texture_reliability(kScoreOne / 2, kScoreOne), 255);
  EXPECT_EQ(texture_reliability(kScoreOne / 4, kScoreOne), 128);
  EXPECT_EQ(texture_reliability(kScoreOne, -kScoreOne), 0);  // negative peak: no texture credit
  EXPECT_EQ(texture_reliability(2 * kScoreOne, kScoreOne), 255);
  EXPECT_EQ(ambiguity_reliability(0), 0);
  EXPECT_EQ(ambiguity_reliability(kScoreOne / 10), (kScoreOne / 10) >> 5);
  EXPECT_EQ(ambiguity_reliability(2 * kScoreOne), 255);
}

}  // namespace
}  // namespace stereowalk::hls
