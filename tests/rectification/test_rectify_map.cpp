// SPDX-License-Identifier: Apache-2.0
// The rectification map: source_of against cv::initUndistortRectifyMap, the grid's error on a
// realistic stereo pair rectified by cv::stereoRectify, the identity, the map file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "stereowalk/io/io_error.hpp"
#include "stereowalk/rectification/rectify_map.hpp"

namespace stereowalk::rectification {
namespace {

constexpr int kWidth = 352, kHeight = 288;

cv::Mat to_cv(const Eigen::Matrix3d& m) {
  cv::Mat out(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.at<double>(i, j) = m(i, j);
  return out;
}
Eigen::Matrix3d to_eigen3(const cv::Mat& m) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = m.at<double>(i, j);
  return out;
}

Eigen::Matrix3d intrinsics(double fx, double fy, double cx, double cy) {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

// A pair like the simulator's real cameras: lenses a little apart, the right camera turned by
// a few tenths of a degree and 0.8 mm low; rectified by OpenCV (alpha 0, zero disparity).
geometry::StereoCalibration realistic_pair() {
  geometry::StereoCalibration c;
  c.left = {201.0, 200.5, 177.0, 142.0, {-0.03, 0.005, 0.0003, -0.0002, 0.0}};
  c.right = {199.2, 199.0, 174.0, 145.0, {-0.028, 0.004, -0.0002, 0.0003, 0.0}};
  const double deg = M_PI / 180.0;
  c.rotation = (Eigen::AngleAxisd(0.3 * deg, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(-0.2 * deg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(0.4 * deg, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  c.translation = {-0.05, 0.0008, 0.0003};
  const auto lens_matrix = [](const geometry::LensIntrinsics& l) {
    return to_cv(intrinsics(l.fx, l.fy, l.cx, l.cy));
  };
  const auto distortion = [](const geometry::LensIntrinsics& l) {
    cv::Mat d(1, 5, CV_64F);
    for (int i = 0; i < 5; ++i) d.at<double>(0, i) = l.distortion[static_cast<std::size_t>(i)];
    return d;
  };
  const cv::Mat t = (cv::Mat_<double>(3, 1) << c.translation.x(), c.translation.y(),
                     c.translation.z());
  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(lens_matrix(c.left), distortion(c.left), lens_matrix(c.right),
                    distortion(c.right), cv::Size(kWidth, kHeight), to_cv(c.rotation), t, r1, r2,
                    p1, p2, q, cv::CALIB_ZERO_DISPARITY, 0.0);
  c.rect_left = to_eigen3(r1);
  c.rect_right = to_eigen3(r2);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) {
      c.proj_left(i, j) = p1.at<double>(i, j);
      c.proj_right(i, j) = p2.at<double>(i, j);
    }
  return c;
}

constexpr geometry::Side kSides[] = {geometry::Side::Left, geometry::Side::Right};
const char* name(geometry::Side side) { return side == geometry::Side::Left ? "left" : "right"; }

// The reference the grid is fitted to is OpenCV's map; the host's lens model agrees with it.
TEST(RectifyMap, TheLensModelIsOpenCVsMap) {
  const geometry::StereoCalibration c = realistic_pair();
  for (const geometry::Side side : kSides) {
    const bool left = side == geometry::Side::Left;
    const geometry::LensIntrinsics& lens = left ? c.left : c.right;
    cv::Mat d(1, 5, CV_64F), map_x, map_y;
    for (int i = 0; i < 5; ++i) d.at<double>(0, i) = lens.distortion[static_cast<std::size_t>(i)];
    const Eigen::Matrix3d projection = (left ? c.proj_left : c.proj_right).leftCols<3>();
    cv::initUndistortRectifyMap(to_cv(intrinsics(lens.fx, lens.fy, lens.cx, lens.cy)), d,
                                to_cv(left ? c.rect_left : c.rect_right), to_cv(projection),
                                cv::Size(kWidth, kHeight), CV_32FC1, map_x, map_y);
    double worst = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const Eigen::Vector2d s = geometry::raw_from_rectified(c, side, x, y);
        worst = std::max({worst, std::abs(s.x() - map_x.at<float>(y, x)),
                          std::abs(s.y() - map_y.at<float>(y, x))});
      }
    EXPECT_LT(worst, 1e-3) << name(side) << ": float maps round to about 3e-5 px";
  }
}

TEST(RectifyMap, TheGridFitsARealisticPairWithinAFiftiethOfAPixel) {
  const StereoMapFit fit = fit_stereo_map(realistic_pair(), kWidth, kHeight);
  for (const auto& [side, f] : {std::pair{"left", &fit.left}, std::pair{"right", &fit.right}}) {
    std::printf("%s: max error %.4f px, rms %.4f px, largest shift %.2f px, vertical reach %d rows\n",
                side, f->max_error_px, f->rms_error_px, f->max_shift_px, f->vertical_reach);
    EXPECT_LT(f->max_error_px, 0.05) << side;  // the goal
    EXPECT_GT(f->max_shift_px, 3.0) << side << ": the pair is meant to need rectification";
    EXPECT_LE(f->vertical_reach, hls::rect_band_reach(hls::kRectDefaultBandRows)) << side;
    EXPECT_EQ(f->saturated_nodes, 0);
  }
  EXPECT_EQ(fit.map.left, fit.left.grid);
  EXPECT_EQ(fit.map.right, fit.right.grid);
}

TEST(RectifyMap, AnIdealCameraGivesTheIdentityGrid) {
  geometry::StereoCalibration ideal;
  ideal.left = ideal.right = {200, 200, 175.5, 143.5, {}};
  ideal.proj_left.leftCols<3>() = intrinsics(200, 200, 175.5, 143.5);
  ideal.proj_right = ideal.proj_left;
  ideal.proj_right(0, 3) = -200 * 0.05;
  const StereoMapFit fit = fit_stereo_map(ideal, kWidth, kHeight);
  EXPECT_EQ(fit.map, hls::StereoRectifyMap::identity(kWidth, kHeight));
  EXPECT_LT(fit.max_error_px(), 1e-4);
  EXPECT_EQ(fit.vertical_reach(), 0);
}

TEST(RectifyMap, RefusesWhatCannotBeFitted) {
  geometry::StereoCalibration bad = realistic_pair();
  bad.right.distortion[0] = NAN;
  EXPECT_THROW((void)fit_stereo_map(bad, kWidth, kHeight), std::invalid_argument);
  bad = realistic_pair();
  bad.proj_left.setZero();
  EXPECT_THROW((void)fit_grid(bad, geometry::Side::Left, kWidth, kHeight), std::invalid_argument);
  EXPECT_THROW((void)fit_stereo_map(realistic_pair(), 600, 288), std::invalid_argument);
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("stereowalk_test_" + std::to_string(::getpid()) + "_" + name);
}

TEST(RectifyMap, MapFileRoundTripsAndRefusesDamage) {
  const hls::StereoRectifyMap map = fit_stereo_map(realistic_pair(), kWidth, kHeight).map;
  const auto path = temp_file("map.bin");
  write_map_file(path, map, kWidth, kHeight);
  EXPECT_EQ(std::filesystem::file_size(path), 14u + 23u * 19u * 8u);
  int w = 0, h = 0;
  EXPECT_EQ(read_map_file(path, w, h), map);
  EXPECT_EQ(w, kWidth);
  EXPECT_EQ(h, kHeight);
  EXPECT_EQ(map_row_bytes(map, 3).size(), 23u * 8u);

  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto expect_refused = [&](const std::string& content, const std::string& words) {
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out << content;
    }
    try {
      (void)read_map_file(path, w, h);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const io::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expect_refused(bytes.substr(0, 10), "too short");
  expect_refused("XX" + bytes.substr(2), "bad magic");
  expect_refused(bytes + "x", "bytes");
  expect_refused(bytes.substr(0, bytes.size() - 8), "bytes");
  std::string wrong_grid = bytes;
  wrong_grid[12] = 22;
  expect_refused(wrong_grid, "23x19");
  std::filesystem::remove(path);
  EXPECT_THROW((void)read_map_file(path, w, h), io::IoError);
}

}  // namespace
}  // namespace stereowalk::rectification
