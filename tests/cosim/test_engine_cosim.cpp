// SPDX-License-Identifier: Apache-2.0
// The whole engine (rtl/stereo_engine.sv, Verilated) through its camera port, microcontroller
// bus and video stream, decoded by the host's decoder, against the model on every pixel:
// rendered scenes, Middlebury pairs cropped/padded to the engine's size, noise, black, white and
// saturated frames, random camera stalls, a reset and a soft reset in mid-frame, a parameter
// change in mid-frame, DISP_OFFSET with a narrow range,
// the other output modes, the registers as the microcontroller reads them, and rectified
// frames (maps written over the bus, also while frames run; the identity map).
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/rectify_maps.hpp"
#include "../common/test_seed.hpp"
#include "stereowalk/cosim/engine_cosim.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace {

namespace cosim = stereowalk::cosim;
namespace hls = stereowalk::hls;
namespace rm = stereowalk::regmap;
using Image = stereowalk::Plane<std::uint8_t>;
using stereowalk::test::smooth_grid;
using stereowalk::test::test_seed;

const cosim::EngineGeometry kGeometry = cosim::engine_geometry();

// Every expected frame decoded and exact; `cut` frames may be rejected by the decoder (a reset
// truncates the frame on the wire).
void expect_clean(const cosim::CosimReport& r, const std::string& what, std::uint64_t cut = 0) {
  EXPECT_EQ(static_cast<int>(r.frames.size()), r.frames_expected) << what;
  EXPECT_LE(r.frames_rejected, cut) << what << ": " << r.last_rejection;
  for (const auto& f : r.frames) {
    EXPECT_TRUE(f.header_ok) << what << ": frame " << f.frame_number << " header";
    EXPECT_EQ(f.mismatches, 0) << what << ": frame " << f.frame_number << " (input "
                               << f.input_index << ")";
    for (const auto& m : f.first_mismatches)
      ADD_FAILURE() << what << ": (" << m.x << ", " << m.y << ") rtl " << m.rtl.disparity16 << "/"
                    << int{m.rtl.reliability} << "/" << int{m.rtl.flags} << " model "
                    << m.model.disparity16 << "/" << int{m.model.reliability} << "/"
                    << int{m.model.flags};
  }
}

cosim::FramePair rendered(std::uint64_t seed) {
  const auto rig = stereowalk::scene::make_head_rig();
  const auto pair = stereowalk::scene::render(stereowalk::scene::make_random_scene(seed), rig, {},
                                              seed, 2);
  return {pair.left, pair.right};
}

// The image cropped (centre) or padded (edge pixels repeated) to the engine's size.
Image fit(const Image& in) {
  Image out(kGeometry.width, kGeometry.height);
  const int ox = (in.width() - kGeometry.width) / 2, oy = (in.height() - kGeometry.height) / 2;
  for (int y = 0; y < kGeometry.height; ++y)
    for (int x = 0; x < kGeometry.width; ++x)
      out.at(x, y) = in.at(std::clamp(x + ox, 0, in.width() - 1), std::clamp(y + oy, 0, in.height() - 1));
  return out;
}

cosim::FramePair filled(std::uint8_t l, std::uint8_t r) {
  return {Image(kGeometry.width, kGeometry.height, l), Image(kGeometry.width, kGeometry.height, r)};
}

cosim::FramePair noise(std::mt19937_64& rng) {
  cosim::FramePair p = filled(0, 0);
  for (std::size_t i = 0; i < p.left.size(); ++i) {
    p.left.data()[i] = static_cast<std::uint8_t>(rng());
    p.right.data()[i] = static_cast<std::uint8_t>(rng());
  }
  return p;
}

TEST(EngineCosim, RenderedScenesBitExactAtOnePixelPerClock) {
  const std::uint64_t seed = test_seed(41);
  cosim::CosimOptions o;
  o.seed = seed;
  o.line_blanking = 0;  // pixels presented every clock within a frame
  cosim::EngineCosim sim(o);
  const auto report = sim.run({rendered(seed), rendered(seed + 1)});
  expect_clean(report, "rendered");
  const double active = static_cast<double>(kGeometry.width) * kGeometry.height;
  for (const auto& f : report.frames) {
    const double ratio = static_cast<double>(f.cycles()) / active;
    std::cout << "frame " << f.frame_number << ": " << f.cycles() << " cycles, "
              << ratio << " per pixel\n";
    if (kGeometry.num_units == hls::kMaxDisparities) {
      EXPECT_LE(ratio, 1.05);
    }
  }
  std::cout << "simulation: " << static_cast<double>(report.cycles) / report.seconds
            << " cycles/s\n";
}

