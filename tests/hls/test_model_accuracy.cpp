// SPDX-License-Identifier: Apache-2.0
// The model against a second implementation of its specification (bit for bit, on rendered
// scenes and a real photograph), against ground truth on rendered scenes, and against OpenCV's
// StereoBM on scenes it has never seen. Every test prints what it measured.
#include <gtest/gtest.h>

#include "../common/test_seed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "census_reference.hpp"
#include "engine_config.hpp"
#include "stereowalk/eval/metrics.hpp"
#include "stereowalk/eval/opencv_baselines.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/io/image_io.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk {
namespace {

using hls::EngineParams;

scene::RenderedPair render_scene(const scene::World& world, std::uint64_t seed,
                                 const scene::SensorModel& sensor = {}) {
  return scene::render(world, scene::make_head_rig(), sensor, seed);
}

// Pixels whose disparity, reliability or flags differ (the first few reported).
long count_differences(const hls::DisparityFrame& a, const hls::DisparityFrame& b,
                       const std::string& what) {
  long differ = 0;
  for (int y = 0; y < a.flags.height(); ++y)
    for (int x = 0; x < a.flags.width(); ++x) {
      const bool same = a.disparity16.at(x, y) == b.disparity16.at(x, y) &&
                        a.reliability.at(x, y) == b.reliability.at(x, y) &&
                        a.flags.at(x, y) == b.flags.at(x, y);
      if (!same && ++differ <= 5)
        ADD_FAILURE() << what << ": pixel (" << x << "," << y << "): disparity16 "
                      << a.disparity16.at(x, y) << " vs " << b.disparity16.at(x, y)
                      << ", reliability " << int(a.reliability.at(x, y)) << " vs "
                      << int(b.reliability.at(x, y)) << ", flags " << int(a.flags.at(x, y))
                      << " vs " << int(b.flags.at(x, y));
    }
  return differ;
}

// The model and the reference must agree on every bit of every pixel.
void expect_equals_reference(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                             const EngineParams& p, int window, const std::string& what) {
  const hls::DisparityFrame model = hls::compute_disparity(left, right, p, window);
  const hls::DisparityFrame ref = reference::compute_disparity_reference(left, right, p, window);
  EXPECT_EQ(model.disp_offset, ref.disp_offset);
  long computed = 0, valid = 0;
  for (int y = 0; y < left.height(); ++y)
    for (int x = 0; x < left.width(); ++x) {
      computed += !(model.flags.at(x, y) & hls::kFlagBorder);
      valid += (model.flags.at(x, y) & hls::kFlagValid) != 0;
    }
  const long differ = count_differences(model, ref, what);
  std::printf("%s (%dx%d, window %d, %s): %ld computed, %ld VALID, %ld differ\n", what.c_str(),
              left.width(), left.height(), window, hls::describe(p).c_str(), computed, valid,
              differ);
  EXPECT_EQ(differ, 0) << what;
  EXPECT_GT(valid, computed / 10) << what << ": too few VALID pixels to mean much";
}

Plane<std::uint8_t> crop(const Plane<std::uint8_t>& img, int x0, int y0, int w, int h) {
  Plane<std::uint8_t> out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = img.at(x0 + x, y0 + y);
  return out;
}

TEST(ModelVsReference, DefaultScene) {
  const auto pair = render_scene(scene::make_scene("default"), 1);
  expect_equals_reference(pair.left, pair.right, EngineParams::defaults(), hls::kDefaultWindow,
                          "default scene");
}

TEST(ModelVsReference, RandomSceneWithRandomParameters) {
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  std::mt19937_64 rng(seed);
  const auto pair = render_scene(scene::make_random_scene(seed), seed);
  EngineParams p = EngineParams::defaults();
  p.disp_offset = static_cast<std::uint8_t>(rng() % 16);
  p.disp_min = static_cast<std::uint8_t>(rng() % 8);
  p.disp_max = static_cast<std::uint8_t>(std::min<unsigned>(63, p.disp_min + 2 + rng() % 62));
  p.uniqueness = static_cast<std::uint8_t>(rng() % 64);
  p.lr_max_diff = static_cast<std::uint8_t>(rng() % 4);
  p.reliability_min = static_cast<std::uint8_t>(rng() % 32);
  const std::array<int, 4> windows{5, 7, 9, 11};
  expect_equals_reference(pair.left, pair.right, p, windows[rng() % 4],
                          "random scene " + std::to_string(seed));
}

TEST(ModelVsReference, MiddleburyCrops) {
  // Real photographs (crops, to stay fast): tsukuba with the defaults, cones (disparities up
  // to about 55 px) searched from an offset of 12.
  const std::string data = std::string(STEREOWALK_TEST_DATA) + "/middlebury/";
  const auto tl = io::read_luma(data + "tsukuba/left.ppm"),
             tr = io::read_luma(data + "tsukuba/right.ppm");
  expect_equals_reference(crop(tl, 100, 60, 200, 120), crop(tr, 100, 60, 200, 120),
                          EngineParams::defaults(), hls::kDefaultWindow, "tsukuba crop");
  const auto cl = io::read_luma(data + "cones/left.png"),
             cr = io::read_luma(data + "cones/right.png");
  EngineParams p = EngineParams::defaults();
  p.disp_offset = 12;
  p.disp_max = 50;
  expect_equals_reference(crop(cl, 150, 100, 240, 120), crop(cr, 150, 100, 240, 120), p, 7,
                          "cones crop");
}

struct Accuracy {
  eval::DisparityMetrics model, bm;
  eval::PairedSubpixel paired;  // a = model, b = StereoBM, on the same pixels
};

Accuracy measure(const scene::RenderedPair& pair, const EngineParams& p) {
  const cli::SearchedRange range = cli::searched_range(p);
  const auto max_truth = static_cast<float>(range.max);
  const auto model = hls::disparity_to_float(hls::compute_disparity(pair.left, pair.right, p));
  const auto bm = eval::stereo_bm(pair.left, pair.right,
                                  {range.min, range.max - range.min + 1, hls::kDefaultWindow});
  return {eval::evaluate_disparity(model, pair.gt_disparity, pair.nonocc, max_truth),
          eval::evaluate_disparity(bm, pair.gt_disparity, pair.nonocc, max_truth),
          eval::paired_subpixel_rms(model, bm, pair.gt_disparity, pair.nonocc, max_truth)};
}

TEST(ModelVsGroundTruth, DefaultSceneBadPixelsAndSubpixelRms) {
  const auto pair = render_scene(scene::make_scene("default"), 1);
  const auto a = measure(pair, EngineParams::defaults());
  std::printf("default scene: bad-1 %.2f%%, density %.1f%%, sub-pixel RMS %.3f px | StereoBM "
              "bad-1 %.2f%%, density %.1f%%, sub-pixel RMS %.3f px\n",
              100 * a.model.bad1, 100 * a.model.density, a.model.rms, 100 * a.bm.bad1,
              100 * a.bm.density, a.bm.rms);
  EXPECT_LT(a.model.bad1, 0.04);
  EXPECT_GT(a.model.density, 0.55);
  EXPECT_LT(a.model.rms, 0.16);
}

struct MeanAccuracy {
  double model_bad = 0, bm_bad = 0, model_rms = 0, bm_rms = 0, model_density = 0, bm_density = 0;
};

// Twelve random scenes, none of those the parameters were chosen on (real photographs, and
// random scenes 1..8 before them), averaged. Fixed seeds: the comparison is a measurement and
// must not depend on the draw.
MeanAccuracy mean_over_unseen_scenes(const EngineParams& p, const char* what) {
  const int scenes = 12;
  MeanAccuracy m;
  for (int i = 0; i < scenes; ++i) {
    const std::uint64_t seed = 1001 + static_cast<std::uint64_t>(i);
    const auto pair = render_scene(scene::make_random_scene(seed), seed);
    const auto a = measure(pair, p);
    std::printf("%s, seed %llu: model bad-1 %.2f%% density %.1f%% | StereoBM bad-1 %.2f%% "
                "density %.1f%% | sub-pixel RMS on %ld common pixels: model %.3f, StereoBM %.3f\n",
                what, static_cast<unsigned long long>(seed), 100 * a.model.bad1,
                100 * a.model.density, 100 * a.bm.bad1, 100 * a.bm.density, a.paired.pixels,
                a.paired.rms_a, a.paired.rms_b);
    m.model_bad += a.model.bad1 / scenes;
    m.bm_bad += a.bm.bad1 / scenes;
    m.model_rms += a.paired.rms_a / scenes;
    m.bm_rms += a.paired.rms_b / scenes;
    m.model_density += a.model.density / scenes;
    m.bm_density += a.bm.density / scenes;
  }
  std::printf("%s, mean: model bad-1 %.2f%% density %.1f%% common-pixel RMS %.3f | StereoBM "
              "bad-1 %.2f%% density %.1f%% common-pixel RMS %.3f\n",
              what, 100 * m.model_bad, 100 * m.model_density, m.model_rms, 100 * m.bm_bad,
              100 * m.bm_density, m.bm_rms);
  return m;
}

TEST(ModelVsStereoBM, DefaultsHaveFewerBadPixelsAtNoLowerDensityAndSmallerSubpixelError) {
  const MeanAccuracy m = mean_over_unseen_scenes(EngineParams::defaults(), "defaults");
  EXPECT_LT(m.model_bad, m.bm_bad);
  EXPECT_GE(m.model_density, m.bm_density);
  EXPECT_LT(m.model_rms, m.bm_rms);
}

TEST(Reliability, TexturelessSheetIsNotValidAndCarpetIs) {
  // The margin to the second candidate: on a blank sheet every level costs about the same (the
  // codes are sensor noise or all zero), on the carpet one level stands out.
  const auto pair = render_scene(scene::make_scene("sheet"), 3);
  const auto f = hls::compute_disparity(pair.left, pair.right, EngineParams::defaults());
  // Sheet: bright pixels whose 9x9 neighbourhood is all bright (away from the sheet's edges).
  long sheet = 0, sheet_valid = 0, sheet_valid_right = 0, carpet = 0, carpet_valid = 0;
  double sheet_rel = 0, carpet_rel = 0;
  const int q = hls::window_reach(hls::kDefaultWindow);
  for (int y = q; y < pair.left.height() - q; ++y)
    for (int x = q + 63; x < pair.left.width() - q; ++x) {
      int lo = 255, hi = 0;
      for (int j = -4; j <= 4; ++j)
        for (int i = -4; i <= 4; ++i) {
          lo = std::min<int>(lo, pair.left.at(x + i, y + j));
          hi = std::max<int>(hi, pair.left.at(x + i, y + j));
        }
      const bool valid = f.flags.at(x, y) & hls::kFlagValid;
      const bool right =
          std::abs(f.disparity16.at(x, y) / 16.0 - pair.gt_disparity.at(x, y)) <= 1.0;
      if (lo > 190) {
        ++sheet;
        sheet_valid += valid;
        sheet_valid_right += valid && right;
        sheet_rel += f.reliability.at(x, y);
      } else if (hi < 170 && std::isfinite(pair.gt_disparity.at(x, y))) {
        ++carpet;
        carpet_valid += valid;
        carpet_rel += f.reliability.at(x, y);
      }
    }
  ASSERT_GT(sheet, 2000);
  ASSERT_GT(carpet, 2000);
  std::printf("sheet: %ld px, %.1f%% VALID (%.1f%% VALID within 1 px of the truth), mean "
              "reliability %.1f; carpet: %ld px, %.1f%% VALID, mean reliability %.1f\n",
              sheet, 100.0 * sheet_valid / sheet, 100.0 * sheet_valid_right / sheet,
              sheet_rel / sheet, carpet,
              100.0 * carpet_valid / carpet, carpet_rel / carpet);
  EXPECT_LT(double(sheet_valid) / sheet, 0.05);
  EXPECT_GT(double(carpet_valid) / carpet, 0.6);
  EXPECT_GT(carpet_rel / carpet, 4 * sheet_rel / sheet);
}

TEST(Reliability, StripesWithPeriodInTheRangeAreAmbiguous) {
  // 10 to 14 px stripes repeat within the 64 searched levels: the level one period away costs
  // as little as the true one, so the uniqueness test must reject most of the panel. What stays
  // VALID is not all right: with the register defaults 9.4% of the panel is VALID at a wrong
  // period (the correlation engine before census costs had under 3%; UNIQUENESS 40 gets the
  // census engine to 1.7% but costs four real scenes their density, docs/ARCHITECTURE.md).
  const auto pair = render_scene(scene::make_stripes_scene(), 4);
  const auto f = hls::compute_disparity(pair.left, pair.right, EngineParams::defaults());
  // The panel fills the upper part of the view: pixels nearer than 1.2 m above the floor line.
  const int q = hls::window_reach(hls::kDefaultWindow);
  long panel = 0, ambiguous = 0, valid = 0, valid_wrong = 0;
  for (int y = q; y < pair.left.height() / 2; ++y)
    for (int x = q + 63; x < pair.left.width() - q; ++x) {
      if (!(pair.gt_depth.at(x, y) < 1.2f)) continue;
      ++panel;
      const std::uint8_t fl = f.flags.at(x, y);
      ambiguous += (fl & hls::kFlagAmbiguous) != 0;
      if (fl & hls::kFlagValid) {
        ++valid;
        valid_wrong += std::abs(f.disparity16.at(x, y) / 16.0 - pair.gt_disparity.at(x, y)) > 1.0;
      }
    }
  ASSERT_GT(panel, 5000);
  std::printf("stripes: %ld panel px, %.1f%% AMBIGUOUS, %.1f%% VALID, %.2f%% VALID but wrong\n",
              panel, 100.0 * ambiguous / panel, 100.0 * valid / panel,
              100.0 * valid_wrong / panel);
  EXPECT_GT(double(ambiguous) / panel, 0.7);
  EXPECT_LT(double(valid_wrong) / panel, 0.11);
}

// A strictly increasing map onto 0..255 of the grey levels present in an image: a gamma of 0.6
// on the levels, kept inside the room each level has (rank i of n present levels: i .. 255 - (n -
// 1 - i)) and pushed apart where rounding would merge two of them.
std::array<int, 256> gamma_on_present_levels(const Plane<std::uint8_t>& img, int& levels) {
  std::array<bool, 256> present{};
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) present[img.at(x, y)] = true;
  levels = static_cast<int>(std::count(present.begin(), present.end(), true));
  std::array<int, 256> map{};
  int rank = 0, previous = -1;
  for (int v = 0; v < 256; ++v) {
    if (!present[v]) continue;
    const int g = static_cast<int>(std::lround(255.0 * std::pow(v / 255.0, 0.6)));
    map[v] = std::max(previous + 1, std::clamp(g, rank, 255 - (levels - 1 - rank)));
    previous = map[v];
    ++rank;
  }
  return map;
}

