// The bit-accurate model of the stereo engine: per pixel of the left image, block matching by
// normalized correlation along the row, sub-pixel peak, reliability and flags, exactly as the RTL
// computes them (hls_cpp/README.md is the specification).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "stereowalk/hls/fixed_point.hpp"
#include "stereowalk/hls/plane.hpp"

namespace stereowalk::hls {

// The matching window of the engine as synthesized (CMake STEREOWALK_WINDOW).
#ifndef STEREOWALK_WINDOW
#define STEREOWALK_WINDOW 7
#endif
inline constexpr int kDefaultWindow = STEREOWALK_WINDOW;
inline constexpr bool is_supported_window(int w) { return w == 5 || w == 7 || w == 9 || w == 11; }

// The shadowed stereo registers (regmap/stereo_regs.toml) as one frame's parameter set.
struct EngineParams {
  std::uint8_t disp_min;
  std::uint8_t disp_max;
  std::uint8_t texture_min;      // grey levels of window standard deviation
  std::uint8_t score_min;        // 1/256 of NCC
  std::uint8_t ambiguity_min;    // 1/256 of NCC
  std::uint8_t reliability_min;  // 0..255

  static EngineParams defaults();  // the registers' reset values
  // Problems with these values for an image of this width and window, or nullopt when fine.
  std::optional<std::string> check(int image_width, int image_height, int window) const;
  bool operator==(const EngineParams&) const = default;
};

struct DisparityFrame {
  Plane<std::uint16_t> disparity16;  // disparity in 1/16 px (0 .. 1016); 0 where not computed
  Plane<std::uint8_t> reliability;   // 0 (none) .. 255
  Plane<std::uint8_t> flags;         // Flag bits
};

// The per-pixel post-processing stage, given the peak search results of one pixel (scores
// in unit-score format, kNoPeak for "none"). Shared by every implementation of the model.
struct PeakSearch {
  std::int32_t best = kNoPeak;        // score at the best local maximum
  std::int32_t best_minus = kNoPeak;  // score at best_d - 1
  std::int32_t best_plus = kNoPeak;   // score at best_d + 1
  std::int32_t second = kNoPeak;      // score of the second-best local maximum
  int best_d = 0;
};
struct PixelOut {
  std::uint16_t disparity16 = 0;
  std::uint8_t reliability = 0;
  std::uint8_t flags = 0;
  bool operator==(const PixelOut&) const = default;
};
// last_d: the largest disparity searched at this pixel (disp_max, or less near the left edge).
PixelOut finish_pixel(const PeakSearch& peak, int last_d, std::uint32_t variance_l,
                      std::uint32_t texture_variance_min, const EngineParams& params);

// N^2 * TEXTURE_MIN^2: the variance (window_variance format) below which a window is low texture.
std::uint32_t texture_variance_threshold(int window, std::uint8_t texture_min);

// The model. Throws std::invalid_argument (message names the problem) on images of different
// sizes, images smaller than the window, unsupported window sizes or bad parameters.
// threads: 0 = all cores; results do not depend on it.
DisparityFrame compute_disparity(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                                 const EngineParams& params, int window = kDefaultWindow,
                                 int threads = 0);

// The same function computed the slow, obvious way (every window summed directly per pixel and
// disparity): the golden reference for compute_disparity's sums and scan order.
DisparityFrame compute_disparity_direct(const Plane<std::uint8_t>& left,
                                        const Plane<std::uint8_t>& right,
                                        const EngineParams& params, int window = kDefaultWindow);

// Disparity in pixels (+inf where not wanted) for file output.
// min_reliability < 0: keep pixels flagged VALID; otherwise keep every computed (non-border,
// non-range-edge) pixel with reliability >= min_reliability.
Plane<float> disparity_to_float(const DisparityFrame& frame, int min_reliability = -1);

}  // namespace stereowalk::hls