TEST(EngineCosim, MiddleburyPairsBitExact) {
  const std::uint64_t seed = test_seed(42);
  std::vector<cosim::FramePair> frames;
  for (const char* name : {"tsukuba/left.ppm", "venus/left.ppm", "cones/left.png"}) {
    const std::filesystem::path left = std::filesystem::path(STEREOWALK_TEST_DATA) / "middlebury" / name;
    std::filesystem::path right = left;
    right.replace_filename("right" + left.extension().string());
    frames.push_back({fit(stereowalk::io::read_luma(left)), fit(stereowalk::io::read_luma(right))});
  }
  cosim::CosimOptions o;
  o.seed = seed;
  cosim::EngineCosim sim(o);
  // Tsukuba with the defaults, the others with the dense operating point.
  hls::EngineParams dense = hls::EngineParams::defaults();
  dense.uniqueness = 10;
  dense.lr_max_diff = 2;
  dense.reliability_min = 0;
  auto writes = cosim::parameter_writes(dense, 0, 1, 100);
  expect_clean(sim.run(frames, writes), "middlebury");
}

TEST(EngineCosim, FlatSaturatedAndNoiseFramesWithStalls) {
  for (const double stall : {0.05, 0.3}) {
    const std::uint64_t seed = test_seed(43) + static_cast<std::uint64_t>(stall * 100);
    std::cout << "stall probability " << stall << ", seed " << seed << "\n";
    std::mt19937_64 rng(seed);
    cosim::CosimOptions o;
    o.seed = seed;
    o.stall_prob = stall;
    o.line_blanking = static_cast<int>(rng() % 20);
    o.frame_blanking = static_cast<int>(rng() % 2000);
    cosim::EngineCosim sim(o);
    const std::vector<cosim::FramePair> frames = {filled(0, 0), filled(255, 255), filled(255, 0),
                                                  noise(rng)};
    expect_clean(sim.run(frames), "flat/saturated/noise, stall " + std::to_string(stall));
  }
}

// A reset pulse (asynchronous) in the middle of the second frame: that frame is lost, the
// engine resynchronizes at the next frame start and the third frame is exact.
TEST(EngineCosim, ResetInMidFrameResynchronizes) {
  const std::uint64_t seed = test_seed(44);
  cosim::CosimOptions o;
  o.seed = seed;
  const std::int64_t frame_cycles = static_cast<std::int64_t>(kGeometry.width + o.line_blanking) *
                                    kGeometry.height;
  o.reset_at = frame_cycles + frame_cycles / 3 + static_cast<std::int64_t>(seed % 1000);
  std::cout << "reset at cycle " << o.reset_at << "\n";
  cosim::EngineCosim sim(o);
  std::mt19937_64 rng(seed);
  const auto report = sim.run({rendered(seed), noise(rng), rendered(seed + 2)});
  expect_clean(report, "reset", 1);  // the frame on the wire when the reset came
  std::cout << "rejected by the decoder: " << report.frames_rejected << " (" << report.last_rejection
            << ")\n";
  ASSERT_FALSE(report.frames.empty());
  EXPECT_EQ(report.frames.back().input_index, 2) << "the frame after the reset";
}

