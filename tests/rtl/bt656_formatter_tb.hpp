// SPDX-License-Identifier: Apache-2.0
// Testbench of rtl/stereo_bt656_formatter.sv, shared by the executables that verilate it at
// different sizes (tests/rtl/CMakeLists.txt passes the same -G values as STEREOWALK_TB_*).
// An "engine" drives frame starts and results (bursts, gaps, results of the next frame while the
// previous frame's tail is sent, back-to-back frames, flushes, replaced pending frames, FIFO
// overflow); the captured stream must equal video::encode_frame of each frame it shows, byte for
// byte, and decode back with video::Bt656Decoder.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "Vtb_bt656_formatter.h"
#include "rtl_sim.hpp"
#include "stereowalk/video/bt656.hpp"

#ifndef STEREOWALK_TB_SUITE
#error "define STEREOWALK_TB_SUITE (the test suite name) and the STEREOWALK_TB_* sizes"
#endif

namespace {

namespace video = stereowalk::video;
namespace hls = stereowalk::hls;
using stereowalk::Plane;
using Bytes = std::vector<std::uint8_t>;
using Model = Vtb_bt656_formatter;

constexpr int kWidth = STEREOWALK_TB_WIDTH;
constexpr int kHeight = STEREOWALK_TB_HEIGHT;
constexpr int kWindow = STEREOWALK_TB_WINDOW;
constexpr std::uint64_t kFifoDepth = STEREOWALK_TB_FIFO_DEPTH;
constexpr std::size_t kFrameWords = video::frame_bytes(kWidth, kHeight) / 4;

// ---- Frames and the results the engine delivers for them ----------------------------------------

// The positions with a result (mode 0): the window centres, as video::is_computed_pixel.
inline bool has_result(int x, int y) {
  video::FrameHeader h;
  h.width = kWidth;
  h.height = kHeight;
  h.window = kWindow;
  return video::is_computed_pixel(h, x, y);
}

struct TbFrame {
  video::VideoFrame frame;
  std::vector<std::uint32_t> results;  // result_i values, in order
  Bytes bytes;                         // encode_frame(frame)
};

TbFrame make_frame(std::mt19937_64& rng, std::uint8_t mode) {
  TbFrame t;
  video::FrameHeader& h = t.frame.header;
  h.frame_number = static_cast<std::uint16_t>(rng());
  h.status = static_cast<std::uint8_t>(rng() & 0x7f);
  h.mode = mode;
  h.width = kWidth;
  h.height = kHeight;
  h.window = kWindow;
  h.params.disp_offset = static_cast<std::uint8_t>(rng() % 64);
  h.params.disp_min = static_cast<std::uint8_t>(rng() % 64);
  h.params.disp_max = static_cast<std::uint8_t>(rng() % 64);
  h.params.uniqueness = static_cast<std::uint8_t>(rng());
  h.params.lr_max_diff = static_cast<std::uint8_t>(rng() % 64);
  h.params.reliability_min = static_cast<std::uint8_t>(rng());
  if (mode == video::kModeDisparity) {
    hls::DisparityFrame& f = t.frame.disparity;
    f = {Plane<std::uint16_t>(kWidth, kHeight), Plane<std::uint8_t>(kWidth, kHeight),
         Plane<std::uint8_t>(kWidth, kHeight, hls::kFlagBorder)};
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        if (!has_result(x, y)) continue;
        const auto d =
            static_cast<std::uint16_t>(rng() % 16 == 0 ? (rng() % 2) * 1016 : rng() % 1017);
        const auto rel = static_cast<std::uint8_t>(rng());
        const auto flags = static_cast<std::uint8_t>(rng() & 0x7f);
        f.disparity16.at(x, y) = d;
        f.reliability.at(x, y) = rel;
        f.flags.at(x, y) = flags;
        // Flags bit 7 is not part of the format: the RTL must ignore it.
        const std::uint32_t bit7 = rng() % 4 == 0 ? 0x80u : 0u;
        t.results.push_back(std::uint32_t{d} << 16 | std::uint32_t{rel} << 8 | flags | bit7);
      }
  } else if (mode == video::kModeLuma) {
    t.frame.luma = Plane<std::uint8_t>(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const auto l = static_cast<std::uint8_t>(rng() % 8 == 0 ? (rng() % 2) * 255 : rng());
        t.frame.luma.at(x, y) = l;
        // Bits 25..8 carry nothing in mode 1: garbage there must not matter.
        t.results.push_back(static_cast<std::uint32_t>(rng() & 0x3ffff00u) | l);
      }
  }
  t.bytes = video::encode_frame(t.frame);
  return t;
}

