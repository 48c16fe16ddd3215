// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_core.sv with rtl/stereo_input_sync.sv (tests/rtl/tb_stereo_core.sv) against
// hls::compute_disparity, pixel by pixel: synthetic stereo pairs, flat and saturated frames,
// random parameters per frame (the bank switch between back-to-back frames), random camera
// stalls, frames cut short, and garbage on idle inputs. The frame size and unit count are the
// -G parameters of the verilated test top (STEREOWALK_TB_*).
#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <verilated.h>

#include "Vtb_stereo_core.h"
#include "rtl_sim.hpp"
#include "stereowalk/hls/stereo_model.hpp"

namespace {

namespace hls = stereowalk::hls;
using Image = stereowalk::Plane<std::uint8_t>;

constexpr int kWidth = STEREOWALK_TB_WIDTH;
constexpr int kHeight = STEREOWALK_TB_HEIGHT;
constexpr int kWindow = STEREOWALK_TB_WINDOW;
constexpr int kPasses = 1;
constexpr int kReach = hls::window_reach(kWindow);

struct Pair {
  Image left{kWidth, kHeight};
  Image right{kWidth, kHeight};
};

// A textured left image and a right image shifted by a piecewise-constant disparity, with a
// little noise and a gain/offset difference: real correlation peaks, occlusions, sub-pixel
// positions (the shift changes across the image).
Pair synthetic_pair(std::mt19937_64& rng) {
  Pair p;
  std::uniform_int_distribution<int> pix(0, 255), noise(-3, 3);
  Image wide(kWidth + 80, kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < wide.width(); ++x) {
      const int smooth = (x > 0 ? wide.at(x - 1, y) : 128);
      wide.at(x, y) = static_cast<std::uint8_t>((pix(rng) + 3 * smooth) / 4);
    }
  const int d0 = static_cast<int>(rng() % 40) + 2, d1 = static_cast<int>(rng() % 60) + 1;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      p.left.at(x, y) = wide.at(x + 70, y);
      const int d = (x < kWidth / 2) ? d0 : d1;
      const int v = wide.at(std::clamp(x + 70 + d, 0, wide.width() - 1), y);
      p.right.at(x, y) = static_cast<std::uint8_t>(std::clamp(v * 9 / 8 - 5 + noise(rng), 0, 255));
    }
  // The right image is the left seen from further right: R(x) = L(x + d) ~ here the roles are
  // swapped so that L(x) matches R(x - d).
  std::swap(p.left, p.right);
  for (int y = 0; y < kHeight; ++y) {
    std::reverse(p.left.row(y), p.left.row(y) + kWidth);
    std::reverse(p.right.row(y), p.right.row(y) + kWidth);
  }
  return p;
}

Pair constant_pair(std::uint8_t l, std::uint8_t r) {
  Pair p;
  std::fill(p.left.data(), p.left.data() + p.left.size(), l);
  std::fill(p.right.data(), p.right.data() + p.right.size(), r);
  return p;
}

Pair noise_pair(std::mt19937_64& rng) {
  Pair p;
  for (std::size_t i = 0; i < p.left.size(); ++i) {
    p.left.data()[i] = static_cast<std::uint8_t>(rng());
    p.right.data()[i] = static_cast<std::uint8_t>(rng());
  }
  return p;
}

// Any legal set for the frame size: lo = DISP_OFFSET + DISP_MIN <= width - 2q - 3.
hls::EngineParams random_params(std::mt19937_64& rng) {
  hls::EngineParams p = hls::EngineParams::defaults();
  const int lo_max = kWidth - 2 * kReach - 3;
  do {
    p.disp_offset = static_cast<std::uint8_t>(rng() % 3 == 0 ? 0 : rng() % 64);
    p.disp_min = static_cast<std::uint8_t>(rng() % 20);
  } while (p.disp_offset + p.disp_min > lo_max);
  p.disp_max = static_cast<std::uint8_t>(std::min<unsigned>(63, p.disp_min + 2 + rng() % 62));
  p.uniqueness = static_cast<std::uint8_t>(rng() % 2 ? rng() % 64 : rng() % 256);
  p.lr_max_diff = static_cast<std::uint8_t>(rng() % 3 == 0 ? 63 : rng() % 4);
  p.reliability_min = static_cast<std::uint8_t>(rng() % 64);
  return p;
}

