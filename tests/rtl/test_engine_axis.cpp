// SPDX-License-Identifier: Apache-2.0
// rtl/stereo_engine_axis.sv (the whole engine behind AXI4-Stream video ports) against
// hls::compute_disparity at a reduced size: camera frames through the slave with random tvalid
// gaps and garbage on idle beats, random tready back-pressure (single clocks and runs) on the
// master, parameters and the output mode written through the 8051 bus between frames. Every
// output pixel (border included) is compared bit for bit, tuser[0] must mark exactly each
// frame's first pixel and tlast exactly each line's last; the bench also checks that the master
// holds its beat while stalled (the RTL asserts it too, verilated with --assert). Broken lines
// (tlast early or late) must abandon the frame (STATUS.SYNC_LOST) and the next frame must be
// exact; a sink stalled for a whole frame must cut that frame (overflow counted once) and the
// next one must be whole. The size is the -G parameters of the verilated top
// (STEREOWALK_TB_*).
#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <verilated.h>

#include "Vstereo_engine_axis.h"
#include "rtl_sim.hpp"
#include "stereowalk/cosim/mcu_bus_driver.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace {

namespace hls = stereowalk::hls;
namespace rm = stereowalk::regmap;
using Image = stereowalk::Plane<std::uint8_t>;
using Top = Vstereo_engine_axis;

constexpr int kWidth = STEREOWALK_TB_WIDTH;
constexpr int kHeight = STEREOWALK_TB_HEIGHT;
constexpr int kWindow = STEREOWALK_TB_WINDOW;
constexpr int kAxisFifoDepth = STEREOWALK_TB_AXIS_FIFO_DEPTH;
constexpr int kReach = hls::window_reach(kWindow);
constexpr int kPixels = kWidth * kHeight;

struct Pair {
  Image left{kWidth, kHeight};
  Image right{kWidth, kHeight};
};

// A textured pair with two disparities (real peaks, an occlusion edge) and a little noise.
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
      const int d = (x < kWidth / 2) ? d0 : d1;
      p.left.at(x, y) = wide.at(std::clamp(x + 70 - d, 0, wide.width() - 1), y);
      const int v = wide.at(x + 70, y);
      p.right.at(x, y) = static_cast<std::uint8_t>(std::clamp(v * 9 / 8 - 5 + noise(rng), 0, 255));
    }
  return p;
}

// Any legal set for the frame size: DISP_OFFSET + DISP_MIN <= width - 2q - 3.
hls::EngineParams random_params(std::mt19937_64& rng) {
  hls::EngineParams p = hls::EngineParams::defaults();
  const int lo_max = kWidth - 2 * kReach - 3;
  do {
    p.disp_offset = static_cast<std::uint8_t>(rng() % 3 == 0 ? 0 : rng() % 64);
    p.disp_min = static_cast<std::uint8_t>(rng() % 20);
  } while (p.disp_offset + p.disp_min > lo_max);
  p.disp_max = static_cast<std::uint8_t>(std::min<unsigned>(63, p.disp_min + 2 + rng() % 62));
  p.uniqueness = static_cast<std::uint8_t>(rng() % 256);
  p.lr_max_diff = static_cast<std::uint8_t>(rng() % 3 == 0 ? 63 : rng() % 4);
  p.reliability_min = static_cast<std::uint8_t>(rng() % 64);
  return p;
}

// What the master must send for pixel (x, y): the bit layout of stereo_engine_axis.sv.
std::uint32_t disparity_word(const hls::DisparityFrame& f, int x, int y) {
  return std::uint32_t{f.disparity16.at(x, y)} | (std::uint32_t{f.reliability.at(x, y)} << 16) |
         (std::uint32_t{f.flags.at(x, y)} << 24);
}
std::vector<std::uint32_t> expected_disparity(const Pair& f, const hls::EngineParams& p) {
  const hls::DisparityFrame want = hls::compute_disparity(f.left, f.right, p, kWindow);
  std::vector<std::uint32_t> out;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) out.push_back(disparity_word(want, x, y));
  return out;
}
std::vector<std::uint32_t> expected_luma(const Pair& f) {
  std::vector<std::uint32_t> out;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      out.push_back(std::clamp<std::uint32_t>(f.left.at(x, y), 1, 254));
  return out;
}

