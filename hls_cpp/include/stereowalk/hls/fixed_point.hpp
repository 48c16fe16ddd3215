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
inline constexpr int kMaxDisparities = 64;     // disparities 0..63, one matching unit each
inline constexpr int kSubpixelBits = 4;        // disparity output in 1/16 px
inline constexpr int kScoreFracBits = 14;      // NCC scores in Q1.14: -1.0 .. +1.0
inline constexpr std::int32_t kScoreOne = 1 << kScoreFracBits;
inline constexpr int kThresholdShift = kScoreFracBits - 8;  // 8-bit registers are in 1/256
inline constexpr std::int32_t kNoPeak = INT32_MIN;  // "minus infinity": no candidate / no peak

// Output flags (one byte per pixel).
enum Flag : std::uint8_t {
  kFlagValid = 1u << 0,       // disparity usable: none of the flags below and reliability ok
  kFlagLowTexture = 1u << 1,  // window contrast below TEXTURE_MIN (or flat)
  kFlagAmbiguous = 1u << 2,   // a second correlation peak within AMBIGUITY_MIN of the best
  kFlagBorder = 1u << 3,      // window outside the image, or fewer than 3 candidates
  kFlagRangeEdge = 1u << 4,   // best score at the end of the searched range: no true peak
  kFlagLowScore = 1u << 5,    // best correlation below SCORE_MIN
  kFlagTruncated = 1u << 6,   // near the left edge: the search stopped short of DISP_MAX, so
                              // the true match (or a second peak) may lie outside it
};

// ---- Reciprocal square root ------------------------------------------------------------------
// 1/sqrt(v) for a window variance v (0 < v < 2^30) is a table look-up on v normalized by an even
// shift into [2^10, 2^12), times a power of two: 1/sqrt(v) ~= kRsqrtLut[vn] * 2^-(21 + j).
inline constexpr int kRsqrtIndexBits = 12;
inline constexpr std::uint32_t kRsqrtIndexMin = 1u << (kRsqrtIndexBits - 2);  // 1024
inline constexpr std::uint32_t kRsqrtIndexEnd = 1u << kRsqrtIndexBits;        // 4096
inline constexpr int kRsqrtLutFracBits = 21;
inline constexpr std::uint32_t kRsqrtLutMax = 65535;  // the one entry (vn = 1024) that would be 2^16

// floor(2^21 / sqrt(vn)): the largest q with q^2 * vn <= 2^42, saturated to 16 bits.
constexpr std::uint32_t rsqrt_lut_entry(std::uint32_t vn) {
  std::uint64_t lo = 0;
  std::uint64_t hi = 1u << 17;
  while (hi - lo > 1) {
    const std::uint64_t mid = (lo + hi) / 2;
    if (mid * mid * vn <= (std::uint64_t{1} << (2 * kRsqrtLutFracBits))) lo = mid; else hi = mid;
  }
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(lo, kRsqrtLutMax));
}

struct RsqrtLut {
  std::array<std::uint16_t, kRsqrtIndexEnd - kRsqrtIndexMin> entry{};
  constexpr RsqrtLut() {
    for (std::uint32_t vn = kRsqrtIndexMin; vn < kRsqrtIndexEnd; ++vn)
      entry[vn - kRsqrtIndexMin] = static_cast<std::uint16_t>(rsqrt_lut_entry(vn));
  }
  constexpr std::uint16_t operator[](std::uint32_t vn) const { return entry[vn - kRsqrtIndexMin]; }
};
inline constexpr RsqrtLut kRsqrtLut{};

// A variance in the table's floating format: 1/sqrt(v) ~= mantissa * 2^-(21 + exponent).
struct Rsqrt {
  std::uint16_t mantissa = 0;  // 0 for v == 0 (flat window: the score is defined as 0)
  std::int8_t exponent = 0;    // -5 .. 9
};

constexpr Rsqrt rsqrt(std::uint32_t variance) {
  if (variance == 0) return {};
  // j = floor((bit_length - 11) / 2); vn = v * 4^-j lies in [1024, 4096), truncated if j > 0.
  const int bits = std::bit_width(variance);
  const int j = (bits >= 11) ? (bits - 11) / 2 : -((12 - bits) / 2);
  const std::uint32_t vn = j >= 0 ? variance >> (2 * j) : variance << (-2 * j);
  return {kRsqrtLut[vn], static_cast<std::int8_t>(j)};
}