// CTRL.SOFT_RESET in mid-frame: that frame is abandoned (the decoder may see its truncated
// stream), the next ones are exact, with parameters written in the same frame.
TEST(EngineCosim, SoftResetInMidFrameResynchronizes) {
  const std::uint64_t seed = test_seed(49);
  cosim::CosimOptions o;
  o.seed = seed;
  cosim::EngineCosim sim(o);
  hls::EngineParams p = hls::EngineParams::defaults();
  p.disp_offset = 4;
  p.disp_max = 50;
  const int mid = kGeometry.width * kGeometry.height / 2 + static_cast<int>(seed % 1000);
  const std::uint8_t enable = static_cast<std::uint8_t>(rm::kCtrlEnable.mask());
  auto writes = cosim::parameter_writes(p, 0, 1, mid - 10);
  writes.push_back({1, mid, rm::kCtrlSoftReset.address,
                    static_cast<std::uint8_t>(enable | rm::kCtrlSoftReset.mask())});
  const auto report =
      sim.run({rendered(seed), rendered(seed + 1), rendered(seed + 2), rendered(seed + 3)}, writes);
  expect_clean(report, "soft reset", 1);
  ASSERT_EQ(report.frames.size(), 3u);
  EXPECT_EQ(report.frames[0].input_index, 0);
  EXPECT_EQ(report.frames[1].input_index, 2) << "the frame after the soft reset";
  EXPECT_EQ(report.frames[1].frame.header.params, p);
}

// Parameters written while a frame runs: that frame keeps the old ones, the next takes the new.
TEST(EngineCosim, ParameterChangeInMidFrameTakesEffectAtTheNextFrame) {
  const std::uint64_t seed = test_seed(45);
  cosim::CosimOptions o;
  o.seed = seed;
  cosim::EngineCosim sim(o);
  hls::EngineParams p = hls::EngineParams::defaults();
  p.disp_min = 5;
  p.disp_max = 40;
  p.uniqueness = 90;
  const int mid = kGeometry.width * kGeometry.height / 2;
  const auto frame = rendered(seed);
  const auto report = sim.run({frame, frame}, cosim::parameter_writes(p, 0, 0, mid));
  expect_clean(report, "mid-frame change");
  ASSERT_EQ(report.frames.size(), 2u);
  EXPECT_EQ(report.frames[0].frame.header.params, hls::EngineParams::defaults());
  EXPECT_EQ(report.frames[1].frame.header.params, p);
  EXPECT_NE(report.frames[0].frame.disparity.flags, report.frames[1].frame.disparity.flags);
}

// CTRL.PARAM_HOLD: a set written over several frames under the hold is taken whole at the
// first frame start after it is released, and no frame in between sees any of it (not even
// an inconsistent half: DISP_MIN above the old DISP_MAX - 2 would be refused otherwise).
TEST(EngineCosim, ParameterHoldTakesTheSetWhole) {
  const std::uint64_t seed = test_seed(47);
  cosim::CosimOptions o;
  o.seed = seed;
  cosim::EngineCosim sim(o);
  const auto frame = rendered(seed);
  const std::uint8_t enable = static_cast<std::uint8_t>(rm::kCtrlEnable.mask());
  const std::uint8_t hold = static_cast<std::uint8_t>(enable | rm::kCtrlParamHold.mask());
  hls::EngineParams p = hls::EngineParams::defaults();
  p.disp_min = 20;
  p.disp_max = 60;
  p.lr_max_diff = 9;
  std::vector<cosim::ScheduledWrite> writes = {{0, 5, rm::kCtrlEnable.address, hold},
                                               {0, 6, rm::kDispMax.address, 21},
                                               {1, 7, rm::kDispMin.address, 20},
                                               {1, 8, rm::kLrMaxDiff.address, 9},
                                               {2, 9, rm::kDispMax.address, 60},
                                               {2, 100, rm::kCtrlEnable.address, enable}};
  const auto report = sim.run({frame, frame, frame, frame}, writes);
  expect_clean(report, "hold");
  ASSERT_EQ(report.frames.size(), 4u);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(report.frames[k].frame.header.params, hls::EngineParams::defaults()) << "frame " << k;
  EXPECT_EQ(report.frames[3].frame.header.params, p);
  EXPECT_EQ(sim.read_register(rm::kStatusInFrame.address) & rm::kStatusParamsRejected.mask(), 0);
}