struct Beat {
  std::uint32_t data;
  bool last;
};
// One frame on the master: the beats from a tuser[0] to the next (so a tuser[0] anywhere but
// on a frame's first pixel shows as a frame too many).
struct OutFrame {
  std::vector<Beat> beats;
};

// Where the camera's lines end: kWidth each, or one line of another length.
struct Geometry {
  int odd_line = -1;
  int odd_length = kWidth;
};

class AxisBench {
 public:
  explicit AxisBench(std::uint64_t seed) : rng_(seed), bus_(8) {
    context_ = std::make_unique<VerilatedContext>();
    context_->randReset(2);  // every register and RAM word starts random
    context_->randSeed(static_cast<int>(seed & 0x7fffffff));
    top_ = std::make_unique<Top>(context_.get());
    top_->clk_i = 0;
    top_->rst_ni = 1;
    stereowalk::cosim::McuBusDriver<Top>::release_bus(*top_);
    top_->m_axis_video_tready_i = 0;
    idle_inputs();
    top_->eval();
    top_->rst_ni = 0;  // a falling edge: the asynchronous resets act before the first clock
    top_->eval();
    for (int i = 0; i < 4; ++i) clock(false);
    top_->rst_ni = 1;
    for (int i = 0; i < 4; ++i) clock(false);
  }
  ~AxisBench() { top_->final(); }
  AxisBench(const AxisBench&) = delete;
  AxisBench& operator=(const AxisBench&) = delete;

  // The sink: tready high with probability `ready`, and low for runs of up to `run` clocks
  // started with probability `run_prob`.
  void set_sink(double ready, double run_prob = 0.0, int run = 0) {
    ready_prob_ = ready;
    run_prob_ = run_prob;
    run_max_ = run;
  }
  // The next send() switches the sink to tready with probability `ready` at its pixel `at`.
  void schedule_sink(int at, double ready) {
    sink_at_ = at;
    sink_at_ready_ = ready;
  }

  void write_params(const hls::EngineParams& p, int mode) {
    const auto w = [&](const rm::FieldInfo& f, unsigned v) {
      bus_.queue_write(f.address, static_cast<std::uint8_t>(v << f.lsb));
    };
    w(rm::kDispMin, p.disp_min);
    w(rm::kDispMax, p.disp_max);
    w(rm::kDispOffset, p.disp_offset);
    w(rm::kUniqueness, p.uniqueness);
    w(rm::kLrMaxDiff, p.lr_max_diff);
    w(rm::kReliabilityMin, p.reliability_min);
    w(rm::kOutputMode, static_cast<unsigned>(mode));
    while (!bus_.idle()) idle_clock();
  }
  void write_register(std::uint8_t address, std::uint8_t value) {
    bus_.queue_write(address, value);
    while (!bus_.idle()) idle_clock();
  }
  std::uint8_t read_register(std::uint8_t address) {
    bus_.queue_read(address);
    while (!bus_.idle()) idle_clock();
    const std::uint8_t v = bus_.completed_reads().back();
    bus_.clear_reads();
    return v;
  }

  // Sends a frame through the slave, a beat offered on a clock with probability 1 - gap (and
  // held until taken), then `blank` idle clocks.
  void send(const Pair& f, double gap, const Geometry& g = {}, int blank = 20) {
    std::bernoulli_distribution pause(gap);
    for (int y = 0; y < kHeight; ++y) {
      const int length = y == g.odd_line ? g.odd_length : kWidth;
      for (int x = 0; x < length; ++x) {
        if (y * kWidth + x == sink_at_) {
          set_sink(sink_at_ready_);
          sink_at_ = -1;
        }
        while (gap > 0 && pause(rng_)) idle_clock();
        const int sx = std::min(x, kWidth - 1);
        top_->s_axis_video_tvalid_i = 1;
        top_->s_axis_video_tdata_i =
            static_cast<std::uint16_t>(f.left.at(sx, y) | (f.right.at(sx, y) << 8));
        top_->s_axis_video_tuser_i = (x == 0 && y == 0) ? 1 : 0;
        top_->s_axis_video_tlast_i = x == length - 1;
        while (!clock(true)) {
        }
      }
    }
    for (int i = 0; i < blank; ++i) idle_clock();
  }

