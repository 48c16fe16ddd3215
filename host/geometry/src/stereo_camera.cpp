// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/geometry/stereo_camera.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <Eigen/LU>
#include <opencv2/core.hpp>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::geometry {

namespace {

// The calibration's keys in camera.yaml, in the order they are written.
constexpr const char* kLeftCameraMatrix = "left_camera_matrix";
constexpr const char* kLeftDistortion = "left_distortion";
constexpr const char* kRightCameraMatrix = "right_camera_matrix";
constexpr const char* kRightDistortion = "right_distortion";
constexpr const char* kStereoRotation = "stereo_rotation";
constexpr const char* kStereoTranslation = "stereo_translation";
constexpr const char* kRectLeftRotation = "rect_left_rotation";
constexpr const char* kRectRightRotation = "rect_right_rotation";
constexpr const char* kRectLeftProjection = "rect_left_projection";
constexpr const char* kRectRightProjection = "rect_right_projection";
constexpr const char* kReprojectionError = "reprojection_error";
constexpr std::array<const char*, 11> kCalibrationKeys{
    kLeftCameraMatrix,  kLeftDistortion,    kRightCameraMatrix,  kRightDistortion,
    kStereoRotation,    kStereoTranslation, kRectLeftRotation,   kRectRightRotation,
    kRectLeftProjection, kRectRightProjection, kReprojectionError};

// Relative agreement of numbers written and read with 17 digits (exact in practice); the
// slack lets hand-edited files with a rounded P1 through only when it is no real difference.
bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

template <typename Matrix>
bool all_finite(const Matrix& m) {
  return m.allFinite();
}

bool is_rotation(const Eigen::Matrix3d& r) {
  return r.allFinite() && (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         r.determinant() > 0;
}

std::optional<std::string> check_lens(const LensIntrinsics& lens, const char* matrix_key,
                                      const char* distortion_key) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(lens.fx) || !finite(lens.fy) || !finite(lens.cx) || !finite(lens.cy))
    return std::string(matrix_key) + " holds a number that is not finite";
  if (!(lens.fx > 0) || !(lens.fy > 0))
    return std::string(matrix_key) + ": focal lengths must be positive";
  for (const double k : lens.distortion)
    if (!finite(k)) return std::string(distortion_key) + " holds a number that is not finite";
  return std::nullopt;
}

std::optional<std::string> check_calibration(const StereoCalibration& c, const StereoCamera& cam) {
  if (auto p = check_lens(c.left, kLeftCameraMatrix, kLeftDistortion)) return p;
  if (auto p = check_lens(c.right, kRightCameraMatrix, kRightDistortion)) return p;
  if (!is_rotation(c.rotation)) return std::string(kStereoRotation) + " is not a rotation";
  if (!all_finite(c.translation) || !(c.translation.norm() > 0))
    return std::string(kStereoTranslation) + " must be finite and not zero";
  if (!is_rotation(c.rect_left)) return std::string(kRectLeftRotation) + " is not a rotation";
  if (!is_rotation(c.rect_right)) return std::string(kRectRightRotation) + " is not a rotation";
  if (!all_finite(c.proj_left) || !all_finite(c.proj_right))
    return std::string(kRectLeftProjection) + " or " + kRectRightProjection +
           " holds a number that is not finite";
  if (!(c.proj_right(0, 0) > 0))
    return std::string(kRectRightProjection) + ": focal length must be positive";
  if (!std::isfinite(c.reprojection_error_px) || c.reprojection_error_px < 0)
    return std::string(kReprojectionError) + " must be finite and >= 0";
  const std::pair<const char*, std::pair<double, double>> rectified[] = {
      {"fx", {cam.fx, c.proj_left(0, 0)}},
      {"fy", {cam.fy, c.proj_left(1, 1)}},
      {"cx", {cam.cx, c.proj_left(0, 2)}},
      {"cy", {cam.cy, c.proj_left(1, 2)}}};
  for (const auto& [key, values] : rectified)
    if (!same(values.first, values.second))
      return std::string(key) + " " + std::to_string(values.first) + " is not " +
             kRectLeftProjection + "'s " + std::to_string(values.second) +
             " (the rectified geometry is P1's)";
  const double rect_baseline = -c.proj_right(0, 3) / c.proj_right(0, 0);
  if (!same(cam.baseline, rect_baseline))
    return "baseline " + std::to_string(cam.baseline) + " is not -" + kRectRightProjection +
           "(0,3)/(0,0) = " + std::to_string(rect_baseline);
  return std::nullopt;
}

}  // namespace