// An inconsistent set (DISP_MAX < DISP_MIN + 2) is refused at the frame start: the frame keeps
// the previous set and STATUS.PARAMS_REJECTED goes up. Then the other output modes.
// DISP_OFFSET moves the 64 searched levels: an offset with a narrow range (the right image
// shifted further than 63 px in places), then the widest offset with the full range, frames back
// to back and the camera stalling.
TEST(EngineCosim, DisparityOffsetAndNarrowRangeBitExact) {
  const std::uint64_t seed = test_seed(48);
  cosim::CosimOptions o;
  o.seed = seed;
  o.stall_prob = 0.1;
  cosim::EngineCosim sim(o);
  hls::EngineParams narrow = hls::EngineParams::defaults();
  narrow.disp_offset = 20;
  narrow.disp_min = 3;
  narrow.disp_max = 9;
  narrow.lr_max_diff = 0;
  hls::EngineParams wide = hls::EngineParams::defaults();
  wide.disp_offset = 63;
  wide.disp_min = 0;
  wide.disp_max = 63;
  wide.uniqueness = 200;
  auto writes = cosim::parameter_writes(narrow, 0, 0, 10);
  const auto more = cosim::parameter_writes(wide, 0, 1, 10);
  writes.insert(writes.end(), more.begin(), more.end());
  const auto report = sim.run({rendered(seed), rendered(seed + 1), rendered(seed + 2)}, writes);
  expect_clean(report, "offset");
  ASSERT_EQ(report.frames.size(), 3u);
  EXPECT_EQ(report.frames[1].frame.header.params, narrow);
  EXPECT_EQ(report.frames[2].frame.header.params, wide);
}

TEST(EngineCosim, RejectedParametersAndOutputModes) {
  const std::uint64_t seed = test_seed(46);
  cosim::CosimOptions o;
  o.seed = seed;
  cosim::EngineCosim sim(o);
  const auto frame = rendered(seed);
  std::vector<cosim::ScheduledWrite> writes = {
      {0, 10, rm::kDispMin.address, 30}, {0, 11, rm::kDispMax.address, 31},  // rejected at frame 1
      {1, 10, rm::kDispMin.address, 0}, {1, 11, rm::kDispMax.address, 63},
      {1, 12, rm::kOutputMode.address, 1},                                     // frame 2: luma
      {2, 10, rm::kOutputMode.address, 2}};                                    // frame 3: pattern
  const auto report = sim.run({frame, frame, frame, frame}, writes);
  expect_clean(report, "modes");
  ASSERT_EQ(report.frames.size(), 4u);
  EXPECT_EQ(report.frames[1].frame.header.params, hls::EngineParams::defaults());
  EXPECT_EQ(report.frames[2].mode, 1);
  EXPECT_EQ(report.frames[3].mode, 2);
  const std::uint8_t status = sim.read_register(rm::kStatusParamsRejected.address);
  EXPECT_NE(status & rm::kStatusParamsRejected.mask(), 0) << "status " << int{status};
  EXPECT_NE(report.frames[2].frame.header.status & rm::kStatusParamsRejected.mask(), 0);
}

TEST(EngineCosim, RegistersReadBackOverTheBus) {
  cosim::CosimOptions o;
  o.seed = test_seed(47);
  cosim::EngineCosim sim(o);
  EXPECT_EQ(sim.read_register(rm::kId.address), rm::kId.reset);
  EXPECT_EQ(sim.read_register(rm::kVersion.address), rm::kVersion.reset);
  EXPECT_EQ(sim.read_register(rm::kWindow.address), kGeometry.window);
  EXPECT_EQ(sim.read_register(rm::kNumUnits.address), kGeometry.num_units);
  const auto frame = filled(10, 10);
  (void)sim.run({frame, frame, frame});
  const int lo = sim.read_register(rm::kFrameCountLo.address);
  const int hi = sim.read_register(rm::kFrameCountHi.address);
  EXPECT_EQ(lo + 256 * hi, 3);
}

// ---- Rectification ---------------------------------------------------------------------------

hls::StereoRectifyMap bent_map(double bend, double shift_left, double shift_right) {
  return {smooth_grid(kGeometry.width, kGeometry.height, bend, shift_left),
          smooth_grid(kGeometry.width, kGeometry.height, 0.8 * bend, shift_right)};
}

