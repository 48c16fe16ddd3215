// The engine's algorithm in double precision, straight from the formulas of hls_cpp/README.md
// with no fixed-point rounding: the reference the bit-accurate model is held to.
#pragma once

#include <cstdint>

#include "stereowalk/hls/plane.hpp"
#include "stereowalk/hls/stereo_model.hpp"

namespace stereowalk::reference {

struct FloatFrame {
  Plane<int> disparity;        // integer disparity of the best peak; -1 where not computed
  Plane<double> subpixel;      // disparity with the parabola offset, NaN where not computed
  Plane<double> reliability;   // 0..255, not rounded
  Plane<std::uint8_t> flags;   // hls::Flag bits, same rules with exact thresholds
};

FloatFrame compute_disparity_float(const Plane<std::uint8_t>& left,
                                   const Plane<std::uint8_t>& right,
                                   const hls::EngineParams& params, int window);

}  // namespace stereowalk::reference