std::optional<std::string> StereoCamera::check() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (image_width <= 0 || image_height <= 0)
    return "image size " + std::to_string(image_width) + "x" + std::to_string(image_height) +
           " is not positive";
  if (!positive(fx) || !positive(fy)) return "focal lengths fx, fy must be positive";
  if (!positive(baseline)) return "baseline must be positive (metres)";
  if (!std::isfinite(cx) || !std::isfinite(cy) || cx < 0 || cy < 0 || cx > image_width ||
      cy > image_height)
    return "principal point (" + std::to_string(cx) + ", " + std::to_string(cy) +
           ") is outside the image";
  if (camera_height && !positive(*camera_height)) return "camera_height must be positive (metres)";
  if (camera_pitch &&
      !(std::isfinite(*camera_pitch) && std::abs(*camera_pitch) < std::numbers::pi / 2))
    return "camera_pitch must be within +-pi/2 (radians)";
  if (calibration) return check_calibration(*calibration, *this);
  return std::nullopt;
}

Eigen::Vector3d StereoCamera::back_project(double u, double v, double disparity) const {
  const double z = depth(disparity);
  return {(u - cx) * z / fx, (v - cy) * z / fy, z};
}

namespace {

double number(const cv::FileStorage& fs, const std::filesystem::path& path, const char* key) {
  const cv::FileNode n = fs[key];
  if (n.empty()) throw io::IoError(path, std::string("missing key '") + key + "'");
  if (!n.isReal() && !n.isInt()) throw io::IoError(path, std::string("'") + key + "' is not a number");
  return n.real();
}

std::optional<double> optional_number(const cv::FileStorage& fs, const std::filesystem::path& path,
                                      const char* key) {
  if (fs[key].empty()) return std::nullopt;
  return number(fs, path, key);
}

int integer(const cv::FileStorage& fs, const std::filesystem::path& path, const char* key) {
  const double v = number(fs, path, key);
  if (v != std::floor(v) || std::abs(v) > 1e6)
    throw io::IoError(path, std::string("'") + key + "' is not a whole number");
  return static_cast<int>(v);
}

// A matrix of exactly rows x cols numbers (a distortion vector may be a row or a column).
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> matrix(const cv::FileStorage& fs,
                                         const std::filesystem::path& path, const char* key) {
  const cv::FileNode n = fs[key];
  if (n.empty()) throw io::IoError(path, std::string("missing key '") + key + "'");
  cv::Mat m;
  n >> m;
  const bool vector_ok = (Rows == 1 || Cols == 1) && m.total() == Rows * Cols;
  if (m.empty() || m.channels() != 1 || (!(m.rows == Rows && m.cols == Cols) && !vector_ok))
    throw io::IoError(path, std::string("'") + key + "' is not a " + std::to_string(Rows) + "x" +
                                std::to_string(Cols) + " matrix");
  cv::Mat d;
  m.convertTo(d, CV_64F);
  Eigen::Matrix<double, Rows, Cols> out;
  for (int i = 0; i < Rows * Cols; ++i) out(i / Cols, i % Cols) = d.at<double>(i);
  return out;
}

LensIntrinsics lens(const cv::FileStorage& fs, const std::filesystem::path& path,
                    const char* matrix_key, const char* distortion_key) {
  const Eigen::Matrix3d k = matrix<3, 3>(fs, path, matrix_key);
  if (k(0, 1) != 0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1)
    throw io::IoError(path, std::string("'") + matrix_key +
                                "' is not a camera matrix [fx 0 cx; 0 fy cy; 0 0 1]");
  LensIntrinsics l{k(0, 0), k(1, 1), k(0, 2), k(1, 2), {}};
  const Eigen::Matrix<double, 1, 5> d = matrix<1, 5>(fs, path, distortion_key);
  for (int i = 0; i < 5; ++i) l.distortion[static_cast<std::size_t>(i)] = d(i);
  return l;
}

StereoCalibration calibration(const cv::FileStorage& fs, const std::filesystem::path& path) {
  StereoCalibration c;
  c.left = lens(fs, path, kLeftCameraMatrix, kLeftDistortion);
  c.right = lens(fs, path, kRightCameraMatrix, kRightDistortion);
  c.rotation = matrix<3, 3>(fs, path, kStereoRotation);
  c.translation = matrix<3, 1>(fs, path, kStereoTranslation);
  c.rect_left = matrix<3, 3>(fs, path, kRectLeftRotation);
  c.rect_right = matrix<3, 3>(fs, path, kRectRightRotation);
  c.proj_left = matrix<3, 4>(fs, path, kRectLeftProjection);
  c.proj_right = matrix<3, 4>(fs, path, kRectRightProjection);
  c.reprojection_error_px = number(fs, path, kReprojectionError);
  return c;
}

template <typename Matrix>
cv::Mat to_mat(const Matrix& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r)
    for (int col = 0; col < out.cols; ++col) out.at<double>(r, col) = m(r, col);
  return out;
}

