// The rectification map for the engine: per camera, OpenCV's rectification (the raw pixel each
// rectified pixel samples) fitted by the grid the FPGA interpolates (hls_cpp/README.md, stage
// 0), with the error of that compression measured against OpenCV's full map at every pixel;
// and the map file (docs/rectify-map.md) that the host uploads through the serial link.
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include <Eigen/Core>

#include "stereowalk/hls/rectify.hpp"

namespace stereowalk::rectification {

// One camera's rectification as cv::initUndistortRectifyMap takes it.
struct CameraRectification {
  Eigen::Matrix3d camera_matrix = Eigen::Matrix3d::Identity();  // raw intrinsics K
  std::array<double, 5> distortion{};                            // k1, k2, p1, p2, k3
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();        // R1 (left) or R2 (right)
  Eigen::Matrix3d new_camera_matrix = Eigen::Matrix3d::Identity();  // P1's or P2's left 3x3
};

// The raw image coordinate that rectified pixel (u, v) samples: OpenCV's camera model, the
// same arithmetic as cv::initUndistortRectifyMap (in double), valid outside the image too.
Eigen::Vector2d source_of(const CameraRectification& camera, double u, double v);

struct GridFit {
  hls::RectifyGrid grid;
  // The grid's source coordinates as the hardware interpolates them (hls::rect_source_point)
  // against OpenCV's full map (CV_32FC1), over every pixel: pixels, Euclidean.
  double max_error_px = 0, rms_error_px = 0;
  int vertical_reach = 0;     // rows (hls::rect_vertical_reach): the band must reach this far
  double max_shift_px = 0;    // the largest distance from a pixel to its source
  int saturated_nodes = 0;    // nodes whose coordinate did not fit int16 (clamped)
};

// The grid that fits the map best in least squares over every pixel (the interpolation is
// linear in the nodes), rounded to 1/64 px. Throws std::invalid_argument for image sizes the
// grid cannot hold (hls::check_grid) or non-finite camera values.
GridFit fit_grid(const CameraRectification& camera, int width, int height);

// The map file: magic "SWRECT01", width, height (u16 LE), grid columns, rows (u8), then per
// node in raster order the 8 bytes the map RAM holds (left sx, sy, right sx, sy: int16 LE).
// Writing throws io::IoError when the file cannot be written (callers that need all-or-nothing
// output write through io::OutputSet). Reading throws io::IoError naming the file and the problem (short, bad magic, sizes the grid
// cannot hold, trailing bytes).
void write_map_file(const std::filesystem::path& path, const hls::StereoRectifyMap& map,
                    int width, int height);
hls::StereoRectifyMap read_map_file(const std::filesystem::path& path, int& width, int& height);

// The bytes the microcontroller writes into the map RAM for one node row gy, starting at byte
// hls::rect_map_address(0, gy): the row's nodes back to back.
std::string map_row_bytes(const hls::StereoRectifyMap& map, int gy);

}  // namespace stereowalk::rectification
