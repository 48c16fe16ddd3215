// rtl/stereo_pixel_finish.sv against hls::finish_pixel, every output bit: millions of random
// peak-consistent inputs (NoPeak seconds, ties, range edges, short ranges, flat and
// threshold-straddling variances, saturating scores, random registers), then every pixel of
// Middlebury pairs, whose peak search is recomputed here and held to compute_disparity's frame.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "Vstereo_pixel_finish.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/fixed_point.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/io/image_io.hpp"

namespace {

namespace hls = stereowalk::hls;
using stereowalk::rtl_test::Sim;

constexpr int kLatency = 5;
constexpr std::uint32_t kVarianceEnd = 1u << 30;

struct Case {
  hls::PeakSearch peak;
  int last_d = 0;
  std::uint32_t variance_l = 0;
  std::uint32_t texture_min = 0;
  hls::EngineParams params{};
};

std::string describe(const Case& c) {
  std::ostringstream o;
  o << "best " << c.peak.best << " minus " << c.peak.best_minus << " plus " << c.peak.best_plus
    << " second " << c.peak.second << " best_d " << c.peak.best_d << " last_d " << c.last_d
    << " var " << c.variance_l << " tex_min " << c.texture_min << " disp "
    << int{c.params.disp_min}
    << ".." << int{c.params.disp_max} << " score_min " << int{c.params.score_min} << " amb_min "
    << int{c.params.ambiguity_min} << " rel_min " << int{c.params.reliability_min};
  return o.str();
}

// Streams the cases through the RTL, one per clock with random bubbles (whose garbage inputs
// must not come out), and checks the latency. Returns the outputs in order.
class Bench {
 public:
  explicit Bench(std::uint64_t seed) : sim_(seed), rng_(seed ^ 0x9e3779b97f4a7c15ull) {}

  std::vector<hls::PixelOut> run(const std::vector<Case>& cases) {
    std::vector<hls::PixelOut> out;
    out.reserve(cases.size());
    std::deque<std::uint64_t> issued;
    std::size_t next = 0;
    auto& io = sim_.io();
    while (next < cases.size() || !issued.empty()) {
      const bool send = next < cases.size() && rng_() % 16 != 0;
      io.flush_i = 0;
      if (send) {
        drive(cases[next]);
        io.user_i = static_cast<std::uint32_t>(next++ & 0xffff);  // the pixel's tag
        issued.push_back(cycle_);
      } else {
        drive_garbage();
      }
      io.valid_i = send;
      sim_.clock();
      ++cycle_;
      if (!io.valid_o) continue;
      if (issued.empty() || cycle_ - issued.front() != kLatency) {
        ADD_FAILURE() << "valid_o at cycle " << cycle_ << " does not follow an input by "
                      << kLatency << " clocks";
        return out;
      }
      issued.pop_front();
      if (io.user_o != (out.size() & 0xffff)) {
        ADD_FAILURE() << "user_o " << io.user_o << " at output " << out.size();
        return out;
      }
      out.push_back({static_cast<std::uint16_t>(io.disparity16_o),
                     static_cast<std::uint8_t>(io.reliability_o),
                     static_cast<std::uint8_t>(io.flags_o)});
    }
    return out;
  }

