// The model against the float reference (stated tolerances), against ground truth on rendered
// scenes, and against OpenCV's StereoBM on scenes it has never seen.
#include <gtest/gtest.h>

#include "../common/test_seed.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "engine_config.hpp"
#include "float_stereo.hpp"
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

// Fixed point vs double precision on one pair: integer disparity equal on >= 99% of the pixels
// valid (textured, unambiguous) in both; sub-pixel within 1/16 px + 1/32 px (output rounding) on
// >= 99% of those.
void expect_close_to_float(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                           const std::string& what) {
  const EngineParams p = EngineParams::defaults();
  const hls::DisparityFrame fx = hls::compute_disparity(left, right, p);
  const reference::FloatFrame fl = reference::compute_disparity_float(left, right, p, hls::kDefaultWindow);
  long both = 0, same_int = 0, sub_ok = 0, flags_same = 0, computed = 0;
  double worst_rel = 0;
  for (int y = 0; y < left.height(); ++y)
    for (int x = 0; x < left.width(); ++x) {
      const std::uint8_t ffx = fx.flags.at(x, y), ffl = fl.flags.at(x, y);
      if (!(ffx & hls::kFlagBorder)) {
        ++computed;
        flags_same += ffx == ffl;
      }
      if (!(ffx & hls::kFlagValid) || !(ffl & hls::kFlagValid)) continue;
      ++both;
      // The model's peak disparity: disparity16 = 16 * peak + offset with |offset| <= 8, so the
      // peak is disparity16 / 16 rounded, either neighbour when the offset is exactly +-8.
      const int d16 = fx.disparity16.at(x, y);
      const int peak = (d16 + 7) / 16;
      const bool tie = d16 % 16 == 8;
      if (fl.disparity.at(x, y) == peak || (tie && fl.disparity.at(x, y) == peak + 1)) ++same_int;
      if (std::abs(fx.disparity16.at(x, y) / 16.0 - fl.subpixel.at(x, y)) <= 1.0 / 16 + 1.0 / 32)
        ++sub_ok;
      worst_rel = std::max(worst_rel, std::abs(fx.reliability.at(x, y) - fl.reliability.at(x, y)));
    }
  std::printf("%s: %ld valid in both, integer equal %.3f%%, sub-pixel within 3/32 px %.3f%%, "
              "flags equal %.3f%% of computed pixels\n",
              what.c_str(), both, 100.0 * same_int / both, 100.0 * sub_ok / both,
              100.0 * flags_same / computed);
  ASSERT_GT(both, 1000) << what;
  EXPECT_GE(double(same_int) / both, 0.99) << what;
  EXPECT_GE(double(sub_ok) / both, 0.99) << what;
  EXPECT_GE(double(flags_same) / computed, 0.98) << what;
}

TEST(ModelVsFloat, DefaultScene) {
  const auto pair = render_scene(scene::make_scene("default"), 1);
  expect_close_to_float(pair.left, pair.right, "default scene");
}

TEST(ModelVsFloat, RandomScene) {
  const std::uint64_t seed = test::test_seed(std::random_device{}());
  const auto pair = render_scene(scene::make_random_scene(seed), seed);
  expect_close_to_float(pair.left, pair.right, "random scene " + std::to_string(seed));
}

TEST(ModelVsFloat, MiddleburyTsukuba) {
  const std::string dir = std::string(STEREOWALK_TEST_DATA) + "/middlebury/tsukuba/";
  expect_close_to_float(io::read_luma(dir + "left.ppm"), io::read_luma(dir + "right.ppm"), "tsukuba");
}

struct Accuracy {
  eval::DisparityMetrics model, bm;
  eval::PairedSubpixel paired;  // a = model, b = StereoBM, on the same pixels
};