// consumed[m][n]: results a frame of mode m has consumed after its first n words.
const std::vector<std::uint32_t>& consumed_table(std::uint8_t mode) {
  static const auto tables = [] {
    std::vector<std::vector<std::uint32_t>> t(3);
    for (std::uint8_t m = 0; m < 3; ++m) {
      auto& c = t[m];
      c.reserve(kFrameWords + 1);
      std::uint32_t n = 0;
      c.push_back(0);
      for (int i = 0; i < 9 + kWidth; ++i) c.push_back(n);
      for (int y = 0; y < kHeight; ++y) {
        c.push_back(n);
        c.push_back(n);
        for (int x = 0; x < kWidth; ++x) {
          n += (m == 1 || (m == 0 && has_result(x, y))) ? 1 : 0;
          c.push_back(n);
        }
      }
    }
    return t;
  }();
  return tables[mode];
}

// ---- The simulation
// -------------------------------------------------------------------------------

class Bench {
 public:
  explicit Bench(std::uint64_t seed)
      : rng_(seed), sim_(seed, [](Model& m) {
          m.flush_i = 0;
          m.frame_start_i = 0;
          m.result_valid_i = 0;
        }) {
    idle_inputs();
  }

  Model& io() { return sim_.io(); }
  std::mt19937_64& rng() { return rng_; }

  // Inputs of a clock with nothing to say: strobes low, data lines random (must be ignored).
  void idle_inputs() {
    Model& m = io();
    m.flush_i = 0;
    m.frame_start_i = 0;
    m.result_valid_i = 0;
    m.result_i = static_cast<std::uint32_t>(rng_()) & 0x3ffffffu;
    m.frame_number_i = static_cast<std::uint16_t>(rng_());
    m.status_i = static_cast<std::uint8_t>(rng_() & 0x7f);
    m.mode_i = static_cast<std::uint8_t>(rng_() & 3);
    m.disp_min_i = static_cast<std::uint8_t>(rng_() & 63);
    m.disp_max_i = static_cast<std::uint8_t>(rng_() & 63);
    m.disp_offset_i = static_cast<std::uint8_t>(rng_() & 63);
    m.uniqueness_i = static_cast<std::uint8_t>(rng_());
    m.lr_max_diff_i = static_cast<std::uint8_t>(rng_() & 63);
    m.reliability_min_i = static_cast<std::uint8_t>(rng_());
  }
  void start(const video::FrameHeader& h) {
    Model& m = io();
    m.frame_start_i = 1;
    m.frame_number_i = h.frame_number;
    m.status_i = h.status;
    m.mode_i = h.mode;
    m.disp_min_i = h.params.disp_min;
    m.disp_max_i = h.params.disp_max;
    m.disp_offset_i = h.params.disp_offset;
    m.uniqueness_i = h.params.uniqueness;
    m.lr_max_diff_i = h.params.lr_max_diff;
    m.reliability_min_i = h.params.reliability_min;
  }
  void result(std::uint32_t r) {
    io().result_valid_i = 1;
    io().result_i = r;
  }

  // One rising edge; returns whether a word came out.
  bool clock() {
    sim_.clock();
    ++cycle_;
    if (io().overflow_o) ++overflows_;
    idle_inputs();
    if (!io().video_valid_o) return false;
    const std::uint32_t w = io().video_data_o;
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<std::uint8_t>(w >> (8 * i)));
    return true;
  }

  const Bytes& bytes() const { return bytes_; }
  std::size_t words() const { return bytes_.size() / 4; }
  std::uint64_t cycle() const { return cycle_; }
  std::uint64_t overflows() const { return overflows_; }

 private:
  std::mt19937_64 rng_;
  stereowalk::rtl_test::Sim<Model> sim_;
  Bytes bytes_;
  std::uint64_t cycle_ = 0;
  std::uint64_t overflows_ = 0;
};

