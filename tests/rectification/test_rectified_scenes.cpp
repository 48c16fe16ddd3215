// SPDX-License-Identifier: Apache-2.0
// The whole chain on the simulator's real cameras: checkerboards rendered raw, calibrated
// (calibration::calibrate), the calibration's map compressed into the engine's grid
// (rectification::fit_stereo_map) and applied by the engine's rectifier (hls::rectify, the
// RTL's stage bit for bit). Then corners of boards not used to calibrate share their rows, and
// disparity on distorted rendered scenes comes back to the ideal cameras' accuracy.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/test_seed.hpp"
#include "stereowalk/calibration/calibration.hpp"
#include "stereowalk/eval/metrics.hpp"
#include "stereowalk/hls/rectify.hpp"
#include "stereowalk/hls/stereo_model.hpp"
#include "stereowalk/rectification/rectify_map.hpp"
#include "stereowalk/scene/checkerboard.hpp"
#include "stereowalk/scene/real_cameras.hpp"
#include "stereowalk/scene/renderer.hpp"
#include "stereowalk/scene/scenes.hpp"

namespace stereowalk {
namespace {

constexpr int kCalibrationViews = 16;
constexpr int kHeldOutViews = 4;

class RealCameraChain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::uint64_t seed = test::test_seed(7);
    rig_ = scene::make_head_rig();
    rig_.real = scene::RealCameras{};
    const scene::World world = scene::checkerboard_world(board_);
    const auto views =
        scene::checkerboard_views(rig_, board_, kCalibrationViews + kHeldOutViews, seed);
    std::vector<calibration::ImagePair> pairs;
    // The held-out boards finely sampled and noise-free: the corners' own noise (found in the
    // rendered images) stays well under the 0.1 px the rows are checked to.
    scene::SensorModel fine;
    fine.supersample = 8;
    fine.noise_sigma = 0.0;
    for (std::size_t i = 0; i < views.size(); ++i) {
      const scene::RenderedPair pair = scene::render(
          world, views[i], i < kCalibrationViews ? scene::SensorModel{} : fine, seed + i, 2);
      (i < kCalibrationViews ? pairs : held_out_).push_back({std::to_string(i), pair.left, pair.right});
    }
    calibrated_ = calibration::calibrate(pairs, pattern()).camera;
    fit_ = rectification::fit_stereo_map(*calibrated_.calibration, rig_.width, rig_.height);
  }
  static calibration::BoardPattern pattern() { return {board_.columns, board_.rows, board_.square}; }

  static inline scene::CalibrationBoard board_;
  static inline scene::CameraRig rig_;
  static inline std::vector<calibration::ImagePair> held_out_;
  static inline geometry::StereoCamera calibrated_;
  static inline rectification::StereoMapFit fit_;
};

// Through the engine's rectifier, the corners of each held-out board lie on the same row in
// both images: 0.1 px RMS (the check), no corner pair 0.3 px apart; raw, they are
// about a pixel apart. (The corner finder's own floor: on perfectly rectified renders of the
// same views, pairs are up to 0.1 px apart; through the true calibration's grid up to 0.23.)
TEST_F(RealCameraChain, CornersShareTheirRowThroughTheEnginesRectifier) {
  // The calibration's grid first: within 0.05 px of OpenCV's map, inside the band.
  std::printf("grid error: left max %.4f rms %.4f px, right max %.4f rms %.4f px; vertical reach "
              "%d rows (band reaches %d)\n",
              fit_.left.max_error_px, fit_.left.rms_error_px, fit_.right.max_error_px,
              fit_.right.rms_error_px, fit_.vertical_reach(),
              hls::rect_band_reach(hls::kRectDefaultBandRows));
  EXPECT_LT(fit_.max_error_px(), 0.05);
  EXPECT_LE(fit_.vertical_reach(), hls::rect_band_reach(hls::kRectDefaultBandRows));
  double worst = 0, sum_sq = 0, raw_worst = 0;
  long n = 0;
  for (const calibration::ImagePair& pair : held_out_) {
    const auto raw_left = calibration::find_corners(pair.left, pattern());
    const auto raw_right = calibration::find_corners(pair.right, pattern());
    const auto left = calibration::find_corners(hls::rectify(pair.left, fit_.map.left), pattern());
    const auto right =
        calibration::find_corners(hls::rectify(pair.right, fit_.map.right), pattern());
    ASSERT_TRUE(left && right && raw_left && raw_right) << "pair " << pair.id;
    // findChessboardCorners may start from either end of the board.
    const auto match = [](const auto& a, auto b) {
      if ((a.back() - a.front()).dot(b.back() - b.front()) < 0) std::reverse(b.begin(), b.end());
      return b;
    };
    const auto r = match(*left, *right);
    const auto rr = match(*raw_left, *raw_right);
    for (std::size_t i = 0; i < left->size(); ++i) {
      const double dy = (*left)[i].y() - r[i].y();
      worst = std::max(worst, std::abs(dy));
      sum_sq += dy * dy;
      ++n;
      raw_worst = std::max(raw_worst, std::abs((*raw_left)[i].y() - rr[i].y()));
    }
  }
  std::printf("rows of %ld corner pairs: rectified max %.3f px, rms %.3f px; raw max %.2f px\n",
              n, worst, std::sqrt(sum_sq / double(n)), raw_worst);
  EXPECT_LT(std::sqrt(sum_sq / double(n)), 0.1);
  EXPECT_LT(worst, 0.3);
  EXPECT_GT(raw_worst, 0.5) << "the raw pairs are meant to need rectification";
}