  // Idle clocks until nothing has left the engine or the master for `quiet` clocks.
  void drain(int quiet = 600) {
    int still = 0;
    while (still < quiet) {
      const bool busy = top_->video_valid_o || top_->m_axis_video_tvalid_o;
      idle_clock();
      still = busy ? 0 : still + 1;
    }
  }
  void idle_clock() {
    idle_inputs();
    clock(false);
  }

  std::vector<OutFrame> take_frames() { return std::exchange(frames_, {}); }
  int beats_before_first_sof() const { return orphan_beats_; }
  int hold_violations() const { return hold_violations_; }
  int overflow_pulses() const { return overflow_pulses_; }
  Top& io() { return *top_; }

 private:
  void idle_inputs() {
    top_->s_axis_video_tvalid_i = 0;
    top_->s_axis_video_tdata_i = static_cast<std::uint16_t>(rng_());
    top_->s_axis_video_tuser_i = rng_() & 1;
    top_->s_axis_video_tlast_i = rng_() & 1;
  }
  bool sink_ready() {
    if (stall_left_ > 0) {
      --stall_left_;
      return false;
    }
    if (run_max_ > 0 && std::bernoulli_distribution(run_prob_)(rng_)) {
      stall_left_ = static_cast<int>(rng_() % static_cast<unsigned>(run_max_));
      return false;
    }
    return std::bernoulli_distribution(ready_prob_)(rng_);
  }

  // One clock; returns whether the slave took the offered beat.
  bool clock(bool offered) {
    bus_.drive(*top_);
    top_->m_axis_video_tready_i = sink_ready() ? 1 : 0;
    top_->eval();
    const bool taken = offered && top_->s_axis_video_tready_o;
    // The master's beat at this edge, and the hold rule since the last stalled edge. In reset
    // the master is not looked at (before the first edge the simulation's flops are random:
    // Verilator sees no falling edge of a reset that starts low).
    const bool valid = top_->rst_ni && top_->m_axis_video_tvalid_o;
    const Beat beat{top_->m_axis_video_tdata_o, top_->m_axis_video_tlast_o != 0};
    const bool sof = top_->m_axis_video_tuser_o & 1;
    if (was_stalled_ && (!valid || beat.data != stalled_.data || beat.last != stalled_.last ||
                         sof != stalled_sof_))
      ++hold_violations_;
    was_stalled_ = valid && !top_->m_axis_video_tready_i;
    stalled_ = beat;
    stalled_sof_ = sof;
    if (valid && top_->m_axis_video_tready_i) {
      if (sof) frames_.emplace_back();
      if (frames_.empty()) ++orphan_beats_;
      else frames_.back().beats.push_back(beat);
    }
    top_->clk_i = 1;
    top_->eval();
    bus_.sample(*top_);
    if (top_->overflow_o) ++overflow_pulses_;
    context_->timeInc(1);
    top_->clk_i = 0;
    top_->eval();
    context_->timeInc(1);
    return taken;
  }

  std::mt19937_64 rng_;
  std::unique_ptr<VerilatedContext> context_;
  std::unique_ptr<Top> top_;
  stereowalk::cosim::McuBusDriver<Top> bus_;
  double ready_prob_ = 1.0;
  double run_prob_ = 0.0;
  int run_max_ = 0;
  int stall_left_ = 0;
  int sink_at_ = -1;
  double sink_at_ready_ = 1.0;
  bool was_stalled_ = false;
  Beat stalled_{};
  bool stalled_sof_ = false;
  std::vector<OutFrame> frames_;
  int orphan_beats_ = 0;
  int hold_violations_ = 0;
  int overflow_pulses_ = 0;
};