struct Result {
  std::uint16_t disparity16;
  std::uint8_t reliability;
  std::uint8_t flags;
};

// Drives the test top cycle by cycle: one camera (stalls, blanking, garbage while idle) and a
// collector of results.
class CoreBench {
 public:
  explicit CoreBench(std::uint64_t seed)
      : rng_(seed), context_(std::make_unique<VerilatedContext>()) {
    context_->randReset(2);
    context_->randSeed(static_cast<int>(seed & 0x7fffffff));
    top_ = std::make_unique<Vtb_stereo_core>(context_.get());
    top_->clk_i = 0;
    top_->rst_ni = 0;
    top_->enable_i = 1;
    top_->soft_reset_i = 0;
    idle();
    top_->eval();
    for (int i = 0; i < 3; ++i) clock();
    top_->rst_ni = 1;
    for (int i = 0; i < 3; ++i) clock();
  }
  ~CoreBench() { top_->final(); }

  void set_params(const hls::EngineParams& p, int mode = 0) {
    top_->mode_i = static_cast<std::uint8_t>(mode);
    top_->disp_offset_i = p.disp_offset;
    top_->disp_min_i = p.disp_min;
    top_->disp_max_i = p.disp_max;
    top_->uniqueness_i = p.uniqueness;
    top_->lr_max_diff_i = p.lr_max_diff;
    top_->reliability_min_i = p.reliability_min;
  }

  // Sends a frame (or its first `pixels` pixels); the parameter ports change to `next` a few
  // pixels in, once the frame start has reached the core (the frame must keep its own).
  void send(const Pair& f, double stall_prob, int line_blank, int pixels = kWidth * kHeight,
            const hls::EngineParams* next = nullptr) {
    std::bernoulli_distribution stall(stall_prob);
    for (int i = 0; i < pixels; ++i) {
      const int x = i % kWidth, y = i / kWidth;
      if (x == 0)
        for (int b = 0; b < line_blank; ++b) idle_clock();
      while (stall_prob > 0 && stall(rng_)) idle_clock();
      top_->cam_valid_i = 1;
      top_->cam_frame_start_i = i == 0;
      top_->cam_line_start_i = x == 0;
      top_->cam_left_i = f.left.at(x, y);
      top_->cam_right_i = f.right.at(x, y);
      for (;;) {
        top_->eval();
        const bool ready = top_->cam_ready_o;
        clock();
        if (ready) break;
      }
      if (i == 3 && next) set_params(*next);  // the frame start has reached the core
    }
  }
  // One valid pixel with the given markers.
  void send_marked(bool frame_start, bool line_start) {
    top_->cam_valid_i = 1;
    top_->cam_frame_start_i = frame_start;
    top_->cam_line_start_i = line_start;
    clock();
  }
  void idle_clock() {
    idle();
    clock();
  }
  // CTRL.SOFT_RESET: one clock high, as the register block pulses it.
  void soft_reset() {
    idle();
    top_->soft_reset_i = 1;
    clock();
    top_->soft_reset_i = 0;
  }
  void drain(int cycles = 400) {
    for (int i = 0; i < cycles * kPasses; ++i) idle_clock();
  }
  std::vector<Result> take_results() { return std::exchange(results_, {}); }
  std::uint64_t cycles() const { return cycles_; }
  int results_in_flush() const { return results_in_flush_; }
  Vtb_stereo_core& io() { return *top_; }

 private:
  void idle() {
    top_->cam_valid_i = 0;
    top_->cam_frame_start_i = rng_() & 1;
    top_->cam_line_start_i = rng_() & 1;
    top_->cam_left_i = rng_() & 0xff;
    top_->cam_right_i = rng_() & 0xff;
  }
  void clock() {
    top_->clk_i = 1;
    top_->eval();
    // A result while flush_o is high would be taken by the formatter as the new frame's.
    if (top_->result_valid_o && top_->flush_o) ++results_in_flush_;
    if (top_->result_valid_o) {
      const std::uint32_t r = top_->result_o;
      results_.push_back({static_cast<std::uint16_t>(r >> 16), static_cast<std::uint8_t>(r >> 8),
                          static_cast<std::uint8_t>(r)});
    }
    top_->clk_i = 0;
    top_->eval();
    ++cycles_;
  }

