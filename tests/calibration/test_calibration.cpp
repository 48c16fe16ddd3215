// SPDX-License-Identifier: Apache-2.0
// calibration::calibrate on checkerboards rendered with the simulator's real cameras: what it
// recovers against the truth (scene::true_calibration), rows after rectifying pairs it did not
// see, and bad input refused with the input named.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "../common/test_seed.hpp"
#include "stereowalk/calibration/calibration.hpp"
#include "stereowalk/scene/checkerboard.hpp"
#include "stereowalk/scene/real_cameras.hpp"
#include "stereowalk/scene/renderer.hpp"

namespace {

namespace calibration = stereowalk::calibration;
namespace geometry = stereowalk::geometry;
namespace scene = stereowalk::scene;
namespace fs = std::filesystem;

constexpr int kCalibrationViews = 16;
constexpr int kHeldOutViews = 4;

class RenderedBoards : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::uint64_t seed = stereowalk::test::test_seed(5);
    rig_ = scene::make_head_rig();
    rig_.real = scene::RealCameras{};
    const scene::World world = scene::checkerboard_world(board_);
    const auto views =
        scene::checkerboard_views(rig_, board_, kCalibrationViews + kHeldOutViews, seed);
    for (std::size_t i = 0; i < views.size(); ++i) {
      const scene::RenderedPair pair = scene::render(world, views[i], {}, seed + i, 2);
      auto& set = i < kCalibrationViews ? pairs_ : held_out_;
      set.push_back({std::to_string(i), pair.left, pair.right});
    }
    result_ = calibration::calibrate(pairs_, pattern());
  }
  static calibration::BoardPattern pattern() {
    return {board_.columns, board_.rows, board_.square};
  }
  static inline scene::CalibrationBoard board_;
  static inline scene::CameraRig rig_;
  static inline std::vector<calibration::ImagePair> pairs_, held_out_;
  static inline calibration::Result result_;
};

TEST_F(RenderedBoards, CalibrationRecoversTheSimulatedCameras) {
  const calibration::Result& r = result_;
  for (const std::string& id : r.rejected) std::printf("board not found in pair %s\n", id.c_str());
  EXPECT_EQ(r.used.size(), pairs_.size());
  const geometry::StereoCalibration& found = *r.camera.calibration;
  const geometry::StereoCamera truth = scene::true_calibration(rig_);
  const geometry::StereoCalibration& t = *truth.calibration;
  std::printf("RMS: left %.3f px, right %.3f px, stereo %.3f px\n", r.left_rms_px, r.right_rms_px,
              r.stereo_rms_px);
  for (const auto& [name, f, g] : {std::tuple{"left", found.left, t.left},
                                   std::tuple{"right", found.right, t.right}}) {
    std::printf("%s: fx %.3f (true %.3f), fy %.3f (%.3f), cx %.2f (%.2f), cy %.2f (%.2f), "
                "k1 %.4f (%.4f), k2 %.4f (%.4f)\n",
                name, f.fx, g.fx, f.fy, g.fy, f.cx, g.cx, f.cy, g.cy, f.distortion[0],
                g.distortion[0], f.distortion[1], g.distortion[1]);
    EXPECT_NEAR(f.fx, g.fx, 0.005 * g.fx) << name;
    EXPECT_NEAR(f.fy, g.fy, 0.005 * g.fy) << name;
  }
  const double baseline = found.translation.norm(), true_baseline = t.translation.norm();
  std::printf("baseline %.5f m (true %.5f), rectified %.5f m (true %.5f), rectified fx %.3f "
              "(true %.3f)\n",
              baseline, true_baseline, r.camera.baseline, truth.baseline, r.camera.fx, truth.fx);
  EXPECT_NEAR(baseline, true_baseline, 0.01 * true_baseline);
  EXPECT_NEAR(r.camera.baseline, truth.baseline, 0.01 * truth.baseline);
  EXPECT_LT(r.stereo_rms_px, 0.3);
  EXPECT_FALSE(r.camera.check()) << *r.camera.check();
}