cv::Mat camera_matrix(const LensIntrinsics& l) {
  Eigen::Matrix3d k;
  k << l.fx, 0, l.cx, 0, l.fy, l.cy, 0, 0, 1;
  return to_mat(k);
}

cv::Mat distortion(const LensIntrinsics& l) {
  return to_mat(Eigen::Map<const Eigen::Matrix<double, 1, 5>>(l.distortion.data()));
}

}  // namespace

StereoCamera read_camera_yaml(const std::filesystem::path& path) {
  StereoCamera c;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))  // before OpenCV, which would log its own error
    throw io::IoError(path, "no such file");
  try {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw io::IoError(path, "cannot be read as a camera file (YAML)");
    c.image_width = integer(fs, path, "image_width");
    c.image_height = integer(fs, path, "image_height");
    c.fx = number(fs, path, "fx");
    c.fy = number(fs, path, "fy");
    c.cx = number(fs, path, "cx");
    c.cy = number(fs, path, "cy");
    c.baseline = number(fs, path, "baseline");
    c.camera_height = optional_number(fs, path, "camera_height");
    c.camera_pitch = optional_number(fs, path, "camera_pitch");
    int present = 0;
    const char* missing = nullptr;
    for (const char* key : kCalibrationKeys) {
      if (!fs[key].empty()) ++present;
      else if (missing == nullptr) missing = key;
    }
    if (present > 0 && missing != nullptr)
      throw io::IoError(path, std::string("calibration incomplete: missing key '") + missing +
                                  "' (the calibration's keys are all present or all absent)");
    if (present > 0) c.calibration = calibration(fs, path);
  } catch (const cv::Exception& e) {
    throw io::IoError(path, std::string("not a camera file: ") + e.what());
  }
  if (auto problem = c.check()) throw io::IoError(path, *problem);
  return c;
}