// Random scenes seen by ideal cameras, and by the real ones raw and rectified through the
// calibrated grid (truth: the rectified virtual camera's, scene::render_rectified_truth); raw,
// nearly every pixel is wrong. Rendered at 8x8 samples a pixel: at 4x4 the renderer's aliasing of
// fine textures, which differs between the raw cameras' distorted sampling grids and the ideal
// one, costs about 0.8 points of bad-1 by itself. Any bilinear resampling blurs, and census codes
// of the renderer's fine, low-contrast textures change under blur where correlation did not: the
// ideal images resampled half a pixel (the same blur, no change of geometry) already go from
// 2.70% to 3.76% bad-1, and the rectified real cameras reach 5.06%. So the rectified pairs are
// held to 1.4 times the resampled ideal ones and to twice the ideal ones (the correlation engine
// before census came within 10% of the ideal cameras; the sub-pixel RMS is bounded as before).
TEST_F(RealCameraChain, DisparityAccuracyComesBackToTheIdealCameras) {
  const hls::EngineParams params = hls::EngineParams::defaults();
  struct Sum {
    long estimated = 0, bad = 0;
    double sq = 0;
    long subpixel = 0;
    void add(const eval::DisparityMetrics& m) {
      estimated += m.estimated;
      bad += std::lround(m.bad1 * double(m.estimated));
      const long good = std::lround((1 - m.bad1) * double(m.estimated));
      sq += m.rms * m.rms * double(good);
      subpixel += good;
    }
    double bad1() const { return double(bad) / double(estimated); }
    double rms() const { return std::sqrt(sq / double(subpixel)); }
  } ideal, blurred, raw, rect;
  // The ideal images resampled half a pixel down and right: the blur any bilinear resampling
  // adds, without a change of geometry (the truth moves by nothing: both cameras shift alike).
  auto half_pixel = [](int w, int h) {
    hls::RectifyGrid g = hls::RectifyGrid::identity(w, h);
    for (auto& v : g.source_x) v = static_cast<std::int16_t>(v + hls::kRectCoordOne / 2);
    for (auto& v : g.source_y) v = static_cast<std::int16_t>(v + hls::kRectCoordOne / 2);
    return g;
  };
  scene::SensorModel fine;
  fine.supersample = 8;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const scene::World world = scene::make_random_scene(seed);
    scene::CameraRig ideal_rig = rig_;
    ideal_rig.real.reset();
    const scene::RenderedPair a = scene::render(world, ideal_rig, fine, seed, 2);
    ideal.add(eval::evaluate_disparity(
        hls::disparity_to_float(hls::compute_disparity(a.left, a.right, params)), a.gt_disparity,
        a.nonocc));
    const hls::RectifyGrid shift = half_pixel(a.left.width(), a.left.height());
    blurred.add(eval::evaluate_disparity(
        hls::disparity_to_float(hls::compute_disparity(hls::rectify(a.left, shift),
                                                       hls::rectify(a.right, shift), params)),
        a.gt_disparity, a.nonocc));
    const scene::RenderedPair b = scene::render(world, rig_, fine, seed, 2);
    const scene::RectifiedTruth truth = scene::render_rectified_truth(world, rig_, calibrated_, 2);
    raw.add(eval::evaluate_disparity(
        hls::disparity_to_float(hls::compute_disparity(b.left, b.right, params)),
        truth.disparity, truth.nonocc));
    rect.add(eval::evaluate_disparity(
        hls::disparity_to_float(hls::compute_disparity(hls::rectify(b.left, fit_.map.left),
                                                       hls::rectify(b.right, fit_.map.right),
                                                       params)),
        truth.disparity, truth.nonocc));
  }
  std::printf("bad-1 / sub-pixel RMS over 4 scenes: ideal %.2f%% / %.3f px, ideal half-pixel "
              "resampled %.2f%% / %.3f px, real raw %.2f%% / %.3f px, real rectified %.2f%% / "
              "%.3f px\n",
              100 * ideal.bad1(), ideal.rms(), 100 * blurred.bad1(), blurred.rms(),
              100 * raw.bad1(), raw.rms(), 100 * rect.bad1(), rect.rms());
  EXPECT_LE(rect.bad1(), 1.4 * blurred.bad1());
  EXPECT_LE(rect.bad1(), 2.0 * ideal.bad1());
  EXPECT_LE(rect.rms(), 1.7 * ideal.rms());
  EXPECT_GT(raw.bad1(), 0.5);
}

}  // namespace
}  // namespace stereowalk
