// SPDX-License-Identifier: Apache-2.0
// The engine's rectifier (stage 0, in front of block matching; hls_cpp/README.md "Stage 0"):
// per output pixel a source coordinate interpolated from a coarse grid of nodes, then a
// bilinear sample of the raw image, inside a band of line buffers around the output row.
// Bit for bit the RTL's stereo_rectifier.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stereowalk/hls/fixed_point.hpp"
#include "stereowalk/hls/plane.hpp"

namespace stereowalk::hls {

// One camera's grid: node (gx, gy) at index gy * columns + gx holds the raw image coordinate
// (1/64 px) that output pixel (16 gx, 16 gy) samples.
struct RectifyGrid {
  int columns = 0, rows = 0;  // rect_grid_nodes(width), rect_grid_nodes(height)
  std::vector<std::int16_t> source_x, source_y;

  // Every output pixel samples itself: the rectifier then passes images through unchanged.
  static RectifyGrid identity(int width, int height);
  std::int16_t x_at(int gx, int gy) const { return source_x[gy * columns + gx]; }
  std::int16_t y_at(int gx, int gy) const { return source_y[gy * columns + gx]; }
  bool operator==(const RectifyGrid&) const = default;
};

// Both cameras' grids: what the map RAM holds.
struct StereoRectifyMap {
  RectifyGrid left, right;
  static StereoRectifyMap identity(int width, int height);
  bool operator==(const StereoRectifyMap&) const = default;
};

// The rows a band of `band_rows` line buffers (even, >= 4) keeps around output row y: the
// output row is produced while the next input row is written, so it reaches
// band_rows / 2 - 1 rows up and down.
constexpr int rect_band_reach(int band_rows) { return band_rows / 2 - 1; }

// A problem with this grid for a width x height image (node counts, vector sizes), or nullopt.
std::optional<std::string> check_grid(const RectifyGrid& grid, int width, int height);

// The source coordinate (1/64 px) of output pixel (x, y): stage functions rect_source on the
// pixel's cell. Coordinates outside the image are allowed; sampling clamps them.
struct SourcePoint {
  std::int32_t x = 0, y = 0;
};
SourcePoint rect_source_point(const RectifyGrid& grid, int x, int y);

// The rectified image. Source pixels are clamped to the image's columns and to the band's
// rows max(0, y - reach) .. min(height - 1, y + reach) of output row y, so any grid (even a
// garbage one) gives a defined image. Throws std::invalid_argument when check_grid refuses the
// grid for the image or band_rows is odd or < 4.
Plane<std::uint8_t> rectify(const Plane<std::uint8_t>& raw, const RectifyGrid& grid,
                            int band_rows = kRectDefaultBandRows);

// The largest vertical distance (rows) from an output row to a source row it samples (before
// the band's clamp; a row read with weight 0 does not count): the grid is rectified exactly
// as without a band when band_rows >= 2 * (that + 1).
int rect_vertical_reach(const RectifyGrid& grid, int width, int height);

}  // namespace stereowalk::hls
