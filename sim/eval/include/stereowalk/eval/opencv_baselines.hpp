// SPDX-License-Identifier: Apache-2.0
// OpenCV's block matchers on the same images, for accuracy and speed comparisons.
#pragma once

#include <cstdint>
#include <memory>

#include "stereowalk/hls/plane.hpp"

namespace stereowalk::eval {

struct BaselineOptions {
  int min_disparity = 0;
  int num_disparities = 64;  // rounded up to a multiple of 16 as OpenCV requires
  int block_size = 7;
};

// Disparity in pixels (OpenCV's 1/16 fixed point divided by 16), +inf where OpenCV marks invalid.
Plane<float> stereo_bm(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                       const BaselineOptions& options);
Plane<float> stereo_sgbm(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right,
                         const BaselineOptions& options);

// A reusable StereoBM (creation excluded from timings).
class StereoBmRunner {
 public:
  StereoBmRunner(int width, int height, const BaselineOptions& options);
  ~StereoBmRunner();
  StereoBmRunner(const StereoBmRunner&) = delete;
  StereoBmRunner& operator=(const StereoBmRunner&) = delete;
  // Computes into an internal buffer; returns nothing so that timing measures compute only.
  void compute(const Plane<std::uint8_t>& left, const Plane<std::uint8_t>& right);
  Plane<float> result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stereowalk::eval