  std::mt19937_64 rng_;
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Vtb_stereo_core> top_;
  std::vector<Result> results_;
  std::uint64_t cycles_ = 0;
  int results_in_flush_ = 0;
};

// Compares the results of one frame (raster order over the computed pixels) with the model.
int compare(const std::vector<Result>& got, const Pair& f, const hls::EngineParams& params,
            const char* what) {
  const hls::DisparityFrame want = hls::compute_disparity(f.left, f.right, params, kWindow);
  const int r = kReach;
  const std::size_t expected = static_cast<std::size_t>(kWidth - 2 * r) * (kHeight - 2 * r);
  EXPECT_EQ(got.size(), expected) << what;
  int mismatches = 0;
  std::size_t i = 0;
  for (int y = r; y < kHeight - r; ++y)
    for (int x = r; x < kWidth - r; ++x, ++i) {
      if (i >= got.size()) return mismatches + 1;
      const Result& g = got[i];
      if (g.disparity16 == want.disparity16.at(x, y) && g.reliability == want.reliability.at(x, y) &&
          g.flags == want.flags.at(x, y))
        continue;
      if (++mismatches <= 5)
        ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") rtl " << g.disparity16 << "/"
                      << int{g.reliability} << "/" << int{g.flags} << " model "
                      << want.disparity16.at(x, y) << "/" << int{want.reliability.at(x, y)} << "/"
                      << int{want.flags.at(x, y)};
    }
  return mismatches;
}

TEST(RtlCore, MatchesModelOnSyntheticPairsWithStalls) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(31);
  std::mt19937_64 rng(seed);
  CoreBench bench(seed);
  for (int k = 0; k < 4; ++k) {
    const Pair f = synthetic_pair(rng);
    const hls::EngineParams p = k == 0 ? hls::EngineParams::defaults() : random_params(rng);
    bench.set_params(p);
    bench.send(f, k == 0 ? 0.0 : 0.05 * k, k % 2 == 0 ? 0 : 7);
    bench.drain();
    EXPECT_EQ(compare(bench.take_results(), f, p, "synthetic"), 0) << "frame " << k;
  }
}

TEST(RtlCore, MatchesModelOnFlatNoiseAndSaturatedFrames) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(32);
  std::mt19937_64 rng(seed);
  CoreBench bench(seed);
  const std::vector<std::pair<const char*, Pair>> frames = {
      {"black", constant_pair(0, 0)},      {"white", constant_pair(255, 255)},
      {"saturated", constant_pair(255, 0)}, {"noise", noise_pair(rng)},
      {"noise2", noise_pair(rng)}};
  for (const auto& [name, f] : frames) {
    const hls::EngineParams p = random_params(rng);
    bench.set_params(p);
    bench.send(f, 0.02, 3);
    bench.drain();
    EXPECT_EQ(compare(bench.take_results(), f, p, name), 0);
  }
}

// Back to back, each frame with its own parameters, set while the previous frame's last pixels
// are still in the pipeline and changed again to garbage a few pixels into each frame.
TEST(RtlCore, BackToBackFramesKeepTheirParameters) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(33);
  std::mt19937_64 rng(seed);
  CoreBench bench(seed);
  std::vector<Pair> frames;
  std::vector<hls::EngineParams> params;
  for (int k = 0; k < 3; ++k) {
    frames.push_back(synthetic_pair(rng));
    params.push_back(random_params(rng));
  }
  const hls::EngineParams garbage = random_params(rng);
  for (int k = 0; k < 3; ++k) {
    bench.set_params(params[k]);
    bench.send(frames[k], 0.0, 0, kWidth * kHeight, &garbage);
  }
  bench.drain();
  const std::vector<Result> all = bench.take_results();
  const std::size_t per = static_cast<std::size_t>(kWidth - 2 * kReach) * (kHeight - 2 * kReach);
  ASSERT_EQ(all.size(), 3 * per);
  for (int k = 0; k < 3; ++k) {
    const std::vector<Result> one(all.begin() + static_cast<std::ptrdiff_t>(k * per),
                                  all.begin() + static_cast<std::ptrdiff_t>((k + 1) * per));
    EXPECT_EQ(compare(one, frames[k], params[k], "back to back"), 0) << "frame " << k;
  }
}

