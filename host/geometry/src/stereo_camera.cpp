#include "stereowalk/geometry/stereo_camera.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "stereowalk/io/io_error.hpp"

namespace stereowalk::geometry {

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