// Result timing: an on/off burst process.
struct Timing {
  double stay_on = 1.0;   // probability of staying in a burst
  double stay_off = 0.0;  // probability of staying in a gap
};
Timing random_timing(std::mt19937_64& rng) {
  const Timing profiles[] = {{1.0, 0.0}, {0.95, 0.9}, {0.5, 0.6}, {0.99, 0.5}, {0.8, 0.98}};
  return profiles[rng() % 5];
}

// What the engine does with one frame.
struct PlanFrame {
  TbFrame t;
  Timing timing;
  bool shown = true;  // false: replaced while pending (its start drops it; overflow_o pulses)
  // Starts once frame `after_output_of` has put out its first word, frame `after_start_of` has
  // started and frame `after_flush_of` was flushed (-1: no condition), `delay` cycles later.
  int after_output_of = -1;
  int after_start_of = -1;
  int after_flush_of = -1;
  std::uint64_t delay = 0;
  bool withhold_results = false;  // never delivers its results (the output stalls)
  // flush_i once this many of this frame's words are out, or this many cycles after its start.
  std::optional<std::size_t> flush_after_words;
  std::uint64_t flush_after_cycles = std::numeric_limits<std::uint64_t>::max();
  bool next_starts_with_flush = false;  // the next frame's frame_start_i in the flush clock
};

struct RunResult {
  Bytes expected;                           // the shown frames (a flushed one cut where it stopped)
  std::vector<video::VideoFrame> complete;  // the frames expected to decode
  std::uint64_t drops = 0;                  // pending frames replaced
  std::uint64_t cut = 0;                    // frames cut by a flush after their first word
};