// A frame cut short by the next frame start, and one cut by a line start that comes too early:
// both are dropped (flush, sync lost) and the following frame is exact.
TEST(RtlCore, ResynchronizesAfterBrokenFrames) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(34);
  std::mt19937_64 rng(seed);
  CoreBench bench(seed);
  const hls::EngineParams p = hls::EngineParams::defaults();
  bench.set_params(p);
  const Pair a = synthetic_pair(rng), b = synthetic_pair(rng);
  bench.send(a, 0.0, 2, kWidth * (kHeight / 2) + 5);  // cut short by b's start
  bench.drain();
  (void)bench.take_results();  // a's rows computed so far
  bench.send(b, 0.0, 2);
  bench.drain();
  EXPECT_EQ(compare(bench.take_results(), b, p, "after a short frame"), 0);

  // A line of the wrong length: the camera starts a new line early.
  const Pair c = synthetic_pair(rng);
  bench.send(c, 0.0, 0, kWidth * 3 + 7);
  bench.send_marked(false, true);  // a line start 7 pixels into line 3
  bench.drain();
  (void)bench.take_results();  // the broken frame's first rows may or may not have left
  bench.send(b, 0.0, 1);
  bench.drain();
  EXPECT_EQ(compare(bench.take_results(), b, p, "after a short line"), 0);
  EXPECT_EQ(bench.results_in_flush(), 0);
}

// Mode 1 (left luma for every pixel, through the left-right delay too) after a mode-0 frame
// and before a mode-2 frame (nothing), back to back: every pixel in order, nothing more.
TEST(RtlCore, LumaAndPatternModesBetweenDisparityFrames) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(36);
  std::mt19937_64 rng(seed);
  CoreBench bench(seed);
  const Pair a = synthetic_pair(rng), b = synthetic_pair(rng);
  const hls::EngineParams p = random_params(rng);
  bench.set_params(p, 0);
  bench.send(a, 0.0, 0);
  bench.set_params(p, 1);
  bench.send(b, 0.0, 0);
  bench.set_params(p, 2);
  bench.send(a, 0.0, 0);
  bench.set_params(p, 0);
  bench.send(b, 0.0, 0);
  bench.drain();
  std::vector<Result> all = bench.take_results();
  const std::size_t per = static_cast<std::size_t>(kWidth - 2 * kReach) * (kHeight - 2 * kReach);
  const std::size_t luma = static_cast<std::size_t>(kWidth) * kHeight;
  ASSERT_EQ(all.size(), 2 * per + luma);
  EXPECT_EQ(compare({all.begin(), all.begin() + static_cast<std::ptrdiff_t>(per)}, a, p, "mode 0"), 0);
  int bad = 0;
  for (std::size_t i = 0; i < luma; ++i) {
    const Result& r = all[per + i];
    const std::uint32_t v = (std::uint32_t{r.disparity16} << 16) | (r.reliability << 8) | r.flags;
    if (v != b.left.data()[i] && ++bad <= 5)
      ADD_FAILURE() << "luma pixel " << i << ": " << v << " want " << int{b.left.data()[i]};
  }
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(compare({all.begin() + static_cast<std::ptrdiff_t>(per + luma), all.end()}, b, p,
                    "mode 0 after 2"),
            0);
}

// A soft reset in mid-frame (and one in the drain after a frame's last pixel): the frame is
// abandoned, the next one is exact, with other parameters.
TEST(RtlCore, SoftResetInMidFrameResynchronizes) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(35);
  std::mt19937_64 rng(seed);
  CoreBench bench(seed);
  const Pair a = synthetic_pair(rng), b = synthetic_pair(rng);
  const hls::EngineParams p = random_params(rng), q = random_params(rng);
  bench.set_params(p);
  bench.send(a, 0.0, 0, kWidth * (kHeight - 2 * kReach) + 11);  // results in flight
  bench.soft_reset();
  bench.drain();
  (void)bench.take_results();
  bench.set_params(q);
  bench.send(b, 0.02, 1);
  bench.drain();
  EXPECT_EQ(compare(bench.take_results(), b, q, "after a soft reset"), 0);
  bench.send(a, 0.0, 0);
  bench.soft_reset();  // while the last 64 results drain
  bench.drain();
  (void)bench.take_results();
  bench.send(a, 0.0, 0);
  bench.drain();
  EXPECT_EQ(compare(bench.take_results(), a, q, "after a soft reset in the drain"), 0);
  EXPECT_EQ(bench.results_in_flush(), 0);
}

}  // namespace
