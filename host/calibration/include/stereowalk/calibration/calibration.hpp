// SPDX-License-Identifier: Apache-2.0
// Calibration of the stereo head on the host: checkerboard corners in image pairs, each
// camera's lens (cv::calibrateCamera), the pair (cv::stereoCalibrate) and the rectification
// (cv::stereoRectify), ending in the rectified geometry::StereoCamera that camera.yaml holds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "stereowalk/error.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/plane.hpp"

namespace stereowalk::calibration {

// Input that cannot be calibrated (no pairs, too few boards found, a bad pattern): the message
// names the input.
class CalibrationError : public Error {
 public:
  explicit CalibrationError(const std::string& message)
      : Error(ErrorKind::kCalibration, message) {}
};

// A checkerboard by its inner corners (OpenCV's pattern size) and its square side.
struct BoardPattern {
  int columns = 9, rows = 6;
  double square = 0.03;  // metres
};
// "COLSxROWS" (inner corners, each 2..64); throws CalibrationError otherwise.
BoardPattern parse_pattern(std::string_view text, double square);

// The board's inner corners on its plane (z = 0), in findChessboardCorners' order: row by row.
std::vector<Eigen::Vector3d> board_points(const BoardPattern& pattern);

// The inner corners found in an image (cv::findChessboardCorners, else
// cv::findChessboardCornersSB, refined by cv::cornerSubPix), row by row, or nullopt when the
// whole board is not found.
std::optional<std::vector<Eigen::Vector2d>> find_corners(const Plane<std::uint8_t>& image,
                                                        const BoardPattern& pattern);

// The ideal rectification of a pair whose lenses, rotation and translation are set: fills
// rect_left/right and proj_left/right (cv::stereoRectify, CALIB_ZERO_DISPARITY, alpha 0: every
// rectified pixel has a source inside the raw image, nothing black at the borders).
void rectify(geometry::StereoCalibration& calibration, int width, int height);

// The rectified camera of a calibration (fx fy cx cy from P1, baseline = -P2(0,3) / P2(0,0)).
geometry::StereoCamera rectified_camera(const geometry::StereoCalibration& calibration, int width,
                                        int height);

// Image pairs named left_<id>.png / right_<id>.png in a directory, sorted by id. Throws
// CalibrationError for a missing directory, a left image without its right one (or the
// reverse), or no pair at all.
struct PairFiles {
  std::string id;
  std::filesystem::path left, right;
};
std::vector<PairFiles> list_image_pairs(const std::filesystem::path& dir);

struct ImagePair {
  std::string id;
  Plane<std::uint8_t> left, right;
};

struct Settings {
  int min_pairs = 5;                 // boards found in both images, at least
  double max_rejected_fraction = 0.5;  // more pairs without a board: refused as bad input
  // k3 (the r^6 term) fitted too. Off: over a 352x288 image of 80 degrees the boards hardly
  // constrain it, and fitted it traded against k2 (k2 0.037, k3 -0.064 for a true 0.005, 0).
  bool fit_k3 = false;
};

struct Result {
  geometry::StereoCamera camera;  // rectified geometry + calibration (its stereo RMS inside)
  double left_rms_px = 0, right_rms_px = 0, stereo_rms_px = 0;
  std::vector<std::string> used, rejected;  // pair ids
};

// Throws CalibrationError when images differ in size, or too few pairs show the board (naming
// the pairs without it).
Result calibrate(const std::vector<ImagePair>& pairs, const BoardPattern& pattern,
                 const Settings& settings = {});

}  // namespace stereowalk::calibration
