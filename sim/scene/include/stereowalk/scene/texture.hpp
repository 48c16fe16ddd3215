// SPDX-License-Identifier: Apache-2.0
// Procedural surface textures. Each is a pure function of a point in the surface's own 2D
// coordinates (metres), so both cameras see exactly the same surface; all randomness comes from
// the texture's seed. Values are albedo on the 0..255 gray scale, before lighting and sensor.
#pragma once

#include <cstdint>
#include <variant>

#include <Eigen/Core>

namespace stereowalk::scene {

// Dark brown floor carpet: several octaves of smooth value noise (blotches of 1..16 cm) plus
// fine fibre noise (2..4 mm), which is visible only up close, where a pixel covers a few mm.
struct Carpet {
  std::uint64_t seed = 1;
  double mean = 68.0;
  double contrast = 1.0;  // scales both the blotches and the fibres
};

// A uniform matte surface without any texture, by default white paper (the paper's figure 4).
struct WhiteSheet {
  double level = 235.0;
};

// Periodic bars along the surface's u axis (on a vertical face: vertical bars), the repeating
// pattern that makes block matching ambiguous. Period in metres: 0.05 m is ~10 px at 1 m.
struct Stripes {
  double period = 0.05;
  double dark = 40.0;
  double light = 200.0;
  double duty = 0.5;  // fraction of a period that is light
};

// Wood grain: lines along v (vertical on a box side) spaced ring_period apart along u, warped by
// low-frequency noise, with fine streaks.
struct Wood {
  std::uint64_t seed = 1;
  double mean = 150.0;
  double ring_period = 0.03;
};

// Random speckle / blotch noise at one scale: high-contrast, isotropic, easy to match.
struct Speckle {
  std::uint64_t seed = 1;
  double mean = 128.0;
  double contrast = 70.0;
  double cell = 0.008;  // metres, the size of one blotch
};

// Squares of side `cell` metres.
struct Checker {
  double cell = 0.05;
  double dark = 50.0;
  double light = 190.0;
};

// A calibration target: a checkerboard of (columns + 1) x (rows + 1) squares, i.e. columns x
// rows inner corners (OpenCV's pattern size), centred on uv = 0, inside a quiet light border
// (everything outside the squares is `light`). Its outermost squares are dark at the corners.
struct CalibrationBoard {
  int columns = 9, rows = 6;
  double square = 0.03;  // metres
  double border = 0.03;  // metres of quiet border around the squares (the box it is on)
  double dark = 30.0;
  double light = 220.0;
};

using Texture = std::variant<Carpet, WhiteSheet, Stripes, Wood, Speckle, Checker, CalibrationBoard>;

// Albedo (gray level, not clamped) of the texture at surface coordinates uv (metres).
double albedo(const Texture& texture, const Eigen::Vector2d& uv);

}  // namespace stereowalk::scene
