// rtl/stereo_rsqrt.sv against hls::rsqrt: every variance below 2^22, a stride through the rest
// of the 30-bit range, and every value next to a power of two; bubbles in the valid stream.
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "Vstereo_rsqrt.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/fixed_point.hpp"

namespace {

namespace hls = stereowalk::hls;
using stereowalk::rtl_test::Sim;

constexpr int kLatency = 2;
constexpr std::uint32_t kVarianceEnd = 1u << 30;

struct Pending {
  std::uint32_t variance;
  std::uint64_t cycle;
};

// Streams the variances through the RTL (a bubble now and then) and compares every result.
// Returns the number checked.
std::uint64_t run(const std::vector<std::uint32_t>& variances, std::uint64_t seed) {
  Sim<Vstereo_rsqrt> sim(seed);
  auto& io = sim.io();
  std::mt19937_64 rng(seed);
  std::deque<Pending> pending;
  std::uint64_t cycle = 0, checked = 0;
  int failures = 0;
  std::size_t next = 0;
  while (next < variances.size() || !pending.empty()) {
    const bool send = next < variances.size() && (rng() % 8 != 0);
    io.valid_i = send;
    io.flush_i = 0;
    // Bubbles carry garbage that must not come out.
    io.variance_i =
        send ? variances[next] : static_cast<std::uint32_t>(rng()) & (kVarianceEnd - 1);
    io.side_i = io.variance_i;
    if (send) pending.push_back({variances[next++], cycle});
    sim.clock();
    ++cycle;
    if (!io.valid_o) continue;
    if (pending.empty()) {
      ADD_FAILURE() << "valid_o without an input at cycle " << cycle;
      return checked;
    }
    const Pending p = pending.front();
    pending.pop_front();
    const hls::Rsqrt want = hls::rsqrt(p.variance);
    const int got_exp = stereowalk::rtl_test::sign_extend(
        io.exponent_o, stereowalk::rtl_test::rsqrt_exponent_bits());
    const bool ok = cycle - p.cycle == kLatency && io.side_o == p.variance &&
                    io.mantissa_o == want.mantissa && got_exp == want.exponent;
    if (!ok && ++failures <= 10)
      ADD_FAILURE() << "variance " << p.variance << ": latency " << cycle - p.cycle
                    << " tag " << io.side_o << " mantissa " << io.mantissa_o << " exponent "
                    << got_exp << ", model " << want.mantissa << " " << int{want.exponent};
    ++checked;
  }
  EXPECT_EQ(failures, 0);
  return checked;
}

TEST(Rsqrt, ExhaustiveBelow2To22) {
  std::vector<std::uint32_t> v(1u << 22);
  for (std::uint32_t i = 0; i < v.size(); ++i) v[i] = i;
  EXPECT_EQ(run(v, stereowalk::rtl_test::test_seed(1)), v.size());
}

TEST(Rsqrt, StrideAndPowersOfTwoUpTo2To30) {
  std::vector<std::uint32_t> v;
  for (std::uint32_t x = 1u << 22; x < kVarianceEnd; x += 251) v.push_back(x);
  for (int b = 1; b <= 30; ++b)
    for (int delta = -3; delta <= 3; ++delta) {
      const std::int64_t x = (std::int64_t{1} << b) + delta;
      if (x >= 0 && x < kVarianceEnd) v.push_back(static_cast<std::uint32_t>(x));
    }
  v.push_back(kVarianceEnd - 1);
  EXPECT_EQ(run(v, stereowalk::rtl_test::test_seed(2)), v.size());
}

}  // namespace