void write_camera_yaml(const std::filesystem::path& path, const StereoCamera& c) {
  if (auto problem = c.check()) throw std::invalid_argument("camera to write: " + *problem);
  try {
    cv::FileStorage fs(path.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw io::IoError(path, "cannot open for writing");
    fs << "image_width" << c.image_width << "image_height" << c.image_height;
    fs << "fx" << c.fx << "fy" << c.fy << "cx" << c.cx << "cy" << c.cy;
    fs << "baseline" << c.baseline;
    if (c.camera_height) fs << "camera_height" << *c.camera_height;
    if (c.camera_pitch) fs << "camera_pitch" << *c.camera_pitch;
    if (const auto& cal = c.calibration) {
      fs << kLeftCameraMatrix << camera_matrix(cal->left);
      fs << kLeftDistortion << distortion(cal->left);
      fs << kRightCameraMatrix << camera_matrix(cal->right);
      fs << kRightDistortion << distortion(cal->right);
      fs << kStereoRotation << to_mat(cal->rotation);
      fs << kStereoTranslation << to_mat(cal->translation);
      fs << kRectLeftRotation << to_mat(cal->rect_left);
      fs << kRectRightRotation << to_mat(cal->rect_right);
      fs << kRectLeftProjection << to_mat(cal->proj_left);
      fs << kRectRightProjection << to_mat(cal->proj_right);
      fs << kReprojectionError << cal->reprojection_error_px;
    }
    fs.release();
  } catch (const cv::Exception& e) {
    throw io::IoError(path, std::string("cannot write camera YAML: ") + e.what());
  }
}

namespace {

void check_size(const char* what, int w, int h, const StereoCamera& camera) {
  if (w != camera.image_width || h != camera.image_height)
    throw std::invalid_argument(std::string(what) + " of " + std::to_string(w) + "x" +
                                std::to_string(h) + " for a camera of " +
                                std::to_string(camera.image_width) + "x" +
                                std::to_string(camera.image_height));
}

}  // namespace

std::vector<CameraPoint> disparity_to_points(const hls::DisparityFrame& frame,
                                             const StereoCamera& camera,
                                             std::uint8_t min_reliability) {
  std::vector<CameraPoint> points;
  disparity_to_points(frame, camera, min_reliability, points);
  return points;
}

void disparity_to_points(const hls::DisparityFrame& frame, const StereoCamera& camera,
                         std::uint8_t min_reliability, std::vector<CameraPoint>& points) {
  const int w = frame.disparity16.width(), h = frame.disparity16.height();
  check_size("disparity", w, h, camera);
  points.clear();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::uint16_t d16 = frame.disparity16.at(u, v);
      const std::uint8_t rel = frame.reliability.at(u, v);
      if ((frame.flags.at(u, v) & hls::kFlagValid) == 0 || d16 == 0 || rel < min_reliability)
        continue;
      const Eigen::Vector3d p = camera.back_project(u, v, d16 / 16.0);
      points.push_back({p.cast<float>(), rel, static_cast<std::uint16_t>(u),
                        static_cast<std::uint16_t>(v)});
    }
}

std::vector<CameraPoint> disparity_to_points(const Plane<float>& disparity,
                                             const Plane<std::uint8_t>* reliability,
                                             const StereoCamera& camera,
                                             std::uint8_t min_reliability) {
  const int w = disparity.width(), h = disparity.height();
  check_size("disparity", w, h, camera);
  if (reliability != nullptr)
    check_size("reliability", reliability->width(), reliability->height(), camera);
  std::vector<CameraPoint> points;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float d = disparity.at(u, v);
      const std::uint8_t rel = reliability != nullptr ? reliability->at(u, v) : 255;
      // Below the engine's 1/16 px there is no measurement (and the depth would overflow).
      if (!(std::isfinite(d) && d >= kMinDisparity) || rel < min_reliability) continue;
      const Eigen::Vector3d p = camera.back_project(u, v, d);
      points.push_back({p.cast<float>(), rel, static_cast<std::uint16_t>(u),
                        static_cast<std::uint16_t>(v)});
    }
  return points;
}

}  // namespace stereowalk::geometry