// The beats of a frame against the expected words: the count (`expected_beats`, all of them
// unless the frame was cut), tlast exactly on each line's last pixel, the data bit for bit.
int compare(const OutFrame& got, const std::vector<std::uint32_t>& want, const char* what,
            std::size_t expected_beats = kPixels) {
  EXPECT_EQ(got.beats.size(), expected_beats) << what;
  int bad = 0;
  for (std::size_t i = 0; i < std::min(got.beats.size(), want.size()); ++i) {
    const int x = static_cast<int>(i) % kWidth, y = static_cast<int>(i) / kWidth;
    const Beat& b = got.beats[i];
    if (b.last != (x == kWidth - 1) && ++bad <= 5)
      ADD_FAILURE() << what << ": tlast " << b.last << " at (" << x << ", " << y << ")";
    if (b.data != want[i] && ++bad <= 5)
      ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") rtl 0x" << std::hex << b.data
                    << " model 0x" << want[i] << std::dec;
  }
  return bad + static_cast<int>(got.beats.size() > want.size() ? 1 : 0);
}

TEST(RtlEngineAxis, FramesWithGapsAndBackPressureMatchModel) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(61);
  std::mt19937_64 rng(seed);
  AxisBench bench(seed);
  struct Run {
    double gap, ready, run_prob;
    int run, mode;
  };
  // Each sink takes more beats per clock on average than the camera sends pixels (the engine
  // cannot be held): a run of stalls starts with probability run_prob and lasts up to `run`
  // clocks (on average run / 2), e.g. 0.9 x (1 - 0.004 x 30) = 0.79 against 0.6.
  const std::vector<Run> runs = {{0.0, 1.0, 0.0, 0, 0},     {0.35, 0.8, 0.0, 0, 0},
                                 {0.4, 0.9, 0.005, 40, 0},  {0.4, 0.9, 0.004, 60, 1},
                                 {0.35, 0.8, 0.0, 0, 0}};
  std::vector<std::vector<std::uint32_t>> want;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Pair f = synthetic_pair(rng);
    const hls::EngineParams p = k == 0 ? hls::EngineParams::defaults() : random_params(rng);
    bench.write_params(p, runs[k].mode);
    bench.set_sink(runs[k].ready, runs[k].run_prob, runs[k].run);
    bench.send(f, runs[k].gap);
    want.push_back(runs[k].mode == 1 ? expected_luma(f) : expected_disparity(f, p));
  }
  bench.drain();
  const std::vector<OutFrame> frames = bench.take_frames();
  ASSERT_EQ(frames.size(), runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    std::ostringstream what;
    what << "frame " << k << " (gap " << runs[k].gap << ", ready " << runs[k].ready << ", mode "
         << runs[k].mode << ")";
    EXPECT_EQ(compare(frames[k], want[k], what.str().c_str()), 0) << what.str();
  }
  EXPECT_EQ(bench.beats_before_first_sof(), 0);
  EXPECT_EQ(bench.hold_violations(), 0);
  EXPECT_EQ(bench.overflow_pulses(), 0);
  EXPECT_EQ(bench.io().overflow_count_o, 0);
  const std::uint8_t status = bench.read_register(rm::kStatusSyncLost.address);
  EXPECT_EQ(status & (rm::kStatusSyncLost.mask() | rm::kStatusOverflow.mask()), 0);
}