// Runs the plan to the end (every frame started, every result delivered, the output complete),
// then idles a little; checks that busy_o and video_valid_o end low.
//
// Results are delivered in frame order, only after their frame's start, with the frame's burst
// timing, and only while the FIFO surely has room: its occupancy is bounded from above by the
// results pushed minus those the output shows consumed, minus those of replaced frames, which
// the formatter discards at one a clock once the next shown frame is out and two clocks after
// they arrived, at the earliest.
RunResult run(Bench& b, std::vector<PlanFrame>& plan) {
  const std::size_t n = plan.size();
  constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();
  std::vector<std::uint64_t> start_cycle(n, kNever), first_word_cycle(n, kNever),
      flush_cycle(n, kNever), ready(n, kNever);
  std::vector<std::size_t> words_of(n);             // words each frame shows
  std::vector<bool> shown(n), cancelled(n, false);  // cancelled: results no longer delivered
  for (std::size_t k = 0; k < n; ++k) {
    shown[k] = plan[k].shown;
    words_of[k] = shown[k] ? kFrameWords : 0;
  }

  // Output attribution: the frame the next word belongs to, and its words so far.
  std::size_t out_frame = 0, out_words = 0;
  std::uint64_t consumed_done = 0;  // results consumed by the frames before out_frame
  const auto skip_unshown = [&] {
    while (out_frame < n && !shown[out_frame]) ++out_frame;
  };
  const auto end_out_frame = [&] {
    consumed_done += consumed_table(plan[out_frame].t.frame.header.mode)[out_words];
    ++out_frame;
    out_words = 0;
    skip_unshown();
  };
  const auto visible_consumed = [&] {
    if (out_frame >= n) return consumed_done;
    return consumed_done + consumed_table(plan[out_frame].t.frame.header.mode)[out_words];
  };
  skip_unshown();

  std::size_t res_frame = 0, res_index = 0;  // the next result to deliver
  bool burst = true;
  std::uint64_t pushed = 0, discarded = 0;
  std::uint64_t base_pushed = 0, base_consumed = 0, base_discarded = 0;  // at the last flush
  struct DroppedPush {
    std::uint64_t cycle;
    std::size_t frame;
  };
  std::deque<DroppedPush> dropped;  // delivered results of replaced frames, not yet discarded
  std::uint64_t server_time = 0;

  const std::uint64_t limit = 40 * kFrameWords * n + 100000;
  std::uint64_t idle = 0;
  while (b.cycle() < limit) {
    const std::uint64_t now = b.cycle();
    std::size_t next = 0;  // the next frame to start
    while (next < n && start_cycle[next] != kNever) ++next;
    bool start_now = false;
    if (next < n) {
      const PlanFrame& p = plan[next];
      const auto done = [&](int k, const std::vector<std::uint64_t>& when) {
        return k < 0 || when[static_cast<std::size_t>(k)] != kNever;
      };
      if (ready[next] == kNever && done(p.after_output_of, first_word_cycle) &&
          done(p.after_start_of, start_cycle) && done(p.after_flush_of, flush_cycle))
        ready[next] = now;
      start_now = ready[next] != kNever && now >= ready[next] + p.delay;
    }

    // Flush: the frame being sent is cut where it is, started frames not yet out vanish.
    bool flush_now = false;
    for (std::size_t k = 0; k < n && !flush_now; ++k) {
      const PlanFrame& p = plan[k];
      if (start_cycle[k] == kNever || cancelled[k]) continue;
      const bool words_reached =
          p.flush_after_words && out_frame == k && out_words >= *p.flush_after_words;
      if (!words_reached &&
          (p.flush_after_cycles == kNever || now < start_cycle[k] + p.flush_after_cycles))
        continue;
      flush_now = true;
      flush_cycle[k] = now;
      for (std::size_t j = 0; j < n; ++j) {
        if (start_cycle[j] == kNever) continue;
        cancelled[j] = true;
        if (j == out_frame && out_words > 0) {
          words_of[j] = out_words;
        } else if (j >= out_frame) {
          shown[j] = false;
          words_of[j] = 0;
        }
      }
      if (out_frame < n && out_words > 0) end_out_frame();
      skip_unshown();
      b.io().flush_i = 1;
      start_now = p.next_starts_with_flush && next < n;
      burst = true;  // the new frame's first result in the flush clock, when it has one
      dropped.clear();
    }
    if (start_now) {
      b.start(plan[next].t.frame.header);
      start_cycle[next] = now;
    }

    // Results.
    while (res_frame < n &&
           (cancelled[res_frame] ||
            (start_cycle[res_frame] != kNever && !plan[res_frame].withhold_results &&
             res_index == plan[res_frame].t.results.size()))) {
      ++res_frame;
      res_index = 0;
    }
    for (; !dropped.empty(); dropped.pop_front(), ++discarded) {
      std::size_t after = dropped.front().frame + 1;
      while (after < n && !plan[after].shown) ++after;
      if (after >= n || first_word_cycle[after] == kNever) break;
      const std::uint64_t at =
          std::max({dropped.front().cycle + 2, server_time + 1, first_word_cycle[after]});
      if (at >= now) break;
      server_time = at;
    }
    if (res_frame < n && start_cycle[res_frame] != kNever && !plan[res_frame].withhold_results) {
      const Timing& tm = plan[res_frame].timing;
      std::uniform_real_distribution<double> u(0.0, 1.0);
      if (!flush_now) burst = burst ? u(b.rng()) < tm.stay_on : u(b.rng()) >= tm.stay_off;
      const std::uint64_t occupancy = (pushed - base_pushed) -
                                      (visible_consumed() - base_consumed) -
                                      (discarded - base_discarded);
      if (burst && occupancy + 4 < kFifoDepth) {
        b.result(plan[res_frame].t.results[res_index++]);
        if (!plan[res_frame].shown) dropped.push_back({now, res_frame});
        ++pushed;
      }
    }
    if (flush_now) {
      base_pushed = pushed - (b.io().result_valid_i ? 1 : 0);
      base_consumed = visible_consumed();
      base_discarded = discarded;
    }

    if (b.clock()) {
      if (out_frame >= n) {
        ADD_FAILURE() << "a word after the last frame, at cycle " << now;
        break;
      }
      if (out_words == 0) first_word_cycle[out_frame] = now;
      if (++out_words == words_of[out_frame]) end_out_frame();
    }
    const bool all_started = next >= n || (next == n - 1 && start_now);
    if (all_started && out_frame >= n && !b.io().busy_o) {
      if (++idle > 64) break;
    } else {
      idle = 0;
    }
  }
  EXPECT_LT(b.cycle(), limit) << "timed out at frame " << out_frame << ", word " << out_words;

  RunResult r;
  for (std::size_t k = 0; k < n; ++k) {
    if (!plan[k].shown) ++r.drops;
    if (!shown[k]) continue;
    const Bytes& bytes = plan[k].t.bytes;
    r.expected.insert(r.expected.end(), bytes.begin(),
                      bytes.begin() + static_cast<long>(4 * words_of[k]));
    if (words_of[k] == kFrameWords)
      r.complete.push_back(plan[k].t.frame);
    else
      ++r.cut;
  }
  EXPECT_FALSE(b.io().busy_o);
  EXPECT_FALSE(b.io().video_valid_o);
  return r;
}

