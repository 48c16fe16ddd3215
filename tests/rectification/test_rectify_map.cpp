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
struct Pair {
  CameraRectification left, right;
};
Pair realistic_pair() {
  Pair pair;
  pair.left.camera_matrix = intrinsics(201.0, 200.5, 177.0, 142.0);
  pair.left.distortion = {-0.03, 0.005, 0.0003, -0.0002, 0.0};
  pair.right.camera_matrix = intrinsics(199.2, 199.0, 174.0, 145.0);
  pair.right.distortion = {-0.028, 0.004, -0.0002, 0.0003, 0.0};
  const double deg = M_PI / 180.0;
  const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(0.3 * deg, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(-0.2 * deg, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.4 * deg, Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  cv::Mat d1(1, 5, CV_64F), d2(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) {
    d1.at<double>(0, i) = pair.left.distortion[static_cast<std::size_t>(i)];
    d2.at<double>(0, i) = pair.right.distortion[static_cast<std::size_t>(i)];
  }
  const cv::Mat t = (cv::Mat_<double>(3, 1) << -0.05, 0.0008, 0.0003);
  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(to_cv(pair.left.camera_matrix), d1, to_cv(pair.right.camera_matrix), d2,
                    cv::Size(kWidth, kHeight), to_cv(rotation), t, r1, r2, p1, p2, q,
                    cv::CALIB_ZERO_DISPARITY, 0.0);
  pair.left.rotation = to_eigen3(r1);
  pair.right.rotation = to_eigen3(r2);
  pair.left.new_camera_matrix = to_eigen3(p1(cv::Rect(0, 0, 3, 3)));
  pair.right.new_camera_matrix = to_eigen3(p2(cv::Rect(0, 0, 3, 3)));
  return pair;
}

TEST(RectifyMap, SourceOfIsOpenCVsMap) {
  const Pair pair = realistic_pair();
  for (const CameraRectification* camera : {&pair.left, &pair.right}) {
    cv::Mat d(1, 5, CV_64F), map_x, map_y;
    for (int i = 0; i < 5; ++i) d.at<double>(0, i) = camera->distortion[static_cast<std::size_t>(i)];
    cv::initUndistortRectifyMap(to_cv(camera->camera_matrix), d, to_cv(camera->rotation),
                                to_cv(camera->new_camera_matrix), cv::Size(kWidth, kHeight),
                                CV_32FC1, map_x, map_y);
    double worst = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const Eigen::Vector2d s = source_of(*camera, x, y);
        worst = std::max({worst, std::abs(s.x() - map_x.at<float>(y, x)),
                          std::abs(s.y() - map_y.at<float>(y, x))});
      }
    EXPECT_LT(worst, 1e-3) << "float maps round to about 3e-5 px";
  }
}

TEST(RectifyMap, TheGridFitsARealisticPairWithinAFiftiethOfAPixel) {
  const Pair pair = realistic_pair();
  for (const auto& [name, camera] : {std::pair{"left", &pair.left}, std::pair{"right", &pair.right}}) {
    const GridFit fit = fit_grid(*camera, kWidth, kHeight);
    std::printf("%s: max error %.4f px, rms %.4f px, largest shift %.2f px, vertical reach %d rows\n",
                name, fit.max_error_px, fit.rms_error_px, fit.max_shift_px, fit.vertical_reach);
    EXPECT_LT(fit.max_error_px, 0.05) << name;  // the goal
    EXPECT_GT(fit.max_shift_px, 3.0) << name << ": the pair is meant to need rectification";
    EXPECT_LE(fit.vertical_reach, hls::rect_band_reach(hls::kRectDefaultBandRows)) << name;
    EXPECT_EQ(fit.saturated_nodes, 0);
  }
}

TEST(RectifyMap, AnIdealCameraGivesTheIdentityGrid) {
  CameraRectification ideal;
  ideal.camera_matrix = ideal.new_camera_matrix = intrinsics(200, 200, 175.5, 143.5);
  const GridFit fit = fit_grid(ideal, kWidth, kHeight);
  EXPECT_EQ(fit.grid, hls::RectifyGrid::identity(kWidth, kHeight));
  EXPECT_LT(fit.max_error_px, 1e-4);
  EXPECT_EQ(fit.vertical_reach, 0);
}

TEST(RectifyMap, RefusesWhatCannotBeFitted) {
  CameraRectification bad;
  bad.distortion[0] = NAN;
  EXPECT_THROW((void)fit_grid(bad, kWidth, kHeight), std::invalid_argument);
  bad.distortion[0] = 0;
  bad.new_camera_matrix.setZero();
  EXPECT_THROW((void)fit_grid(bad, kWidth, kHeight), std::invalid_argument);
  EXPECT_THROW((void)fit_grid(CameraRectification{}, 600, 288), std::invalid_argument);
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("stereowalk_test_" + std::to_string(::getpid()) + "_" + name);
}

TEST(RectifyMap, MapFileRoundTripsAndRefusesDamage) {
  const Pair pair = realistic_pair();
  const hls::StereoRectifyMap map{fit_grid(pair.left, kWidth, kHeight).grid,
                                  fit_grid(pair.right, kWidth, kHeight).grid};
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