Accuracy measure(const scene::RenderedPair& pair, const EngineParams& p) {
  const auto model = hls::disparity_to_float(hls::compute_disparity(pair.left, pair.right, p));
  const auto bm = eval::stereo_bm(pair.left, pair.right, {p.disp_min, p.disp_max - p.disp_min + 1, hls::kDefaultWindow});
  return {eval::evaluate_disparity(model, pair.gt_disparity, pair.nonocc, p.disp_max),
          eval::evaluate_disparity(bm, pair.gt_disparity, pair.nonocc, p.disp_max),
          eval::paired_subpixel_rms(model, bm, pair.gt_disparity, pair.nonocc, p.disp_max)};
}

TEST(ModelVsGroundTruth, DefaultSceneBadPixelsAndSubpixelRms) {
  const auto pair = render_scene(scene::make_scene("default"), 1);
  const auto a = measure(pair, EngineParams::defaults());
  std::printf("default scene: bad-1 %.2f%%, density %.1f%%, sub-pixel RMS %.3f px\n",
              100 * a.model.bad1, 100 * a.model.density, a.model.rms);
  EXPECT_LT(a.model.bad1, 0.04);
  EXPECT_GT(a.model.density, 0.55);
  EXPECT_LT(a.model.rms, 0.16);
}

struct MeanAccuracy {
  double model_bad = 0, bm_bad = 0, model_rms = 0, bm_rms = 0, model_density = 0, bm_density = 0;
};

// Scenes the parameters were never tuned on (tuning used random scenes 1..8), twelve of them
// averaged. Fixed seeds: the comparison is a measurement, and must not depend on the draw.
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

TEST(ModelVsStereoBM, DefaultsHaveFewerBadPixelsAndSmallerSubpixelError) {
  // The reset values are conservative (a walking robot wants few wrong pixels), so the density
  // is lower than StereoBM's: stated, not hidden.
  const MeanAccuracy m = mean_over_unseen_scenes(EngineParams::defaults(), "defaults");
  EXPECT_LT(m.model_bad, m.bm_bad);
  EXPECT_LT(m.model_rms, m.bm_rms);
  EXPECT_GT(m.model_density, 0.6 * m.bm_density);
}

TEST(ModelVsStereoBM, DenseConfigHasFewerBadPixelsAtNoLowerDensity) {
  const cli::EngineConfig config =
      cli::load_engine_config(std::string(STEREOWALK_CONFIGS) + "/dense.json");
  const MeanAccuracy m = mean_over_unseen_scenes(config.params, "configs/dense.json");
  EXPECT_LT(m.model_bad, m.bm_bad);
  EXPECT_GE(m.model_density, m.bm_density);
  EXPECT_LT(m.model_rms, m.bm_rms);
}

TEST(Reliability, TexturelessSheetIsLowAndCarpetHigh) {
  const auto pair = render_scene(scene::make_scene("sheet"), 3);
  const auto f = hls::compute_disparity(pair.left, pair.right, EngineParams::defaults());
  // Sheet: bright pixels whose 9x9 neighbourhood is all bright (away from the sheet's edges).
  long sheet = 0, sheet_valid = 0, carpet = 0, carpet_valid = 0;
  double sheet_rel = 0, carpet_rel = 0;
  for (int y = 8; y < pair.left.height() - 8; ++y)
    for (int x = 70; x < pair.left.width() - 8; ++x) {
      int lo = 255, hi = 0;
      for (int j = -4; j <= 4; ++j)
        for (int i = -4; i <= 4; ++i) {
          lo = std::min<int>(lo, pair.left.at(x + i, y + j));
          hi = std::max<int>(hi, pair.left.at(x + i, y + j));
        }
      const bool valid = f.flags.at(x, y) & hls::kFlagValid;
      if (lo > 190) {
        ++sheet;
        sheet_valid += valid;
        sheet_rel += f.reliability.at(x, y);
      } else if (hi < 170 && std::isfinite(pair.gt_disparity.at(x, y))) {
        ++carpet;
        carpet_valid += valid;
        carpet_rel += f.reliability.at(x, y);
      }
    }
  ASSERT_GT(sheet, 2000);
  ASSERT_GT(carpet, 2000);
  std::printf("sheet: %ld px, %.1f%% valid, mean reliability %.1f; carpet: %ld px, %.1f%% valid, "
              "mean reliability %.1f\n",
              sheet, 100.0 * sheet_valid / sheet, sheet_rel / sheet, carpet,
              100.0 * carpet_valid / carpet, carpet_rel / carpet);
  EXPECT_LT(double(sheet_valid) / sheet, 0.05);
  EXPECT_LT(sheet_rel / sheet, 10.0);
  EXPECT_GT(double(carpet_valid) / carpet, 0.6);
  EXPECT_GT(carpet_rel / carpet, 4 * sheet_rel / sheet + 20);
}