// Sends one frame whose first `pushed` results are already in the FIFO (its start already
// given): delivers the rest (two clocks in three) while the FIFO has room, until its last word.
void finish_frame(Bench& b, const TbFrame& f, std::size_t pushed, std::mt19937_64& rng) {
  const auto& consumed = consumed_table(f.frame.header.mode);
  const std::size_t first = b.words();
  const std::uint64_t limit = b.cycle() + 20 * kFrameWords + 10000;
  while (b.words() < first + kFrameWords && b.cycle() < limit) {
    const std::size_t occupancy = pushed - consumed[b.words() - first];
    if (pushed < f.results.size() && rng() % 3 != 0 && occupancy + 4 < kFifoDepth)
      b.result(f.results[pushed++]);
    b.clock();
  }
  EXPECT_EQ(pushed, f.results.size());
}

// The captured stream against the expected one (first difference reported) and through the
// decoder.
void check_stream(const Bench& b, const RunResult& r) {
  const Bytes& got = b.bytes();
  EXPECT_EQ(got.size(), r.expected.size());
  const std::size_t n = std::min(got.size(), r.expected.size());
  for (std::size_t i = 0; i < n; ++i)
    if (got[i] != r.expected[i]) {
      ADD_FAILURE() << "byte " << i << " (frame " << i / (4 * kFrameWords) << ", word "
                    << (i / 4) % kFrameWords << "): 0x" << std::hex << int{got[i]}
                    << ", expected 0x" << int{r.expected[i]};
      break;
    }
  video::Bt656Decoder decoder;
  std::size_t k = 0;
  for (std::size_t at = 0; at < got.size(); at += 4096) {
    decoder.push(std::span(got).subspan(at, std::min<std::size_t>(4096, got.size() - at)));
    while (auto f = decoder.next_frame()) {
      ASSERT_LT(k, r.complete.size()) << "more frames decoded than sent";
      const video::VideoFrame& want = r.complete[k++];
      EXPECT_EQ(f->header, want.header);
      // encode_frame of the decoded frame must reproduce the bytes (covers every pixel).
      EXPECT_EQ(video::encode_frame(*f), video::encode_frame(want)) << "decoded frame " << k - 1;
    }
  }
  EXPECT_EQ(k, r.complete.size()) << decoder.last_rejection();
  // A cut frame is rejected when the next one begins; nothing is skipped.
  EXPECT_EQ(decoder.frames_rejected(), r.cut) << decoder.last_rejection();
  EXPECT_EQ(decoder.bytes_skipped(), 0u);
  std::cout << r.complete.size() << " frames decoded, " << decoder.frames_rejected()
            << " cut frames rejected" << (r.cut ? " (last: " + decoder.last_rejection() + ")" : "")
            << "\n";
}

std::uint8_t random_mode(std::mt19937_64& rng) { return static_cast<std::uint8_t>(rng() % 3); }

// ---- Tests
// ---------------------------------------------------------------------------------------

// Random frames, modes, result timing and start times (often right after the previous frame's
// output began: its results then wait in the FIFO while the previous tail goes out).
TEST(STEREOWALK_TB_SUITE, RandomFrames) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(41);
  Bench b(seed);
  std::mt19937_64 rng(seed);
  const int frames = kFrameWords > 20000 ? 8 : 60;
  std::vector<PlanFrame> plan;
  for (int k = 0; k < frames; ++k) {
    PlanFrame p;
    p.t = make_frame(rng, random_mode(rng));
    p.timing = random_timing(rng);
    p.after_output_of = k - 1;
    p.delay = rng() % 2 == 0 ? 0 : rng() % (2 * kFrameWords);
    plan.push_back(std::move(p));
  }
  const RunResult r = run(b, plan);
  check_stream(b, r);
  EXPECT_EQ(b.overflows(), 0u);
}

