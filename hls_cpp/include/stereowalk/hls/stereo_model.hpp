// SPDX-License-Identifier: Apache-2.0
// The bit-accurate model of the stereo engine: per pixel of the left image, block matching along
// the row by aggregated census costs, sub-pixel minimum, uniqueness and left-right checks,
// reliability and flags, exactly as the RTL computes them (hls_cpp/README.md is the specification).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "stereowalk/hls/fixed_point.hpp"
#include "stereowalk/hls/plane.hpp"
#include "stereowalk/regmap/stereo_regs.hpp"

namespace stereowalk::hls {

// The cost aggregation window of the engine as synthesized (CMake STEREOWALK_WINDOW).
#ifndef STEREOWALK_WINDOW
#define STEREOWALK_WINDOW 9
#endif
inline constexpr int kDefaultWindow = STEREOWALK_WINDOW;
inline constexpr bool is_supported_window(int w) { return w == 5 || w == 7 || w == 9 || w == 11; }
// Pixels from the image edge to the first computed pixel: census radius + aggregation radius.
constexpr int window_reach(int window) { return kCensusRadius + window / 2; }

// The shadowed stereo registers (regmap/stereo_regs.toml) as one frame's parameter set.
struct EngineParams {
  std::uint8_t disp_offset;      // first searched level, px
  std::uint8_t disp_min;         // levels DISP_OFFSET + DISP_MIN ..
  std::uint8_t disp_max;         //        DISP_OFFSET + DISP_MAX are searched
  std::uint8_t uniqueness;       // 1/256: AMBIGUOUS when 256 (c2 - cb) <= UNIQUENESS c2
  std::uint8_t lr_max_diff;      // px; 63 never fails
  std::uint8_t reliability_min;  // 0..255

  static EngineParams defaults();  // the registers' reset values
  int first_disparity() const { return disp_offset + disp_min; }  // lo
  int last_disparity() const { return disp_offset + disp_max; }   // hi
  // Problems with these values for an image of this size and window, or nullopt when fine.
  std::optional<std::string> check(int image_width, int image_height, int window) const;
  bool operator==(const EngineParams&) const = default;
};

// The set's one list: each member with its register field, in register order. Everything that
// writes, parses, checks or prints a parameter set walks this table.
struct EngineParamField {
  const regmap::FieldInfo* info;
  std::uint8_t EngineParams::*member;
};
inline constexpr std::array<EngineParamField, 6> kEngineParamFields{{
    {&regmap::kDispOffset, &EngineParams::disp_offset},
    {&regmap::kDispMin, &EngineParams::disp_min},
    {&regmap::kDispMax, &EngineParams::disp_max},
    {&regmap::kUniqueness, &EngineParams::uniqueness},
    {&regmap::kLrMaxDiff, &EngineParams::lr_max_diff},
    {&regmap::kReliabilityMin, &EngineParams::reliability_min},
}};
// "disp_offset 0, disp_min 0, ...": the set in the config file's key names.
std::string describe(const EngineParams& params);

struct DisparityFrame {
  Plane<std::uint16_t> disparity16;  // 1/16 px relative to disp_offset (0 .. 1016); 0 where not computed
  Plane<std::uint8_t> reliability;   // 0 (none) .. 255
  Plane<std::uint8_t> flags;         // Flag bits
  std::uint8_t disp_offset = 0;      // the frame's DISP_OFFSET: disparity = offset + disparity16 / 16
};

// One pixel's cost search (stage 3), the input of the per-pixel stage.
struct CostSearch {
  std::uint32_t best = kCostNone;    // cb, the smallest cost
  std::uint32_t minus = kCostNone;   // cost at best_d - 1
  std::uint32_t plus = kCostNone;    // cost at best_d + 1
  std::uint32_t second = kCostNone;  // c2, the smallest cost 2+ levels from best_d
  int best_d = 0;                    // absolute disparity
};
struct PixelOut {
  std::uint16_t disparity16 = 0;
  std::uint8_t reliability = 0;
  std::uint8_t flags = 0;
  bool operator==(const PixelOut&) const = default;
};
// The per-pixel stage (stages 4 and 6). last_d: the largest disparity searched at this pixel;
// right_best_d: the right view's best disparity at x - best_d (stage 5). Shared by every
// implementation of the model.
PixelOut finish_pixel(const CostSearch& search, int last_d, int right_best_d,
                      const EngineParams& params);

// The census codes of an image (stage 1): 0 where the 7x7 window leaves the image.
Plane<CensusCode> census_transform(const Plane<std::uint8_t>& image);

// The model. Throws std::invalid_argument (message names the problem) on images of different
// sizes, images too small for the window and range, unsupported window sizes or bad parameters.
// threads: 0 = all cores; results do not depend on it.
DisparityFrame compute_disparity(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                                 const EngineParams& params, int window = kDefaultWindow,
                                 int threads = 0);

// The same function computed the slow, obvious way (every cost summed directly per pixel and
// disparity, every minimum found by a plain scan): the golden reference for compute_disparity.
DisparityFrame compute_disparity_direct(const Plane<std::uint8_t>& left,
                                        const Plane<std::uint8_t>& right,
                                        const EngineParams& params, int window = kDefaultWindow);

// Disparity in pixels, offset included (+inf where not wanted) for file output.
// min_reliability < 0: keep pixels flagged VALID; otherwise keep every computed (non-border,
// non-range-edge) pixel with reliability >= min_reliability.
Plane<float> disparity_to_float(const DisparityFrame& frame, int min_reliability = -1);

}  // namespace stereowalk::hls