TEST(Invariance, MonotonicRemapOfOneCameraChangesNoBit) {
  // Census costs see only the order of grey levels: a gamma curve on the right camera (every
  // level present stays distinct) must leave every output bit as it was.
  const auto pair = render_scene(scene::make_scene("default"), 9);
  int levels = 0;
  const std::array<int, 256> map = gamma_on_present_levels(pair.right, levels);
  Plane<std::uint8_t> right(pair.right.width(), pair.right.height());
  long changed = 0;
  for (int y = 0; y < right.height(); ++y)
    for (int x = 0; x < right.width(); ++x) {
      const int v = map[pair.right.at(x, y)];
      ASSERT_TRUE(v >= 0 && v <= 255) << v;
      right.at(x, y) = static_cast<std::uint8_t>(v);
      changed += right.at(x, y) != pair.right.at(x, y);
    }
  const EngineParams p = EngineParams::defaults();
  const hls::DisparityFrame a = hls::compute_disparity(pair.left, pair.right, p);
  const hls::DisparityFrame b = hls::compute_disparity(pair.left, right, p);
  const long differ = count_differences(a, b, "gamma 0.6 on the right camera");
  // StereoBM's SAD, for contrast, is not invariant (reported, not asserted).
  const eval::BaselineOptions bo{0, 64, hls::kDefaultWindow};
  const auto ba = eval::stereo_bm(pair.left, pair.right, bo),
             bb = eval::stereo_bm(pair.left, right, bo);
  long bm_both = 0, bm_same = 0;
  for (int y = 0; y < ba.height(); ++y)
    for (int x = 0; x < ba.width(); ++x)
      if (std::isfinite(ba.at(x, y)) && std::isfinite(bb.at(x, y))) {
        ++bm_both;
        bm_same += ba.at(x, y) == bb.at(x, y);
      }
  std::printf("gamma 0.6 on the right camera's %d levels: %.1f%% of its pixels changed; engine: "
              "%ld pixels differ; StereoBM: %.2f%% of the pixels estimated in both unchanged\n",
              levels, 100.0 * changed / (right.width() * right.height()), differ,
              100.0 * bm_same / std::max(1L, bm_both));
  EXPECT_GT(changed, right.width() * right.height() / 2);  // the map did change the image
  EXPECT_EQ(differ, 0);
}

