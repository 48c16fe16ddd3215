// SPDX-License-Identifier: Apache-2.0
// Rectification grids for tests: a barrel-like bend with a row shift, sources up to a few
// pixels from the output pixel (within the default band).
#pragma once

#include <cmath>
#include <cstdint>

#include "stereowalk/hls/rectify.hpp"

namespace stereowalk::test {

// Source = pixel + bend * (n r^2) in pixels (n the pixel's offset from the centre, over half
// the size; r its length) + shift_y rows.
inline hls::RectifyGrid smooth_grid(int width, int height, double bend, double shift_y) {
  hls::RectifyGrid g = hls::RectifyGrid::identity(width, height);
  for (int gy = 0; gy < g.rows; ++gy)
    for (int gx = 0; gx < g.columns; ++gx) {
      const double x = gx * hls::kRectGridStep, y = gy * hls::kRectGridStep;
      const double nx = (x - width / 2.0) / (width / 2.0), ny = (y - height / 2.0) / (height / 2.0);
      const double r2 = nx * nx + ny * ny;
      const auto n = static_cast<std::size_t>(gy * g.columns + gx);
      g.source_x[n] = static_cast<std::int16_t>(std::lround((x + bend * nx * r2) * 64));
      g.source_y[n] = static_cast<std::int16_t>(std::lround((y + bend * ny * r2 + shift_y) * 64));
    }
  return g;
}

}  // namespace stereowalk::test