// ---- Window statistics -----------------------------------------------------------------------
// With n = window pixels, sum = sum of pixels, sum_sq = sum of squares:
// variance = n * sum_sq - sum^2 = n^2 * (population variance); 0 <= variance < 2^30 for n <= 121.
constexpr std::uint32_t window_variance(std::uint32_t n, std::uint32_t sum, std::uint32_t sum_sq) {
  return n * sum_sq - sum * sum;
}
// covariance = n * sum(L*R) - sum(L) * sum(R); |covariance| < 2^30.
constexpr std::int32_t window_covariance(std::uint32_t n, std::uint32_t sum_lr, std::uint32_t sum_l,
                                         std::uint32_t sum_r) {
  return static_cast<std::int32_t>(n * sum_lr) - static_cast<std::int32_t>(sum_l * sum_r);
}

// ---- Matching score (per disparity unit) -------------------------------------------------------
// The right window's normalization, computed once per right column and shared by all units:
// m = mantissa << (9 - exponent) < 2^30, so that every unit applies the same shift.
constexpr std::int32_t right_scale(Rsqrt r) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(r.mantissa) << (9 - r.exponent));
}
// score = floor(cov * m / 2^15) = cov / sqrt(var_R) * 2^15 (rounded down): NCC * sqrt(var_L) * 2^15.
// Ordering equals that of the NCC (var_L is the same for every disparity of a pixel); |score| < 2^30.
inline constexpr int kScoreShift = 15;
constexpr std::int32_t unit_score(std::int32_t covariance, std::int32_t right_scale_m) {
  return static_cast<std::int32_t>((std::int64_t{covariance} * right_scale_m) >> kScoreShift);
}

// NCC in Q1.14 from a unit score and the left window's normalization:
// floor(score * mantissa_L / 2^(exponent_L + 22)), saturated to [-1, +1].
constexpr std::int32_t normalized_score(std::int32_t score, Rsqrt left) {
  const std::int64_t p = (std::int64_t{score} * left.mantissa) >> (left.exponent + 22);
  return static_cast<std::int32_t>(std::clamp<std::int64_t>(p, -kScoreOne, kScoreOne));
}

// ---- Sub-pixel peak ----------------------------------------------------------------------------
// Equiangular ("V") fit through (-1, c_minus), (0, c_peak), (+1, c_plus): two lines of opposite
// slope, the steeper one through the peak and its lower neighbour. offset = num / (2 den) with
// num = c_plus - c_minus, den = c_peak - min(c_minus, c_plus) >= |num|. (The correlation peak is
// closer to a V than to a parabola: a parabola pulls the estimate toward whole pixels by up to
// 0.08 px on the rendered scenes, the V fit by under 0.015 px.) In 1/16 px, rounded half away
// from zero: sign(num) * floor((16 |num| + den) / (2 den)), in -8 .. +8; 0 when den == 0.
constexpr std::int32_t subpixel_offset16(std::int32_t c_minus, std::int32_t c_peak,
                                         std::int32_t c_plus) {
  const std::int32_t num = c_plus - c_minus;
  const std::int32_t den = c_peak - std::min(c_minus, c_plus);
  if (den <= 0) return 0;
  const std::int32_t mag = (16 * (num < 0 ? -num : num) + den) / (2 * den);
  return num < 0 ? -mag : mag;
}

// ---- Reliability -------------------------------------------------------------------------------
// Texture: sharpness of the peak (curvature den, Q1.14) times its height, saturated to 8 bits:
//   min(255, (den * max(c_peak, 0)) >> 19)       (1.0 here means curvature * peak = 0.5)
// Ambiguity: margin between the best and the second-best peak (Q1.14), min(255, margin >> 5)
//   (a second peak within 0.1 of the best caps the reliability at 51).
// Reliability = min(texture, ambiguity).
inline constexpr int kTextureReliabilityShift = 19;
inline constexpr int kAmbiguityReliabilityShift = 5;
constexpr std::uint8_t texture_reliability(std::int32_t curvature, std::int32_t c_peak) {
  const std::int64_t p = (std::int64_t{curvature} * std::max(c_peak, 0)) >> kTextureReliabilityShift;
  return static_cast<std::uint8_t>(std::min<std::int64_t>(p, 255));
}
constexpr std::uint8_t ambiguity_reliability(std::int32_t margin) {
  return static_cast<std::uint8_t>(std::min(margin >> kAmbiguityReliabilityShift, 255));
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