// A line whose tlast comes early, then one whose tlast comes late: each frame is abandoned
// (STATUS.SYNC_LOST; its output ends early) and the frame after it is exact.
TEST(RtlEngineAxis, BrokenLinesAbandonTheFrameAndTheNextIsExact) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(62);
  std::mt19937_64 rng(seed);
  AxisBench bench(seed);
  bench.set_sink(0.8, 0.01, 30);
  const hls::EngineParams p = random_params(rng);
  bench.write_params(p, 0);
  const std::vector<Geometry> broken = {{kHeight / 2, kWidth - 9}, {kReach + 3, kWidth + 4}};
  for (const Geometry& g : broken) {
    const Pair bad = synthetic_pair(rng), good = synthetic_pair(rng);
    bench.send(bad, 0.2, g);
    bench.drain();
    const std::uint8_t status = bench.read_register(rm::kStatusSyncLost.address);
    EXPECT_NE(status & rm::kStatusSyncLost.mask(), 0) << "line " << g.odd_line << " of "
                                                      << g.odd_length << " pixels";
    bench.send(good, 0.2);
    bench.drain();
    const std::vector<OutFrame> frames = bench.take_frames();
    ASSERT_EQ(frames.size(), 2u) << "the broken frame's start, then the next frame";
    EXPECT_LT(frames[0].beats.size(), static_cast<std::size_t>(kPixels)) << "cut frame";
    // The broken frame is exact up to where it stops (its border rows and first results).
    const std::vector<std::uint32_t> bad_want = expected_disparity(bad, p);
    const OutFrame& cut = frames[0];
    int cut_bad = 0;
    for (std::size_t i = 0; i < cut.beats.size(); ++i)
      if (cut.beats[i].data != bad_want[i] ||
          cut.beats[i].last != (static_cast<int>(i) % kWidth == kWidth - 1))
        ++cut_bad;
    EXPECT_EQ(cut_bad, 0) << "the cut frame up to its end";
    EXPECT_EQ(compare(frames[1], expected_disparity(good, p), "after a broken line"), 0);
    // CTRL.SOFT_RESET between frames clears the sticky bit for the next round.
    bench.write_register(rm::kCtrlEnable.address,
                         static_cast<std::uint8_t>(rm::kCtrlEnable.mask() |
                                                   rm::kCtrlSoftReset.mask()));
    EXPECT_EQ(bench.read_register(rm::kStatusSyncLost.address) & rm::kStatusSyncLost.mask(), 0);
  }
  EXPECT_EQ(bench.hold_violations(), 0);
  EXPECT_EQ(bench.io().overflow_count_o, 0);
}

// The sink holds tready low through most of a frame: the FIFO fills, and the rest of that frame
// is dropped (one overflow) even though the sink takes beats again before the frame's last
// pixels leave the engine. The sink gets the frame's first AxisFifoDepth + 1 pixels (the FIFO
// and the output register) exactly, and the next frames whole.
TEST(RtlEngineAxis, OverflowCutsTheStalledFrameOnly) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(63);
  std::mt19937_64 rng(seed);
  AxisBench bench(seed);
  // The sink wakes at the camera's row H - 2: rows 0 .. H - 3 - q - 1 have left the engine by
  // then (a row's results need the camera q rows further and the left-right delay), more than
  // the FIFO holds.
  const int wake = kWidth * (kHeight - 2);
  static_assert(kAxisFifoDepth + 1 < kWidth * (kHeight - 3 - kReach), "no overflow before");
  const hls::EngineParams p = random_params(rng);
  bench.write_params(p, 0);
  const Pair a = synthetic_pair(rng), b = synthetic_pair(rng), c = synthetic_pair(rng);
  bench.set_sink(0.0);
  bench.schedule_sink(wake, 1.0);  // after the overflow, before the frame's end
  bench.send(a, 0.1);
  EXPECT_EQ(bench.overflow_pulses(), 1);
  EXPECT_EQ(bench.io().overflow_count_o, 1);
  bench.set_sink(0.9, 0.01, 20);
  bench.drain();
  bench.send(b, 0.3);
  bench.send(c, 0.3);
  bench.drain();
  const std::vector<OutFrame> frames = bench.take_frames();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(compare(frames[0], expected_disparity(a, p), "the stalled frame",
                    static_cast<std::size_t>(kAxisFifoDepth + 1)),
            0);
  EXPECT_EQ(compare(frames[1], expected_disparity(b, p), "the frame after the overflow"), 0);
  EXPECT_EQ(compare(frames[2], expected_disparity(c, p), "the next one"), 0);
  EXPECT_EQ(bench.overflow_pulses(), 1);
  EXPECT_EQ(bench.io().overflow_count_o, 1);
  EXPECT_EQ(bench.hold_violations(), 0);
}

}  // namespace
