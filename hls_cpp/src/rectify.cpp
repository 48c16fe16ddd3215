// SPDX-License-Identifier: Apache-2.0
#include "stereowalk/hls/rectify.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace stereowalk::hls {

RectifyGrid RectifyGrid::identity(int width, int height) {
  RectifyGrid grid;
  grid.columns = rect_grid_nodes(width);
  grid.rows = rect_grid_nodes(height);
  grid.source_x.resize(static_cast<std::size_t>(grid.columns) * grid.rows);
  grid.source_y.resize(grid.source_x.size());
  for (int gy = 0; gy < grid.rows; ++gy)
    for (int gx = 0; gx < grid.columns; ++gx) {
      grid.source_x[gy * grid.columns + gx] =
          static_cast<std::int16_t>(gx * kRectGridStep * kRectCoordOne);
      grid.source_y[gy * grid.columns + gx] =
          static_cast<std::int16_t>(gy * kRectGridStep * kRectCoordOne);
    }
  return grid;
}

StereoRectifyMap StereoRectifyMap::identity(int width, int height) {
  return {RectifyGrid::identity(width, height), RectifyGrid::identity(width, height)};
}

std::optional<std::string> check_grid(const RectifyGrid& grid, int width, int height) {
  // The map RAM has 32 nodes a row (widths up to 496 px); heights up to 496 keep every
  // identity coordinate inside int16 in 1/64 px.
  constexpr int kMaxSize = (kRectMapRowNodes - 1) * kRectGridStep;
  if (width < 2 || height < 2 || width > kMaxSize || height > kMaxSize)
    return "image size " + std::to_string(width) + "x" + std::to_string(height) +
           " outside 2.." + std::to_string(kMaxSize);
  if (grid.columns != rect_grid_nodes(width) || grid.rows != rect_grid_nodes(height))
    return "grid of " + std::to_string(grid.columns) + "x" + std::to_string(grid.rows) +
           " nodes, a " + std::to_string(width) + "x" + std::to_string(height) + " image needs " +
           std::to_string(rect_grid_nodes(width)) + "x" + std::to_string(rect_grid_nodes(height));
  const auto nodes = static_cast<std::size_t>(grid.columns) * grid.rows;
  if (grid.source_x.size() != nodes || grid.source_y.size() != nodes)
    return "grid holds " + std::to_string(grid.source_x.size()) + "/" +
           std::to_string(grid.source_y.size()) + " coordinates for " + std::to_string(nodes) +
           " nodes";
  return std::nullopt;
}

SourcePoint rect_source_point(const RectifyGrid& g, int x, int y) {
  const int gx = x >> kRectGridShift, gy = y >> kRectGridShift;
  const int fx = x & (kRectGridStep - 1), fy = y & (kRectGridStep - 1);
  return {rect_source(g.x_at(gx, gy), g.x_at(gx + 1, gy), g.x_at(gx, gy + 1),
                      g.x_at(gx + 1, gy + 1), fx, fy),
          rect_source(g.y_at(gx, gy), g.y_at(gx + 1, gy), g.y_at(gx, gy + 1),
                      g.y_at(gx + 1, gy + 1), fx, fy)};
}

Plane<std::uint8_t> rectify(const Plane<std::uint8_t>& raw, const RectifyGrid& grid,
                            int band_rows) {
  const int width = raw.width(), height = raw.height();
  if (const auto problem = check_grid(grid, width, height))
    throw std::invalid_argument("hls::rectify: " + *problem);
  if (band_rows < 4 || band_rows % 2 != 0)
    throw std::invalid_argument("hls::rectify: band_rows must be even and >= 4, got " +
                                std::to_string(band_rows));
  const int reach = rect_band_reach(band_rows);
  Plane<std::uint8_t> out(width, height);
  for (int y = 0; y < height; ++y) {
    const int row_lo = std::max(0, y - reach), row_hi = std::min(height - 1, y + reach);
    for (int x = 0; x < width; ++x) {
      const SourcePoint s = rect_source_point(grid, x, y);
      const std::int32_t xi = s.x >> kRectCoordFracBits, yi = s.y >> kRectCoordFracBits;
      const int wx = s.x & (kRectCoordOne - 1), wy = s.y & (kRectCoordOne - 1);
      const int c0 = std::clamp(xi, 0, width - 1), c1 = std::clamp(xi + 1, 0, width - 1);
      const int r0 = std::clamp(yi, row_lo, row_hi), r1 = std::clamp(yi + 1, row_lo, row_hi);
      out.at(x, y) = rect_sample(raw.at(c0, r0), raw.at(c1, r0), raw.at(c0, r1), raw.at(c1, r1),
                                 wx, wy);
    }
  }
  return out;
}

int rect_vertical_reach(const RectifyGrid& grid, int width, int height) {
  if (const auto problem = check_grid(grid, width, height))
    throw std::invalid_argument("hls::rect_vertical_reach: " + *problem);
  int reach = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::int32_t sy = rect_source_point(grid, x, y).y;
      const std::int32_t yi = sy >> kRectCoordFracBits;
      // Row yi + 1 counts only with a weight: at fraction 0 the band's clamp cannot change it.
      const int r0 = std::clamp(yi, 0, height - 1), r1 = std::clamp(yi + 1, 0, height - 1);
      const bool below_weighs = (sy & (kRectCoordOne - 1)) != 0;
      reach = std::max({reach, std::abs(r0 - y), below_weighs ? std::abs(r1 - y) : 0});
    }
  return reach;
}

}  // namespace stereowalk::hls