 private:
  void drive(const Case& c) {
    auto& io = sim_.io();
    io.best_i = static_cast<std::uint32_t>(c.peak.best);
    io.best_minus_i = static_cast<std::uint32_t>(c.peak.best_minus);
    io.best_plus_i = static_cast<std::uint32_t>(c.peak.best_plus);
    io.second_i = static_cast<std::uint32_t>(c.peak.second);
    io.best_d_i = static_cast<std::uint8_t>(c.peak.best_d);
    io.last_d_i = static_cast<std::uint8_t>(c.last_d);
    io.variance_l_i = c.variance_l;
    io.texture_var_min_i = c.texture_min;
    io.disp_min_i = c.params.disp_min;
    io.disp_max_i = c.params.disp_max;
    io.score_min_i = c.params.score_min;
    io.ambiguity_min_i = c.params.ambiguity_min;
    io.reliability_min_i = c.params.reliability_min;
  }
  void drive_garbage() {
    auto& io = sim_.io();
    io.user_i = static_cast<std::uint32_t>(rng_() & 0xffff);
    io.best_i = static_cast<std::uint32_t>(rng_());
    io.best_minus_i = static_cast<std::uint32_t>(rng_());
    io.best_plus_i = static_cast<std::uint32_t>(rng_());
    io.second_i = static_cast<std::uint32_t>(rng_());
    io.best_d_i = static_cast<std::uint8_t>(rng_() % hls::kMaxDisparities);
    io.last_d_i = static_cast<std::uint8_t>(rng_() % hls::kMaxDisparities);
    io.variance_l_i = static_cast<std::uint32_t>(rng_() % kVarianceEnd);
    io.texture_var_min_i = static_cast<std::uint32_t>(rng_() % kVarianceEnd);
    io.disp_min_i = static_cast<std::uint8_t>(rng_() % hls::kMaxDisparities);
    io.disp_max_i = static_cast<std::uint8_t>(rng_() % hls::kMaxDisparities);
    io.score_min_i = static_cast<std::uint8_t>(rng_());
    io.ambiguity_min_i = static_cast<std::uint8_t>(rng_());
    io.reliability_min_i = static_cast<std::uint8_t>(rng_());
  }

  Sim<Vstereo_pixel_finish> sim_;
  std::mt19937_64 rng_;
  std::uint64_t cycle_ = 0;
};

// Runs the cases through the RTL and compares each output with the model. Returns mismatches.
int compare(Bench& bench, const std::vector<Case>& cases, std::vector<hls::PixelOut>* rtl_out,
            int& reported) {
  const std::vector<hls::PixelOut> got = bench.run(cases);
  EXPECT_EQ(got.size(), cases.size());
  int mismatches = 0;
  for (std::size_t i = 0; i < std::min(got.size(), cases.size()); ++i) {
    const Case& c = cases[i];
    const hls::PixelOut want =
        hls::finish_pixel(c.peak, c.last_d, c.variance_l, c.texture_min, c.params);
    if (got[i] == want) continue;
    ++mismatches;
    if (++reported <= 10)
      ADD_FAILURE() << describe(c) << "\n  rtl: disparity16 " << got[i].disparity16
                    << " reliability " << int{got[i].reliability} << " flags "
                    << int{got[i].flags} << "\n  model: disparity16 " << want.disparity16
                    << " reliability " << int{want.reliability} << " flags " << int{want.flags};
  }
  if (rtl_out != nullptr) *rtl_out = got;
  return mismatches;
}

// ---- Random peak-consistent inputs ----------------------------------------------------------
class CaseGenerator {
 public:
  explicit CaseGenerator(std::uint64_t seed) : rng_(seed) {}

  Case next() {
    Case c;
    c.params = random_params();
    const int window = 5 + 2 * uniform(0, 3);
    c.texture_min = hls::texture_variance_threshold(
        window, static_cast<std::uint8_t>(chance(50) ? uniform(0, 12) : uniform(0, 255)));
    const int dmin = c.params.disp_min, dmax = c.params.disp_max;
    c.last_d = chance(70) ? dmax : uniform(0, dmax);  // truncated near the left edge
    if (c.last_d >= dmin) {
      const int r = uniform(0, 99);
      c.peak.best_d = r < 15 ? dmin : r < 30 ? c.last_d : uniform(dmin, c.last_d);
    } else {
      c.peak.best_d = uniform(0, hls::kMaxDisparities - 1);
    }
    c.variance_l = random_variance(c.texture_min);
    random_scores(c);
    return c;
  }

