// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/calibration/calibration.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <map>
#include <system_error>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace stereowalk::calibration {

namespace {

cv::Mat to_mat(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> to_eigen(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  Eigen::Matrix<double, Rows, Cols> out;
  for (int i = 0; i < Rows * Cols; ++i) out(i / Cols, i % Cols) = d.at<double>(i);
  return out;
}

cv::Mat camera_matrix(const geometry::LensIntrinsics& l) {
  Eigen::Matrix3d k;
  k << l.fx, 0, l.cx, 0, l.fy, l.cy, 0, 0, 1;
  return to_mat(k);
}

cv::Mat distortion(const geometry::LensIntrinsics& l) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = l.distortion[static_cast<std::size_t>(i)];
  return d;
}

geometry::LensIntrinsics lens(const cv::Mat& k, const cv::Mat& d) {
  const Eigen::Matrix3d m = to_eigen<3, 3>(k);
  geometry::LensIntrinsics l{m(0, 0), m(1, 1), m(0, 2), m(1, 2), {}};
  const Eigen::Matrix<double, 1, 5> dist = to_eigen<1, 5>(d.reshape(1, 1).colRange(0, 5));
  for (int i = 0; i < 5; ++i) l.distortion[static_cast<std::size_t>(i)] = dist(i);
  return l;
}

cv::Mat view(const Plane<std::uint8_t>& image) {
  // A read-only header over the plane's rows (cv::Mat has no const view).
  return cv::Mat(image.height(), image.width(), CV_8UC1,
                 const_cast<std::uint8_t*>(image.data()));
}

std::vector<cv::Point3f> object_points(const BoardPattern& pattern) {
  std::vector<cv::Point3f> out;
  for (const Eigen::Vector3d& p : board_points(pattern))
    out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
  return out;
}

std::vector<cv::Point2f> to_cv(const std::vector<Eigen::Vector2d>& points) {
  std::vector<cv::Point2f> out;
  for (const Eigen::Vector2d& p : points)
    out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return out;
}

}  // namespace

BoardPattern parse_pattern(std::string_view text, double square) {
  const auto fail = [&] {
    return CalibrationError("--pattern '" + std::string(text) +
                            "': expected COLSxROWS, the board's inner corners (2..64 each), "
                            "e.g. 9x6");
  };
  const auto x = text.find('x');
  if (x == std::string_view::npos) throw fail();
  BoardPattern p;
  const auto parse = [&](std::string_view part, int& value) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (ec != std::errc{} || end != part.data() + part.size() || value < 2 || value > 64)
      throw fail();
  };
  parse(text.substr(0, x), p.columns);
  parse(text.substr(x + 1), p.rows);
  if (!(std::isfinite(square) && square > 0))
    throw CalibrationError("--square " + std::to_string(square) + ": must be positive (metres)");
  p.square = square;
  return p;
}

std::vector<Eigen::Vector3d> board_points(const BoardPattern& pattern) {
  std::vector<Eigen::Vector3d> out;
  for (int r = 0; r < pattern.rows; ++r)
    for (int c = 0; c < pattern.columns; ++c)
      out.emplace_back(c * pattern.square, r * pattern.square, 0.0);
  return out;
}

std::optional<std::vector<Eigen::Vector2d>> find_corners(const Plane<std::uint8_t>& image,
                                                        const BoardPattern& pattern) {
  const cv::Mat gray = view(image);
  const cv::Size size(pattern.columns, pattern.rows);
  std::vector<cv::Point2f> corners;
  // Histogram equalization first, as OpenCV's sample does; it lost boards that the adaptive
  // threshold alone found (2 of 20 rendered right images, brighter than the left ones). Last,
  // the sector-based detector: it found a board before the rendered carpet that neither
  // threshold separated (1 of 16 pairs).
  const int attempts[] = {cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE,
                          cv::CALIB_CB_ADAPTIVE_THRESH};
  const auto classic = [&](int flags) {
    return cv::findChessboardCorners(gray, size, corners, flags);
  };
  const bool found = std::any_of(std::begin(attempts), std::end(attempts), classic) ||
                     cv::findChessboardCornersSB(gray, size, corners);
  if (!found) return std::nullopt;
  // The refinement window stays inside one square: at most 0.4 of the smallest corner spacing
  // (a window reaching the next corner pulls the estimate toward it).
  double spacing = 1e9;
  for (int r = 0; r < pattern.rows; ++r)
    for (int c = 0; c + 1 < pattern.columns; ++c) {
      const std::size_t i = static_cast<std::size_t>(r * pattern.columns + c);
      spacing = std::min(spacing, static_cast<double>(cv::norm(corners[i + 1] - corners[i])));
    }
  const int half = std::clamp(static_cast<int>(0.4 * spacing), 2, 7);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  std::vector<Eigen::Vector2d> out;
  out.reserve(corners.size());
  for (const cv::Point2f& p : corners) out.emplace_back(p.x, p.y);
  return out;
}

void rectify(geometry::StereoCalibration& c, int width, int height) {
  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(camera_matrix(c.left), distortion(c.left), camera_matrix(c.right),
                    distortion(c.right), cv::Size(width, height), to_mat(c.rotation),
                    to_mat(c.translation), r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY, 0.0);
  c.rect_left = to_eigen<3, 3>(r1);
  c.rect_right = to_eigen<3, 3>(r2);
  c.proj_left = to_eigen<3, 4>(p1);
  c.proj_right = to_eigen<3, 4>(p2);
}