TEST(Invariance, GainAndOffsetOfOneCamera) {
  // The same scene and noise, the right camera's response changed from gain 1, offset 0 to
  // gain 1.3, offset -25. The renderer applies it before rounding to 8 bits, so levels that
  // were equal may now differ and dark ones clip at 0: nearly, not exactly, the same bits.
  scene::SensorModel plain;
  plain.right_gain = 1.0;
  plain.right_offset = 0.0;
  scene::SensorModel changed = plain;
  changed.right_gain = 1.3;
  changed.right_offset = -25.0;
  const auto world = scene::make_scene("default");
  const auto a = render_scene(world, 9, plain);
  const auto b = render_scene(world, 9, changed);
  const EngineParams p = EngineParams::defaults();
  const auto fa = hls::compute_disparity(a.left, a.right, p);
  const auto fb = hls::compute_disparity(b.left, b.right, p);
  long both = 0, same = 0, close = 0, valid_a = 0, valid_b = 0;
  for (int y = 0; y < fa.flags.height(); ++y)
    for (int x = 0; x < fa.flags.width(); ++x) {
      valid_a += (fa.flags.at(x, y) & hls::kFlagValid) != 0;
      valid_b += (fb.flags.at(x, y) & hls::kFlagValid) != 0;
      if (!(fa.flags.at(x, y) & fb.flags.at(x, y) & hls::kFlagValid)) continue;
      ++both;
      const int diff = std::abs(fa.disparity16.at(x, y) - fb.disparity16.at(x, y));
      same += diff == 0;
      close += diff <= 1;
    }
  std::printf("gain/offset: %ld and %ld VALID, %ld in both, %.2f%% identical, %.2f%% within "
              "1/16 px\n",
              valid_a, valid_b, both, 100.0 * same / both, 100.0 * close / both);
  ASSERT_GT(both, 20000);
  EXPECT_GT(double(close) / both, 0.97);
}

}  // namespace
}  // namespace stereowalk