 private:
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double real(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  bool chance(int percent) { return uniform(0, 99) < percent; }
  std::uint8_t byte_biased(int small) {
    return static_cast<std::uint8_t>(chance(50) ? uniform(0, small) : uniform(0, 255));
  }

  hls::EngineParams random_params() {
    hls::EngineParams p{};
    if (chance(10)) {  // anything, including disp_max < disp_min + 2 (all border)
      p.disp_min = static_cast<std::uint8_t>(uniform(0, hls::kMaxDisparities - 1));
      p.disp_max = static_cast<std::uint8_t>(uniform(0, hls::kMaxDisparities - 1));
    } else {
      p.disp_min =
          static_cast<std::uint8_t>(chance(30) ? 0 : uniform(0, hls::kMaxDisparities - 3));
      p.disp_max = static_cast<std::uint8_t>(uniform(p.disp_min + 2, hls::kMaxDisparities - 1));
    }
    p.texture_min = 0;  // enters through texture_min (the threshold variance) only
    p.score_min = byte_biased(60);
    p.ambiguity_min = byte_biased(40);
    p.reliability_min = byte_biased(40);
    return p;
  }

  std::uint32_t random_variance(std::uint32_t threshold) {
    const int r = uniform(0, 99);
    if (r < 5) return 0;
    if (r < 12) {  // straddling the texture threshold
      const std::int64_t v = std::int64_t{threshold} + uniform(-2, 2);
      return static_cast<std::uint32_t>(std::clamp<std::int64_t>(v, 0, kVarianceEnd - 1));
    }
    const int bits = uniform(1, 30);
    const std::uint32_t top = 1u << (bits - 1);
    return top | (static_cast<std::uint32_t>(rng_()) & (top - 1));
  }

  static std::int32_t to_score(double x) {
    return static_cast<std::int32_t>(std::clamp(std::floor(x), -2147483648.0, 2147483647.0));
  }
  // A score at or below `best` (INT32_MIN allowed).
  std::int32_t below(std::int32_t best, double scale) {
    if (chance(5)) return best;  // tie
    const double delta = real(0.0, 1.0) * real(0.0, 1.0) * scale;
    return to_score(std::min<double>(best, best - delta));
  }

  void random_scores(Case& c) {
    hls::PeakSearch& p = c.peak;
    const int mode = uniform(0, 99);
    double scale = 0;
    if (mode < 70) {
      // Realistic: score = NCC * sqrt(V_L) * 2^15, NCC a little beyond +-1 now and then.
      scale = std::sqrt(static_cast<double>(std::max<std::uint32_t>(c.variance_l, 1))) * 32768.0;
      if (chance(20)) scale *= real(0.0, 1.0);
      p.best = to_score(real(-1.1, 1.15) * scale);
      scale *= chance(20) ? 2.0 : 0.6;
    } else if (mode < 90) {
      // Anything in 32 bits.
      p.best = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng_()));
      scale = 4294967296.0;
    } else {
      p.best = uniform(-3000, 3000);
      scale = uniform(0, 3000);
    }
    p.best_minus = below(p.best, scale);
    p.best_plus = below(p.best, scale);
    const int s = uniform(0, 99);
    p.second = s < 25 ? hls::kNoPeak : below(p.best, s < 60 ? scale * 0.2 : scale);
    // At a range end the model passes "no neighbour" there (either way it is unused).
    if (p.best_d == c.params.disp_min && chance(80)) p.best_minus = hls::kNoPeak;
    if (p.best_d == c.last_d && chance(80)) p.best_plus = hls::kNoPeak;
  }

  std::mt19937_64 rng_;
};