geometry::StereoCamera rectified_camera(const geometry::StereoCalibration& c, int width,
                                        int height) {
  geometry::StereoCamera camera;
  camera.image_width = width;
  camera.image_height = height;
  camera.fx = c.proj_left(0, 0);
  camera.fy = c.proj_left(1, 1);
  camera.cx = c.proj_left(0, 2);
  camera.cy = c.proj_left(1, 2);
  camera.baseline = -c.proj_right(0, 3) / c.proj_right(0, 0);
  camera.calibration = c;
  return camera;
}

std::vector<PairFiles> list_image_pairs(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw CalibrationError("--images " + dir.string() + ": no such directory");
  // id -> (left, right)
  std::map<std::string, std::pair<std::filesystem::path, std::filesystem::path>> found;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".png") continue;
    const std::string stem = entry.path().stem().string();
    if (stem.starts_with("left_")) found[stem.substr(5)].first = entry.path();
    else if (stem.starts_with("right_")) found[stem.substr(6)].second = entry.path();
  }
  if (ec) throw CalibrationError("--images " + dir.string() + ": " + ec.message());
  std::vector<PairFiles> pairs;
  for (const auto& [id, files] : found) {
    if (files.first.empty() || files.second.empty())
      throw CalibrationError("--images " + dir.string() + ": " +
                             (files.first.empty() ? "right_" : "left_") + id +
                             ".png has no partner (" + (files.first.empty() ? "left_" : "right_") +
                             id + ".png)");
    pairs.push_back({id, files.first, files.second});
  }
  if (pairs.empty())
    throw CalibrationError("--images " + dir.string() +
                           ": no image pairs (expected left_<id>.png and right_<id>.png)");
  return pairs;
}

Result calibrate(const std::vector<ImagePair>& pairs, const BoardPattern& pattern,
                 const Settings& settings) {
  if (pairs.empty()) throw CalibrationError("no image pairs to calibrate from");
  const int width = pairs.front().left.width(), height = pairs.front().left.height();
  Result result;
  std::vector<std::vector<cv::Point2f>> left_points, right_points;
  for (const ImagePair& pair : pairs) {
    for (const Plane<std::uint8_t>* image : {&pair.left, &pair.right})
      if (image->width() != width || image->height() != height)
        throw CalibrationError("pair " + pair.id + ": image of " + std::to_string(image->width()) +
                               "x" + std::to_string(image->height()) + ", the first is " +
                               std::to_string(width) + "x" + std::to_string(height));
    auto left = find_corners(pair.left, pattern);
    auto right = left ? find_corners(pair.right, pattern) : std::nullopt;
    if (!left || !right) {
      result.rejected.push_back(pair.id);
      continue;
    }
    // Both images must number the corners alike: findChessboardCorners may start at either
    // end of a board that looks the same turned by 180 degrees.
    if ((left->back() - left->front()).dot(right->back() - right->front()) < 0)
      std::reverse(right->begin(), right->end());
    left_points.push_back(to_cv(*left));
    right_points.push_back(to_cv(*right));
    result.used.push_back(pair.id);
  }
  const auto rejected_fraction =
      static_cast<double>(result.rejected.size()) / static_cast<double>(pairs.size());
  if (static_cast<int>(result.used.size()) < settings.min_pairs ||
      rejected_fraction > settings.max_rejected_fraction) {
    std::string list;
    for (const std::string& id : result.rejected) list += (list.empty() ? "" : ", ") + id;
    throw CalibrationError("the " + std::to_string(pattern.columns) + "x" +
                           std::to_string(pattern.rows) + " board was found in both images of " +
                           std::to_string(result.used.size()) + " of " +
                           std::to_string(pairs.size()) + " pairs (at least " +
                           std::to_string(settings.min_pairs) + " and more than half needed); " +
                           "not found in pairs " + list);
  }

  const std::vector<std::vector<cv::Point3f>> objects(left_points.size(), object_points(pattern));
  const cv::Size size(width, height);
  cv::Mat k1, d1, k2, d2, rvecs, tvecs;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12);
  const int lens_flags = settings.fit_k3 ? 0 : cv::CALIB_FIX_K3;
  result.left_rms_px =
      cv::calibrateCamera(objects, left_points, size, k1, d1, rvecs, tvecs, lens_flags, criteria);
  result.right_rms_px =
      cv::calibrateCamera(objects, right_points, size, k2, d2, rvecs, tvecs, lens_flags, criteria);
  cv::Mat r, t, e, f;
  // The pair refines both lenses from the start the single cameras gave.
  result.stereo_rms_px = cv::stereoCalibrate(objects, left_points, right_points, k1, d1, k2, d2,
                                             size, r, t, e, f,
                                             cv::CALIB_USE_INTRINSIC_GUESS | lens_flags, criteria);
  geometry::StereoCalibration c;
  c.left = lens(k1, d1);
  c.right = lens(k2, d2);
  c.rotation = to_eigen<3, 3>(r);
  c.translation = to_eigen<3, 1>(t);
  c.reprojection_error_px = result.stereo_rms_px;
  rectify(c, width, height);
  result.camera = rectified_camera(c, width, height);
  return result;
}

}  // namespace stereowalk::calibration