// Test-pattern frames need no results: started back to back, they leave no gap in the output.
TEST(STEREOWALK_TB_SUITE, BackToBackFramesWithoutGaps) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(42);
  Bench b(seed);
  std::mt19937_64 rng(seed);
  std::vector<TbFrame> frames;
  Bytes expected;
  for (int k = 0; k < 3; ++k) {
    frames.push_back(make_frame(rng, video::kModeTestPattern));
    expected.insert(expected.end(), frames.back().bytes.begin(), frames.back().bytes.end());
  }
  std::size_t started = 0;
  std::uint64_t first = 0, last = 0;
  while (b.words() < 3 * kFrameWords && b.cycle() < 4 * kFrameWords) {
    // Each start as soon as the previous frame's output began (it waits in the pending slot).
    if (started < 3 && b.words() >= (started == 0 ? 0 : (started - 1) * kFrameWords + 1))
      b.start(frames[started++].frame.header);
    const std::uint64_t now = b.cycle();
    if (b.clock()) {
      if (b.words() == 1) first = now;
      last = now;
    }
  }
  EXPECT_EQ(b.bytes(), expected);
  EXPECT_EQ(first, 2u) << "the first word is out after the third edge from frame_start_i";
  EXPECT_EQ(last - first + 1, 3 * kFrameWords) << "gaps between or inside the frames";
}

// A result the output waits for comes out as its pixel word after the third edge from the one
// that samples it (FIFO write, read into the RAM's output register, output register).
TEST(STEREOWALK_TB_SUITE, ResultLatency) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(47);
  Bench b(seed);
  std::mt19937_64 rng(seed);
  const TbFrame f = make_frame(rng, video::kModeLuma);
  b.start(f.frame.header);
  for (int i = 0; i < 3 * kWidth + 100; ++i) b.clock();
  ASSERT_EQ(b.words(), 9u + kWidth + 2) << "stalls at the first pixel of line 1";
  for (std::size_t k = 0; k < 3; ++k) {
    b.result(f.results[k]);
    const std::uint64_t at = b.cycle();
    while (b.words() == 9u + kWidth + 2 + k && b.cycle() < at + 10) b.clock();
    EXPECT_EQ(b.cycle() - at, 3u);
  }
  EXPECT_EQ(Bytes(b.bytes().begin(), b.bytes().end()),
            Bytes(f.bytes.begin(), f.bytes.begin() + static_cast<long>(b.bytes().size())));
}

// flush_i in mid-frame (while sending, while stalled for results, with a frame pending, with the
// next frame's start and first result in the same clock), then good frames.
TEST(STEREOWALK_TB_SUITE, FlushInMidFrame) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(43);
  std::mt19937_64 rng(seed);
  const int rounds = kFrameWords > 20000 ? 8 : 48;
  for (int round = 0; round < rounds; ++round) {
    Bench b(seed + static_cast<std::uint64_t>(round));
    std::vector<PlanFrame> plan(1);
    PlanFrame& a = plan[0];
    const int kind = round % 4;
    a.t = make_frame(rng, kind == 0 ? random_mode(rng) : static_cast<std::uint8_t>(rng() % 2));
    a.timing = random_timing(rng);
    a.next_starts_with_flush = (round / 4) % 2 == 0;
    if (kind == 0 || kind == 1) {  // while sending (a random point, the first words included)
      a.flush_after_words = kind == 0 ? rng() % kFrameWords : rng() % 12;
    } else {  // while stalled for results it will never get; kind 3: a frame pending too
      a.withhold_results = true;
      a.flush_after_cycles = kFrameWords / 2 + rng() % 100;
    }
    if (kind == 3) {
      PlanFrame pend;
      pend.t = make_frame(rng, random_mode(rng));
      pend.after_output_of = 0;
      plan.push_back(std::move(pend));
    }
    for (int k = 0; k < 2; ++k) {
      PlanFrame g;
      g.t = make_frame(rng, random_mode(rng));
      g.timing = random_timing(rng);
      if (k == 0) {
        g.after_flush_of = 0;
        g.delay = rng() % 50;
      } else {
        g.after_output_of = static_cast<int>(plan.size()) - 1;
      }
      plan.push_back(std::move(g));
    }
    const RunResult r = run(b, plan);
    check_stream(b, r);
    EXPECT_EQ(b.overflows(), 0u);
    if (HasFailure()) {
      ADD_FAILURE() << "round " << round << " (kind " << kind << ")";
      return;
    }
  }
}