// The corners' rows after rectification: the same in both images of a pair not used to
// calibrate, within 0.1 px; with the true calibration for comparison (the corners' own noise).
TEST_F(RenderedBoards, RectifiedCornersShareTheirRow) {
  const geometry::StereoCamera truth = scene::true_calibration(rig_);
  for (const geometry::StereoCamera* camera :
       {static_cast<const geometry::StereoCamera*>(&result_.camera), &truth}) {
    const geometry::StereoCalibration& c = *camera->calibration;
    const auto k = [](const geometry::LensIntrinsics& l) {
      return cv::Mat((cv::Mat_<double>(3, 3) << l.fx, 0, l.cx, 0, l.fy, l.cy, 0, 0, 1));
    };
    const auto d = [](const geometry::LensIntrinsics& l) {
      return cv::Mat(1, 5, CV_64F, const_cast<double*>(l.distortion.data())).clone();
    };
    const auto mat = [](const auto& m) {
      cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
      for (int i = 0; i < out.rows; ++i)
        for (int j = 0; j < out.cols; ++j) out.at<double>(i, j) = m(i, j);
      return out;
    };
    double sum_sq = 0, worst = 0;
    long n = 0;
    for (const calibration::ImagePair& pair : held_out_) {
      auto left = calibration::find_corners(pair.left, pattern());
      auto right = calibration::find_corners(pair.right, pattern());
      ASSERT_TRUE(left && right) << "pair " << pair.id;
      if ((left->back() - left->front()).dot(right->back() - right->front()) < 0)
        std::reverse(right->begin(), right->end());
      std::vector<cv::Point2d> raw_left, raw_right, rect_left, rect_right;
      for (std::size_t i = 0; i < left->size(); ++i) {
        raw_left.emplace_back((*left)[i].x(), (*left)[i].y());
        raw_right.emplace_back((*right)[i].x(), (*right)[i].y());
      }
      cv::undistortPoints(raw_left, rect_left, k(c.left), d(c.left), mat(c.rect_left),
                          mat(c.proj_left));
      cv::undistortPoints(raw_right, rect_right, k(c.right), d(c.right), mat(c.rect_right),
                          mat(c.proj_right));
      for (std::size_t i = 0; i < rect_left.size(); ++i) {
        const double dy = rect_left[i].y - rect_right[i].y;
        sum_sq += dy * dy;
        worst = std::max(worst, std::abs(dy));
        ++n;
      }
    }
    const double rms = std::sqrt(sum_sq / static_cast<double>(n));
    std::printf("%s calibration: %ld held-out corners, row difference %.3f px RMS, %.3f px "
                "worst\n",
                camera == &truth ? "true" : "found", n, rms, worst);
    EXPECT_LT(rms, 0.1);
  }
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stereowalk_calibration_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const calibration::CalibrationError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(BadInput, IsRefusedNamingTheInput) {
  EXPECT_NE(error_of([] { calibration::parse_pattern("9by6", 0.03); }).find("'9by6'"),
            std::string::npos);
  EXPECT_NE(error_of([] { calibration::parse_pattern("1x6", 0.03); }).find("'1x6'"),
            std::string::npos);
  EXPECT_NE(error_of([] { calibration::parse_pattern("9x6x", 0.03); }).find("'9x6x'"),
            std::string::npos);
  EXPECT_NE(error_of([] { calibration::parse_pattern("9x6", -1); }).find("--square"),
            std::string::npos);
  const calibration::BoardPattern p = calibration::parse_pattern("7x5", 0.025);
  EXPECT_EQ(p.columns, 7);
  EXPECT_EQ(p.rows, 5);

  const fs::path missing = dir_ / "nowhere";
  EXPECT_NE(error_of([&] { calibration::list_image_pairs(missing); }).find(missing.string()),
            std::string::npos);
  EXPECT_NE(error_of([&] { calibration::list_image_pairs(dir_); }).find("no image pairs"),
            std::string::npos);
  std::ofstream(dir_ / "left_003.png") << "x";
  EXPECT_NE(error_of([&] { calibration::list_image_pairs(dir_); }).find("left_003.png"),
            std::string::npos);
  std::ofstream(dir_ / "right_003.png") << "x";
  std::ofstream(dir_ / "right_001.png") << "x";
  std::ofstream(dir_ / "left_001.png") << "x";
  const auto pairs = calibration::list_image_pairs(dir_);
  ASSERT_EQ(pairs.size(), 2U);
  EXPECT_EQ(pairs[0].id, "001");

  // Blank images: no board anywhere.
  std::vector<calibration::ImagePair> blank(6, {"", stereowalk::Plane<std::uint8_t>(352, 288, 128),
                                                stereowalk::Plane<std::uint8_t>(352, 288, 128)});
  for (std::size_t i = 0; i < blank.size(); ++i) blank[i].id = "blank" + std::to_string(i);
  const std::string e = error_of([&] { calibration::calibrate(blank, p); });
  EXPECT_NE(e.find("not found in pairs blank0"), std::string::npos) << e;
}

}  // namespace