TEST(Reliability, StripesAreFlaggedAmbiguous) {
  const auto pair = render_scene(scene::make_stripes_scene(), 4);
  const auto f = hls::compute_disparity(pair.left, pair.right, EngineParams::defaults());
  // The panel fills the upper part of the view: pixels nearer than 1.2 m above the floor line.
  long panel = 0, ambiguous = 0, valid_wrong = 0;
  for (int y = 4; y < pair.left.height() / 2; ++y)
    for (int x = 70; x < pair.left.width() - 4; ++x) {
      if (!(pair.gt_depth.at(x, y) < 1.2f)) continue;
      ++panel;
      const std::uint8_t fl = f.flags.at(x, y);
      ambiguous += (fl & hls::kFlagAmbiguous) != 0;
      if ((fl & hls::kFlagValid) &&
          std::abs(f.disparity16.at(x, y) / 16.0 - pair.gt_disparity.at(x, y)) > 1.0)
        ++valid_wrong;
    }
  ASSERT_GT(panel, 5000);
  std::printf("stripes: %ld panel px, %.1f%% ambiguous, %.2f%% valid but wrong\n", panel,
              100.0 * ambiguous / panel, 100.0 * valid_wrong / panel);
  EXPECT_GT(double(ambiguous) / panel, 0.6);
  EXPECT_LT(double(valid_wrong) / panel, 0.03);
}

TEST(Invariance, GainAndOffsetOfOneCamera) {
  // The same scene and noise, the right camera's response changed from gain 1, offset 0 to
  // gain 1.3, offset -25: normalized correlation should not care.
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
  long both = 0, same = 0, close = 0;
  for (int y = 0; y < fa.flags.height(); ++y)
    for (int x = 0; x < fa.flags.width(); ++x) {
      if (!(fa.flags.at(x, y) & fb.flags.at(x, y) & hls::kFlagValid)) continue;
      ++both;
      const int diff = std::abs(fa.disparity16.at(x, y) - fb.disparity16.at(x, y));
      same += diff == 0;
      close += diff <= 1;
    }
  std::printf("gain/offset: %ld valid in both, %.2f%% identical, %.2f%% within 1/16 px\n", both,
              100.0 * same / both, 100.0 * close / both);
  ASSERT_GT(both, 20000);
  EXPECT_GT(double(close) / both, 0.97);
  // StereoBM's SAD, for contrast, is not invariant (reported, not asserted).
  const eval::BaselineOptions bo{0, 64, hls::kDefaultWindow};
  const auto ba = eval::stereo_bm(a.left, a.right, bo), bb = eval::stereo_bm(b.left, b.right, bo);
  long bm_both = 0, bm_close = 0;
  for (int y = 0; y < ba.height(); ++y)
    for (int x = 0; x < ba.width(); ++x)
      if (std::isfinite(ba.at(x, y)) && std::isfinite(bb.at(x, y))) {
        ++bm_both;
        bm_close += std::abs(ba.at(x, y) - bb.at(x, y)) <= 1.0f / 16;
      }
  std::printf("StereoBM on the same pairs: %.2f%% within 1/16 px\n", 100.0 * bm_close / std::max(1L, bm_both));
}

}  // namespace
}  // namespace stereowalk
