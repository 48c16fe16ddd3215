// SPDX-License-Identifier: Apache-2.0
// The rectification map for the engine: per camera, OpenCV's rectification (the raw pixel each
// rectified pixel samples) fitted by the grid the FPGA interpolates (hls_cpp/README.md, stage
// 0), with the error of that compression measured against OpenCV's full map at every pixel;
// and the map file (docs/rectify-map.md) that the host uploads through the serial link.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>

#include "stereowalk/geometry/lens.hpp"
#include "stereowalk/geometry/stereo_camera.hpp"
#include "stereowalk/hls/rectify.hpp"

namespace stereowalk::rectification {

struct GridFit {
  hls::RectifyGrid grid;
  // The grid's source coordinates as the hardware interpolates them (hls::rect_source_point)
  // against OpenCV's full map (CV_32FC1), over every pixel: pixels, Euclidean.
  double max_error_px = 0, rms_error_px = 0;
  int vertical_reach = 0;     // rows (hls::rect_vertical_reach): the band must reach this far
  double max_shift_px = 0;    // the largest distance from a pixel to its source
  int saturated_nodes = 0;    // nodes whose coordinate did not fit int16 (clamped)
};

// One camera's grid (side) of a calibration: the one that fits OpenCV's map (its lens, R1 or
// R2, P1 or P2) best in least squares over every pixel (the interpolation is linear in the
// nodes), rounded to 1/64 px. Throws std::invalid_argument for image sizes the grid cannot
// hold (hls::check_grid) or a calibration geometry::StereoCamera::check would refuse.
GridFit fit_grid(const geometry::StereoCalibration& calibration, geometry::Side side, int width,
                 int height);

// Both cameras' grids: the map RAM's content, with each camera's fit.
struct StereoMapFit {
  hls::StereoRectifyMap map;
  GridFit left, right;
  int vertical_reach() const { return std::max(left.vertical_reach, right.vertical_reach); }
  double max_error_px() const { return std::max(left.max_error_px, right.max_error_px); }
};
StereoMapFit fit_stereo_map(const geometry::StereoCalibration& calibration, int width,
                            int height);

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
