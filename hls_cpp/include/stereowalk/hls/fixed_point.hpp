// SPDX-License-Identifier: Apache-2.0
// The engine's fixed-point arithmetic, one function per hardware stage. Every width, rounding and
// saturation here is the specification the RTL matches bit for bit; hls_cpp/README.md explains
// each one and how it maps onto hardware. Integer arithmetic only.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

namespace stereowalk::hls {

// ---- Formats ---------------------------------------------------------------------------------
inline constexpr int kMaxDisparities = 64;     // levels searched, one matching unit each
inline constexpr int kSubpixelBits = 4;        // disparity output in 1/16 px
inline constexpr int kCensusRadius = 3;        // census window 7 x 7
inline constexpr int kCensusBits = (2 * kCensusRadius + 1) * (2 * kCensusRadius + 1) - 1;  // 48
inline constexpr int kHammingBits = 6;         // 0 .. 48
inline constexpr int kCostBits = 13;           // aggregated cost: <= 121 * 48 = 5808
inline constexpr std::uint32_t kCostNone = (1u << kCostBits) - 1;  // "no candidate"
inline constexpr int kUniquenessShift = 8;     // UNIQUENESS is in 1/256
inline constexpr int kReliabilityShift = 2;    // reliability = margin >> this, saturated

using CensusCode = std::uint64_t;  // kCensusBits used

// Output flags (one byte per pixel).
enum Flag : std::uint8_t {
  kFlagValid = 1u << 0,       // disparity usable: none of the flags below but TRUNCATED, and
                              // reliability >= RELIABILITY_MIN
  kFlagLrMismatch = 1u << 1,  // the right view's best disparity at the match disagrees
  kFlagAmbiguous = 1u << 2,   // a candidate 2+ levels away costs nearly as little (uniqueness)
  kFlagBorder = 1u << 3,      // window outside the image, or fewer than 3 candidates
  kFlagRangeEdge = 1u << 4,   // best cost at an end of the searched range: no true minimum
  kFlagTruncated = 1u << 6,   // near the left edge: the search stopped short of the range's
                              // end (informational: the checks above still guard the pixel)
};

// ---- Census transform (stage 1) -------------------------------------------------------------
// Bit k compares the k-th neighbour of the 7x7 window (raster order, centre skipped) with the
// centre: 1 when the neighbour is brighter. `at(dx, dy)` reads the pixel at that offset.
template <typename PixelAt>
constexpr CensusCode census_code(PixelAt at) {
  const auto centre = at(0, 0);
  CensusCode code = 0;
  int k = 0;
  for (int dy = -kCensusRadius; dy <= kCensusRadius; ++dy)
    for (int dx = -kCensusRadius; dx <= kCensusRadius; ++dx) {
      if (dx == 0 && dy == 0) continue;
      if (at(dx, dy) > centre) code |= CensusCode{1} << k;
      ++k;
    }
  return code;
}

// ---- Matching cost (stage 2) ------------------------------------------------------------------
constexpr std::uint32_t hamming(CensusCode a, CensusCode b) {
  return static_cast<std::uint32_t>(std::popcount(a ^ b));
}

// ---- Sub-pixel minimum (stage 4) -------------------------------------------------------------
// Equiangular ("V") fit through (-1, c_minus), (0, c_peak), (+1, c_plus) of a maximum: two lines
// of opposite slope, the steeper one through the peak and its lower neighbour. offset =
// num / (2 den) with num = c_plus - c_minus, den = c_peak - min(c_minus, c_plus) >= |num|. In
// 1/16 px, rounded half away from zero: sign(num) * floor((16 |num| + den) / (2 den)), in -8..+8;
// 0 when den == 0. A cost minimum is the maximum of the negated costs.
constexpr std::int32_t subpixel_offset16(std::int32_t c_minus, std::int32_t c_peak,
                                         std::int32_t c_plus) {
  const std::int32_t num = c_plus - c_minus;
  const std::int32_t den = c_peak - std::min(c_minus, c_plus);
  if (den <= 0) return 0;
  const std::int32_t mag = (16 * (num < 0 ? -num : num) + den) / (2 * den);
  return num < 0 ? -mag : mag;
}
constexpr std::int32_t cost_subpixel_offset16(std::uint32_t c_minus, std::uint32_t c_best,
                                              std::uint32_t c_plus) {
  return subpixel_offset16(-static_cast<std::int32_t>(c_minus), -static_cast<std::int32_t>(c_best),
                           -static_cast<std::int32_t>(c_plus));
}

// ---- Uniqueness and reliability (stage 6) ---------------------------------------------------
// AMBIGUOUS when 256 * (c2 - cb) <= UNIQUENESS * c2 (c2: the lowest cost 2+ levels from the
// best; both products < 2^21), and when there is no second candidate (c2 = kCostNone: three
// candidates with the best in the middle), whose uniqueness nothing can vouch for.
constexpr bool is_ambiguous(std::uint32_t c_best, std::uint32_t c_second, std::uint8_t uniqueness) {
  return c_second == kCostNone ||
         ((c_second - c_best) << kUniquenessShift) <= std::uint32_t{uniqueness} * c_second;
}
// The margin to the second candidate, in 4 cost units, saturated to 8 bits; 0 without one.
constexpr std::uint8_t margin_reliability(std::uint32_t c_best, std::uint32_t c_second) {
  if (c_second == kCostNone) return 0;
  return static_cast<std::uint8_t>(std::min<std::uint32_t>((c_second - c_best) >> kReliabilityShift, 255));
}

// ---- Rectification (stage 0, in front of the matcher) -------------------------------------------
// Each camera's source coordinate per output pixel comes from a coarse grid of nodes every
// 2^kRectGridShift pixels (node (gx, gy) is output pixel (gx * 16, gy * 16); the last column and
// row of nodes lie at or beyond the image edge), each an int16 source coordinate in 1/64 px,
// interpolated bilinearly; the pixel is then sampled bilinearly from the raw image.
inline constexpr int kRectGridShift = 4;
inline constexpr int kRectGridStep = 1 << kRectGridShift;  // 16 px between nodes
inline constexpr int kRectCoordFracBits = 6;               // source coordinates in 1/64 px
inline constexpr std::int32_t kRectCoordOne = 1 << kRectCoordFracBits;
// Line buffers per camera (synthesis parameter): +-15 rows, what a lens of k1 = -0.03 needs at
// the corners of a 352x288 image rectified without invalid pixels (about 11).
inline constexpr int kRectDefaultBandRows = 32;

// Nodes across an image of `size` pixels: one every 16 px from 0, through the first at or past
// the last pixel (352 -> 23, 288 -> 19).
constexpr int rect_grid_nodes(int size) { return (size + kRectGridStep - 1) / kRectGridStep + 1; }

// The map RAM as the microcontroller writes it (byte addresses): node (gx, gy) at
// (gy * 32 + gx) * 8, its bytes left sx, left sy, right sx, right sy, each int16 little endian.
// 32 nodes per row (a power of two, so the address splits into fields): widths up to 496 px.
inline constexpr int kRectMapNodeBytes = 8;
inline constexpr int kRectMapRowNodes = 32;
constexpr int rect_map_address(int gx, int gy) {
  return (gy * kRectMapRowNodes + gx) * kRectMapNodeBytes;
}

// Source coordinate (1/64 px) of an output pixel at offset (fx, fy) in 0..15 from node n00 of
// its cell; n10 is the node to the right, n01 below, n11 diagonal. The interpolation is exact
// (the sum is the coordinate times 256, < 2^25 in magnitude) and rounded half up once:
//   (((16 - fy) * ((16 - fx) * n00 + fx * n10) + fy * ((16 - fx) * n01 + fx * n11)) + 128) >> 8
constexpr std::int32_t rect_source(std::int16_t n00, std::int16_t n10, std::int16_t n01,
                                   std::int16_t n11, int fx, int fy) {
  const std::int32_t top = (kRectGridStep - fx) * std::int32_t{n00} + fx * std::int32_t{n10};
  const std::int32_t bottom = (kRectGridStep - fx) * std::int32_t{n01} + fx * std::int32_t{n11};
  const std::int32_t sum = (kRectGridStep - fy) * top + fy * bottom;
  return (sum + (1 << (2 * kRectGridShift - 1))) >> (2 * kRectGridShift);
}

// Bilinear sample at fraction (wx, wy) in 0..63 of the 2x2 pixels p00 (top left), p10 (right),
// p01 (below), p11, rounded half up: at most 255 (64 * 64 * 255 + 2048 < 256 * 4096).
//   ((64 - wy) * ((64 - wx) * p00 + wx * p10) + wy * ((64 - wx) * p01 + wx * p11) + 2048) >> 12
constexpr std::uint8_t rect_sample(std::uint8_t p00, std::uint8_t p10, std::uint8_t p01,
                                   std::uint8_t p11, int wx, int wy) {
  const std::uint32_t ux = static_cast<std::uint32_t>(wx), uy = static_cast<std::uint32_t>(wy);
  const std::uint32_t top = (kRectCoordOne - ux) * p00 + ux * p10;
  const std::uint32_t bottom = (kRectCoordOne - ux) * p01 + ux * p11;
  const std::uint32_t sum = (kRectCoordOne - uy) * top + uy * bottom;
  return static_cast<std::uint8_t>((sum + (1u << (2 * kRectCoordFracBits - 1))) >>
                                   (2 * kRectCoordFracBits));
}

}  // namespace stereowalk::hls