std::vector<cosim::ScheduledWrite> joined(std::vector<cosim::ScheduledWrite> a,
                                          const std::vector<cosim::ScheduledWrite>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Rectified frames through the whole engine, every pixel against the model of the rectified
// images (the co-simulation's mirror knows the map RAM): the camera sends a pixel every clock
// with short frame blanking, so the rectifier's last rows hold it up, and with random stalls;
// then in luma mode (the rectified left image itself).
TEST(EngineCosim, RectifiedFramesBitExactThroughTheBand) {
  const std::uint64_t seed = test_seed(48);
  const hls::StereoRectifyMap map = bent_map(-5.0, 2.0, -1.0);
  const auto frame = rendered(seed);
  for (const double stall : {0.0, 0.3}) {
    cosim::CosimOptions o;
    o.seed = seed;
    o.stall_prob = stall;
    o.line_blanking = 0;
    o.frame_blanking = 16;
    cosim::EngineCosim sim(o);
    std::vector<cosim::ScheduledWrite> writes = cosim::map_writes(map);
    writes.push_back({1, 0, rm::kOutputMode.address, 1});  // frame 2: luma
    const auto report = sim.run({frame, frame, frame}, writes);
    expect_clean(report, "rectified, stalls " + std::to_string(stall));
    ASSERT_EQ(report.frames.size(), 3u);
    const hls::DisparityFrame raw =
        hls::compute_disparity(frame.left, frame.right, hls::EngineParams::defaults());
    EXPECT_NE(report.frames[0].frame.disparity.disparity16, raw.disparity16)
        << "the frame was not rectified";
    EXPECT_EQ(report.frames[2].mode, 1);
    EXPECT_EQ(sim.read_register(rm::kRectStatusActiveMap.address), rm::kRectStatusActiveMap.mask());
    std::cout << "stalls " << stall << ": frame 0 took " << report.frames[0].cycles()
              << " cycles from its first pixel to its last word\n";
  }
}

// The identity map: the rectified engine is the unrectified one, bit for bit, frame for frame.
TEST(EngineCosim, IdentityMapGivesTheUnrectifiedEngine) {
  const std::uint64_t seed = test_seed(49);
  const auto frame = rendered(seed);
  cosim::CosimOptions o;
  o.seed = seed;
  cosim::EngineCosim plain(o);
  const auto a = plain.run({frame});
  cosim::EngineCosim rectified(o);
  const auto b = rectified.run(
      {frame}, cosim::map_writes(hls::StereoRectifyMap::identity(kGeometry.width, kGeometry.height)));
  expect_clean(a, "plain");
  expect_clean(b, "identity");
  ASSERT_EQ(a.frames.size(), 1u);
  ASSERT_EQ(b.frames.size(), 1u);
  EXPECT_EQ(a.frames[0].frame.disparity.disparity16, b.frames[0].frame.disparity.disparity16);
  EXPECT_EQ(a.frames[0].frame.disparity.reliability, b.frames[0].frame.disparity.reliability);
  EXPECT_EQ(a.frames[0].frame.disparity.flags, b.frames[0].frame.disparity.flags);
}

// A second map written over the bus while frames run on the first (into the back buffer), its
// swap requested in mid-frame: that frame and the one before keep map A, the next frames take B;
// then RECT_CTRL.ENABLE off: the last frame passes through. Every frame exact.
TEST(EngineCosim, MapWrittenWhileFramesRunTakesEffectAtTheNextFrame) {
  const std::uint64_t seed = test_seed(50);
  const auto frame = rendered(seed);
  cosim::CosimOptions o;
  o.seed = seed;
  cosim::EngineCosim sim(o);
  const int mid = kGeometry.width * kGeometry.height / 2;
  const auto writes = joined(joined(cosim::map_writes(bent_map(-5.0, 0.0, 1.0)),
                                    cosim::map_writes(bent_map(4.0, -2.0, 0.5), true, 1, 1000)),
                             {{2, mid, rm::kRectCtrlEnable.address, 0}});
  const auto report = sim.run({frame, frame, frame, frame}, writes);
  expect_clean(report, "map while frames run");
  ASSERT_EQ(report.frames.size(), 4u);
  const auto& d = [&](int k) -> const hls::DisparityFrame& {
    return report.frames[static_cast<std::size_t>(k)].frame.disparity;
  };
  EXPECT_EQ(d(0).disparity16, d(1).disparity16) << "frame 1 started before map B was complete";
  EXPECT_NE(d(1).disparity16, d(2).disparity16) << "frame 2 should use map B";
  EXPECT_EQ(d(3).disparity16,
            hls::compute_disparity(frame.left, frame.right, hls::EngineParams::defaults())
                .disparity16)
      << "frame 3 passes through";
}

}  // namespace