TEST(PixelFinish, RandomInputsMatchTheModel) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(20261214);
  CaseGenerator gen(seed);
  Bench bench(seed);
  constexpr int kBatches = 4;
  constexpr int kBatchSize = 1 << 20;
  int mismatches = 0, reported = 0;
  std::vector<Case> cases(kBatchSize);
  std::vector<hls::PixelOut> out;
  // Coverage: every flag bit, every sub-pixel offset, both reliability saturations.
  std::vector<long> flag_count(8, 0), offset_count(2 * (1 << hls::kSubpixelBits) + 1, 0);
  long rel_max = 0, rel_mid = 0;
  for (int b = 0; b < kBatches; ++b) {
    for (Case& c : cases) c = gen.next();
    mismatches += compare(bench, cases, &out, reported);
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (int f = 0; f < 8; ++f) flag_count[f] += (out[i].flags >> f) & 1;
      if ((out[i].flags & (hls::kFlagBorder | hls::kFlagRangeEdge)) == 0)
        ++offset_count[out[i].disparity16 - (cases[i].peak.best_d << hls::kSubpixelBits) +
                       (1 << hls::kSubpixelBits)];
      rel_max += out[i].reliability == 255;
      rel_mid += out[i].reliability > 0 && out[i].reliability < 255;
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << kBatches * kBatchSize << " pixels";
  std::cout << "flag bits set (bit 0..6):";
  for (int f = 0; f < 7; ++f) {
    std::cout << ' ' << flag_count[f];
    EXPECT_GT(flag_count[f], 0) << "flag bit " << f << " never set";
  }
  std::cout << "\nreliability 255: " << rel_max << ", 1..254: " << rel_mid << "\n";
  EXPECT_GT(rel_max, 0);
  EXPECT_GT(rel_mid, 0);
  const int half = 1 << (hls::kSubpixelBits - 1);
  for (int o = -half; o <= half; ++o)
    EXPECT_GT(offset_count[o + (1 << hls::kSubpixelBits)], 0) << "offset " << o << " never seen";
}

