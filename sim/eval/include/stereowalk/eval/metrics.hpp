// SPDX-License-Identifier: Apache-2.0
// Middlebury-style accuracy of a disparity map against ground truth.
#pragma once

#include <cstdint>
#include <vector>

#include "stereowalk/hls/plane.hpp"

namespace stereowalk::eval {

struct DisparityMetrics {
  long scored = 0;          // pixels with finite ground truth inside the mask
  long estimated = 0;       // of those, pixels with a finite estimate
  double density = 0.0;     // estimated / scored
  double bad1 = 0.0;        // fraction of estimated pixels with |error| > 1 px
  double bad2 = 0.0;        // ... > 2 px
  double bad1_all = 0.0;    // fraction of scored pixels that are missing or off by > 1 px
  double rms = 0.0;         // RMS error over estimated pixels with |error| <= 1 px (sub-pixel)
  double mean_abs = 0.0;    // mean |error| over estimated pixels with |error| <= 1 px
  // The counts and sums behind the ratios (so that images can be pooled).
  long bad1_pixels = 0, bad2_pixels = 0, subpixel_pixels = 0;  // > 1 px, > 2 px, <= 1 px
  double subpixel_sq = 0.0, subpixel_abs = 0.0;                // sums over the <= 1 px pixels
};

// estimate, truth: disparities in pixels, non-finite = none. mask: nonzero = score this pixel
// (an empty mask scores every pixel with finite ground truth). max_truth: pixels whose true
// disparity exceeds it are not scored (outside the searched range).
DisparityMetrics evaluate_disparity(const Plane<float>& estimate, const Plane<float>& truth,
                                    const Plane<std::uint8_t>& mask = {},
                                    float max_truth = 1e30f);

// Several images taken together: the ratios over every scored pixel of all of them (not a
// mean of the images' ratios).
DisparityMetrics pool(const std::vector<DisparityMetrics>& parts);

// Sub-pixel RMS of two estimates on the same pixels: those where both are within 1 px of the
// truth (so that neither method's choice of pixels favours it).
struct PairedSubpixel {
  long pixels = 0;
  double rms_a = 0.0;
  double rms_b = 0.0;
};
PairedSubpixel paired_subpixel_rms(const Plane<float>& a, const Plane<float>& b,
                                   const Plane<float>& truth, const Plane<std::uint8_t>& mask = {},
                                   float max_truth = 1e30f);

}  // namespace stereowalk::eval