// A frame start while one is pending replaces it (overflow_o); the replaced frame's results are
// discarded from the FIFO, so the frames after it stay aligned, also across a test-pattern frame
// that consumes none.
TEST(STEREOWALK_TB_SUITE, ReplacedPendingFrames) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(44);
  std::mt19937_64 rng(seed);
  const int rounds = kFrameWords > 20000 ? 3 : 24;
  for (int round = 0; round < rounds; ++round) {
    Bench b(seed + static_cast<std::uint64_t>(round));
    std::vector<PlanFrame> plan;
    auto add = [&](std::uint8_t mode, bool shown) {
      PlanFrame p;
      p.t = make_frame(rng, mode);
      p.timing = random_timing(rng);
      p.shown = shown;
      plan.push_back(std::move(p));
      return static_cast<int>(plan.size()) - 1;
    };
    const auto data_mode = [&] { return static_cast<std::uint8_t>(rng() % 2); };
    const int a = add(data_mode(), true);
    const int b1 = add(data_mode(), false);
    plan[b1].after_output_of = a;
    plan[b1].delay = rng() % 20;
    int last = b1;
    if (round % 3 == 2) {  // two replaced in a row
      const int b2 = add(data_mode(), false);
      plan[b2].after_start_of = b1;
      plan[b2].delay = 1 + rng() % 20;
      last = b2;
    }
    const int c = add(round % 3 == 1 ? video::kModeTestPattern : random_mode(rng), true);
    plan[c].after_start_of = last;
    plan[c].delay = 1 + rng() % 20;
    const int d = add(random_mode(rng), true);
    plan[d].after_output_of = c;
    plan[d].delay = rng() % 50;
    const RunResult r = run(b, plan);
    check_stream(b, r);
    EXPECT_EQ(b.overflows(), r.drops);
    if (HasFailure()) {
      ADD_FAILURE() << "round " << round;
      return;
    }
  }
}

// Results while idle are FIFO data: the FIFO holds FifoDepth + 1 (RAM and its output register);
// every result beyond pulses overflow_o and is dropped. busy_o stays low, nothing comes out.
// A flush then empties it for a good frame; idle results before a test-pattern frame do not
// disturb it either.
TEST(STEREOWALK_TB_SUITE, FifoOverflowAndIdleResults) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(45);
  Bench b(seed);
  std::mt19937_64 rng(seed);
  const std::uint64_t extra = 1 + rng() % 50;
  for (std::uint64_t i = 0; i < kFifoDepth + 1 + extra; ++i) {
    b.result(static_cast<std::uint32_t>(rng()) & 0x3ffffffu);
    EXPECT_FALSE(b.clock());
    EXPECT_FALSE(b.io().busy_o);
  }
  for (int i = 0; i < 10; ++i) b.clock();
  EXPECT_EQ(b.overflows(), extra);
  EXPECT_TRUE(b.bytes().empty());

  // A test-pattern frame consumes nothing: it goes out with the FIFO full.
  std::vector<PlanFrame> plan(1);
  plan[0].t = make_frame(rng, video::kModeTestPattern);
  RunResult r = run(b, plan);
  check_stream(b, r);

  // Flush (with the next frame's start in the same clock), then a frame that uses results.
  b.io().flush_i = 1;
  const TbFrame good = make_frame(rng, static_cast<std::uint8_t>(rng() % 2));
  b.start(good.frame.header);
  b.clock();
  const std::size_t before = b.bytes().size();
  finish_frame(b, good, 0, rng);
  EXPECT_EQ(Bytes(b.bytes().begin() + static_cast<long>(before), b.bytes().end()), good.bytes);
  EXPECT_EQ(b.overflows(), extra);
}

// Results may even arrive before their frame's start (they are just FIFO data in order).
TEST(STEREOWALK_TB_SUITE, ResultsBeforeFrameStart) {
  const std::uint64_t seed = stereowalk::rtl_test::test_seed(46);
  Bench b(seed);
  std::mt19937_64 rng(seed);
  const TbFrame f = make_frame(rng, static_cast<std::uint8_t>(rng() % 2));
  const std::size_t early = std::min<std::size_t>(kFifoDepth / 2, f.results.size());
  for (std::size_t i = 0; i < early; ++i) {
    b.result(f.results[i]);
    b.clock();
  }
  b.start(f.frame.header);
  b.clock();
  finish_frame(b, f, early, rng);
  EXPECT_EQ(b.bytes(), f.bytes);
  EXPECT_EQ(b.overflows(), 0u);
}

}  // namespace