// ---- Real frames ------------------------------------------------------------------------------
// The peak search of every pixel, as hls::compute_disparity_direct defines it (window sums by
// summed-area tables; exact integers, so the same bits).
std::vector<Case> frame_cases(const stereowalk::Plane<std::uint8_t>& left,
                              const stereowalk::Plane<std::uint8_t>& right,
                              const hls::EngineParams& params, int window,
                              std::vector<std::pair<int, int>>& where) {
  const int w = left.width(), h = left.height(), r = window / 2;
  const auto n = static_cast<std::uint32_t>(window * window);
  const std::size_t sw = static_cast<std::size_t>(w) + 1;
  auto table = [&](auto value) {  // summed-area table of value(x, y)
    std::vector<std::uint64_t> t(sw * static_cast<std::size_t>(h + 1), 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        t[(y + 1) * sw + x + 1] = value(x, y) + t[y * sw + x + 1] + t[(y + 1) * sw + x] -
                                  t[y * sw + x];
    return t;
  };
  auto box = [&](const std::vector<std::uint64_t>& t, int cx, int cy) {
    const std::size_t x0 = cx - r, x1 = cx + r + 1, y0 = cy - r, y1 = cy + r + 1;
    return static_cast<std::uint32_t>(t[y1 * sw + x1] - t[y0 * sw + x1] - t[y1 * sw + x0] +
                                      t[y0 * sw + x0]);
  };
  const auto sum_l = table([&](int x, int y) { return std::uint64_t{left.at(x, y)}; });
  const auto sq_l =
      table([&](int x, int y) { return std::uint64_t{left.at(x, y)} * left.at(x, y); });
  const auto sum_r = table([&](int x, int y) { return std::uint64_t{right.at(x, y)}; });
  const auto sq_r =
      table([&](int x, int y) { return std::uint64_t{right.at(x, y)} * right.at(x, y); });
  std::vector<std::vector<std::uint64_t>> cross(hls::kMaxDisparities);
  for (int d = params.disp_min; d <= params.disp_max; ++d)
    cross[d] = table([&](int x, int y) {
      return x >= d ? std::uint64_t{left.at(x, y)} * right.at(x - d, y) : 0;
    });
  const std::uint32_t texture_min = hls::texture_variance_threshold(window, params.texture_min);
  std::vector<Case> cases;
  std::vector<std::int32_t> score(hls::kMaxDisparities);
  for (int y = r; y < h - r; ++y)
    for (int x = r; x < w - r; ++x) {
      Case c;
      c.params = params;
      c.texture_min = texture_min;
      c.last_d = std::min<int>(params.disp_max, x - r);
      const std::uint32_t sl = box(sum_l, x, y);
      c.variance_l = hls::window_variance(n, sl, box(sq_l, x, y));
      for (int d = params.disp_min; d <= c.last_d; ++d) {
        const std::uint32_t sr = box(sum_r, x - d, y);
        const hls::Rsqrt rr = hls::rsqrt(hls::window_variance(n, sr, box(sq_r, x - d, y)));
        score[d] = hls::unit_score(hls::window_covariance(n, box(cross[d], x, y), sl, sr),
                                   hls::right_scale(rr));
      }
      auto local_max = [&](int d) {
        return (d == params.disp_min || score[d] > score[d - 1]) &&
               (d == c.last_d || score[d] >= score[d + 1]);
      };
      hls::PeakSearch& p = c.peak;
      for (int d = params.disp_min; d <= c.last_d; ++d)
        if (local_max(d) && score[d] > p.best) {
          p.best = score[d];
          p.best_d = d;
          p.best_minus = d > params.disp_min ? score[d - 1] : hls::kNoPeak;
          p.best_plus = d < c.last_d ? score[d + 1] : hls::kNoPeak;
        }
      for (int d = params.disp_min; d <= c.last_d; ++d)
        if (local_max(d) && d != p.best_d) p.second = std::max(p.second, score[d]);
      cases.push_back(c);
      where.emplace_back(x, y);
    }
  return cases;
}

void check_frame(const std::string& name, const hls::EngineParams& params) {
  SCOPED_TRACE(name);
  const std::filesystem::path dir =
      std::filesystem::path(STEREOWALK_TEST_DATA) / "middlebury" / name;
  const auto pick = [&](const char* stem) {
    const auto png = dir / (std::string(stem) + ".png");
    return std::filesystem::exists(png) ? png : dir / (std::string(stem) + ".ppm");
  };
  const stereowalk::Plane<std::uint8_t> left = stereowalk::io::read_luma(pick("left"));
  const stereowalk::Plane<std::uint8_t> right = stereowalk::io::read_luma(pick("right"));
  const int window = hls::kDefaultWindow;
  std::vector<std::pair<int, int>> where;
  const std::vector<Case> cases = frame_cases(left, right, params, window, where);
  Bench bench(stereowalk::rtl_test::test_seed(7));
  std::vector<hls::PixelOut> rtl;
  int reported = 0;
  EXPECT_EQ(compare(bench, cases, &rtl, reported), 0) << "of " << cases.size() << " pixels";
  ASSERT_EQ(rtl.size(), cases.size());
  // The recomputed peak search is the model's: the RTL's pixels are compute_disparity's frame.
  const hls::DisparityFrame frame = hls::compute_disparity(left, right, params, window);
  int differ = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto [x, y] = where[i];
    const hls::PixelOut model{frame.disparity16.at(x, y), frame.reliability.at(x, y),
                              frame.flags.at(x, y)};
    if (!(rtl[i] == model) && ++differ <= 5)
      ADD_FAILURE() << "pixel (" << x << ", " << y << ") differs from compute_disparity";
  }
  EXPECT_EQ(differ, 0);
  int valid = 0;
  for (const auto& p : rtl) valid += (p.flags & hls::kFlagValid) != 0;
  std::cout << name << ": " << cases.size() << " pixels, " << valid << " valid\n";
  EXPECT_GT(valid, 0);
}

TEST(PixelFinish, MiddleburyFramesMatchTheModel) {
  const hls::EngineParams defaults = hls::EngineParams::defaults();
  check_frame("tsukuba", defaults);
  hls::EngineParams dense = defaults;
  dense.disp_min = 4;
  dense.disp_max = 40;
  dense.texture_min = 2;
  dense.score_min = 0;
  dense.ambiguity_min = 2;
  dense.reliability_min = 0;
  check_frame("cones", dense);
}

}  // namespace
